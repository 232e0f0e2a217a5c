// Reflection by walking SPIR-V words: what a pipeline layout needs to know about one shader.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <vulkan/vulkan_core.h>

namespace relume::shaderc {

struct Binding {
  uint32_t set = 0;
  uint32_t binding = 0;
  VkDescriptorType type = VK_DESCRIPTOR_TYPE_MAX_ENUM;
  uint32_t count = 1;  // product of array sizes; 0 for an unsized (runtime) array
  std::string name;    // variable name, or the block name when the block has no instance name
};

struct SpecConstant {
  uint32_t id = 0;
  std::string name;
};

struct Reflection {
  std::vector<Binding> bindings;             // sorted by (set, binding)
  std::vector<SpecConstant> spec_constants;  // sorted by id
  uint32_t push_constant_size = 0;
};

// Returns false and sets `error` when the words are not a SPIR-V module we can read.
bool reflect_spirv(std::span<const uint32_t> words, Reflection& out, std::string& error);

const char* descriptor_type_name(VkDescriptorType type);

}  // namespace relume::shaderc
