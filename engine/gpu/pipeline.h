// Pipelines built from reflected shader blobs: descriptor-set layouts and push-constant ranges come
// from what relume-shaderc reflected, so C++ never restates a binding by hand.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <vulkan/vulkan_core.h>

#include "engine/gpu/handle.h"
#include "shader_blob.h"

namespace relume::gpu {

class Device;

struct SpecValue {
  uint32_t id;     // layout(constant_id = id)
  uint32_t value;  // bools and uints alike are 32 bits
};

enum class Blend { none, premultiplied_alpha, straight_alpha };

// The union of the stages' reflected bindings per set, checked for conflicting declarations.
struct SetBindings {
  std::vector<VkDescriptorSetLayoutBinding> bindings;
};

struct GraphicsPipelineDesc {
  const shaders::ShaderBlob* vertex = nullptr;
  const shaders::ShaderBlob* fragment = nullptr;
  VkFormat color_format = VK_FORMAT_UNDEFINED;
  std::span<const VkFormat> color_formats;      // several render targets (MRT); overrides color_format
  VkFormat depth_format = VK_FORMAT_UNDEFINED;  // UNDEFINED: no depth attachment
  bool depth_test = false;
  bool depth_write = false;
  VkCompareOp depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;
  Blend blend = Blend::none;
  VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkCullModeFlags cull = VK_CULL_MODE_NONE;
  VkFrontFace front_face = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  std::span<const SpecValue> specialization;  // applied to both stages
  // Set layouts stated by the caller (index = set number) instead of reflected ones, so pipelines whose
  // shaders use different subsets of one set (the frame set) can share its descriptor sets. Every
  // reflected binding must be declared here with the same type and count and a stage mask covering it.
  std::span<const SetBindings> declared_sets;
  const char* debug_name = "pipeline";
};

struct Pipeline {
  UniquePipeline pipeline;
  UniquePipelineLayout layout;
  std::vector<UniqueDescriptorSetLayout> set_layouts;  // index = set number
  uint32_t push_constant_size = 0;
  VkShaderStageFlags push_constant_stages = 0;
  VkPipeline get() const { return pipeline.get(); }
};

Pipeline create_graphics_pipeline(const Device& device, const GraphicsPipelineDesc& desc);

std::vector<SetBindings> merge_reflected_sets(std::span<const shaders::ShaderBlob* const> stages);

// A descriptor-set layout of exactly these bindings; `what` names it in errors ("the frame set layout").
UniqueDescriptorSetLayout create_set_layout(const Device& device, const SetBindings& set, const std::string& what);

struct DescriptorPoolDesc {
  uint32_t max_sets = 0;
  std::span<const VkDescriptorPoolSize> sizes;
};
UniqueDescriptorPool create_descriptor_pool(const Device& device, const DescriptorPoolDesc& desc);
VkDescriptorSet allocate_descriptor_set(const Device& device, VkDescriptorPool pool, VkDescriptorSetLayout layout);
void write_combined_image_sampler(const Device& device, VkDescriptorSet set, uint32_t binding, VkImageView view,
                                  VkSampler sampler);

void write_buffer_descriptor(const Device& device, VkDescriptorSet set, uint32_t binding, VkDescriptorType type,
                             VkBuffer buffer, VkDeviceSize range = VK_WHOLE_SIZE);

struct SamplerDesc {
  VkFilter filter = VK_FILTER_NEAREST;
  VkSamplerAddressMode address = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  VkFilter min_filter = VK_FILTER_MAX_ENUM;                           // MAX_ENUM: same as filter
  VkSamplerAddressMode address_v = VK_SAMPLER_ADDRESS_MODE_MAX_ENUM;  // MAX_ENUM: same as address
};
UniqueSampler create_sampler(const Device& device, const SamplerDesc& desc);

}  // namespace relume::gpu
