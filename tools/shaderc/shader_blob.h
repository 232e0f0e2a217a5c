// The data relume-shaderc generates for each shader: SPIR-V words and what was reflected from them.
// Generated sources (in the build tree) define one `const ShaderBlob` per shader; engine/ and
// prerender/ link the same objects, so offline and runtime rendering run identical SPIR-V.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include <vulkan/vulkan_core.h>

namespace relume::shaders {

struct ReflectedBinding {
  uint32_t set;
  uint32_t binding;
  VkDescriptorType type;
  uint32_t count;  // array size, 1 for a single descriptor
  const char* name;
};

struct ReflectedSpecConstant {
  uint32_t id;  // layout(constant_id = id)
  const char* name;
};

struct ShaderBlob {
  const char* name;  // path relative to shaders/glsl, e.g. "textured_quad.frag"
  VkShaderStageFlagBits stage;
  const char* entry_point;  // always "main" for GLSL
  const uint32_t* code;
  size_t code_word_count;
  const ReflectedBinding* bindings;
  uint32_t binding_count;
  const ReflectedSpecConstant* spec_constants;
  uint32_t spec_constant_count;
  uint32_t push_constant_size;  // bytes; 0 when the stage uses no push constants

  std::span<const uint32_t> words() const { return {code, code_word_count}; }
  size_t code_size_bytes() const { return code_word_count * sizeof(uint32_t); }
  std::span<const ReflectedBinding> reflected_bindings() const { return {bindings, binding_count}; }
  std::span<const ReflectedSpecConstant> reflected_spec_constants() const {
    return {spec_constants, spec_constant_count};
  }
};

// Every shader compiled into the relume_shaders library, in build order (generated registry).
std::span<const ShaderBlob* const> all_shaders();

}  // namespace relume::shaders
