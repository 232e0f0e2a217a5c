# Lower layers never include higher ones: -DROOT=<source tree>. Each rule names a folder and the
# includes its files must not have. tests/layering/bad is a tree that breaks a rule (its test must fail).
set(rules
  # folder             forbidden includes (regex on the text inside #include "..." or <...>)
  "engine|^(prerender|cli|tools|tests|bench)/"
  "prerender|^cli/"
  "engine/core|^(engine/(gpu|runtime|platform|overlay|image|sprite|scene|lighting)|vulkan/|GLFW/|tiny_gltf)"
  "engine/image|^(engine/(gpu|runtime|platform|overlay|sprite|scene|lighting)|vulkan/|GLFW/|tiny_gltf)"
  "engine/lighting|^(engine/(gpu|runtime|platform|overlay|sprite|scene)|vulkan/|GLFW/|tiny_gltf)"
  "engine/sprite|^(engine/(gpu|runtime|platform|overlay|scene)|vulkan/|GLFW/|tiny_gltf)"
  "engine/scene|^(engine/(gpu|runtime|platform|overlay)|vulkan/|GLFW/|tiny_gltf)"
  "engine/runtime|^(tiny_gltf|relume/relume.h)"
  # The public headers stand alone: nothing internal, no third-party header but Vulkan's.
  "include|^(engine|prerender|cli|tools|tests|bench|shaders)/|GLFW/|glm/|nlohmann/|yaml-cpp/|tiny_gltf|OpenImageIO/")
set(violations "")
foreach(rule IN LISTS rules)
  string(REPLACE "|" ";" parts "${rule}")
  list(POP_FRONT parts folder)
  list(JOIN parts "|" forbidden)
  file(GLOB_RECURSE sources "${ROOT}/${folder}/*.h" "${ROOT}/${folder}/*.cpp" "${ROOT}/${folder}/*.glsl")
  foreach(source IN LISTS sources)
    file(STRINGS "${source}" includes REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<]")
    foreach(line IN LISTS includes)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[\"<]([^\">]+)[\">].*" "\\1" header "${line}")
      if(header MATCHES "${forbidden}")
        file(RELATIVE_PATH shown "${ROOT}" "${source}")
        string(APPEND violations "\n  ${shown} includes ${header} (${folder}/ must not include ${forbidden})")
      endif()
    endforeach()
  endforeach()
endforeach()
if(violations)
  message(FATAL_ERROR "layering violated:${violations}")
endif()
