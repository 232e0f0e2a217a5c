// GLSL -> SPIR-V through the glslang library, with file includes and compiler-style diagnostics.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <vulkan/vulkan_core.h>

namespace relume::shaderc {

struct Define {
  std::string name;
  std::string value;
};

struct CompileOptions {
  std::filesystem::path input;  // absolute, normalized
  std::vector<std::filesystem::path> include_dirs;
  std::vector<Define> defines;
};

struct CompileOutput {
  std::vector<uint32_t> spirv;
  std::vector<std::filesystem::path> dependencies;  // the input first, then every included file once
};

// Maps a file extension (.vert .frag .comp .geom .tesc .tese) to its stage; false when unknown.
bool stage_from_path(const std::filesystem::path& path, VkShaderStageFlagBits& stage);

const char* stage_bit_name(VkShaderStageFlagBits stage);

// Prints diagnostics to stderr as `path:line: error: message`; returns false on any error.
bool compile_glsl(const CompileOptions& options, VkShaderStageFlagBits stage, CompileOutput& out);

}  // namespace relume::shaderc
