# Seeds one corpus folder per harness: -DRELUME=<relume> -DSHARED_DIR=<../shared> -DOUT=<folder>.
# Seeds are copied (new inputs land beside them, and ../shared stays untouched); a corpus that already
# holds what earlier runs found keeps it.
set(demo ${OUT}/seeds/demo)
if(NOT EXISTS ${demo}/scene.json)
  execute_process(COMMAND ${RELUME} demo --quiet --no-window --sequence 0 --width 160 --height 120
                          --out ${OUT}/seeds/demo.png
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "relume demo (for the fuzz seeds) failed (${rc}):\n${out}")
  endif()
endif()

function(seed target)
  set(corpus ${OUT}/corpus/${target})
  file(MAKE_DIRECTORY ${corpus})
  set(count 0)
  foreach(file IN LISTS ARGN)
    file(SIZE ${file} bytes)
    if(bytes GREATER 1048576)
      continue()
    endif()
    # Named by content, so seeds from different folders with one name do not overwrite each other.
    file(SHA1 ${file} hash)
    file(COPY_FILE ${file} ${corpus}/seed-${hash})
    math(EXPR count "${count} + 1")
  endforeach()
  if(count EQUAL 0)
    message(FATAL_ERROR "no seed for ${target}")
  endif()
  message(STATUS "${target}: ${count} seeds")
endfunction()

file(GLOB scenes ${demo}/scene.json)
seed(scene_json ${scenes})
file(GLOB sprite_jsons ${demo}/sprites/*/sprite.json)
seed(sprite_json ${sprite_jsons})
file(GLOB_RECURSE sprite_yamls ${SHARED_DIR}/seed-assets/sprites/*.yaml)
seed(paper_sprite_yaml ${sprite_yamls})
file(GLOB maps ${SHARED_DIR}/seed-assets/maps/*.yaml)
seed(paper_map ${maps})
# Layers of every kind and bit depth the demo writes, and the paper's own 8-bit layers.
file(GLOB demo_layers ${demo}/sprites/crate/*.png ${demo}/sprites/walker/*_f000_walk_000.png)
file(GLOB paper_layers ${SHARED_DIR}/seed-assets/sprites/tiles/grass01/flat/*.png)
seed(png_layer ${demo_layers} ${paper_layers})
file(GLOB_RECURSE models ${SHARED_DIR}/models/*.gltf ${SHARED_DIR}/models/*.glb ${demo}/models/*.gltf)
seed(gltf ${models})
