#include "engine/gpu/pipeline.h"

#include <algorithm>
#include <string>

#include "engine/gpu/context.h"
#include "engine/gpu/error.h"

namespace relume::gpu {

std::vector<SetBindings> merge_reflected_sets(std::span<const shaders::ShaderBlob* const> stages) {
  std::vector<SetBindings> sets;
  for (const shaders::ShaderBlob* stage : stages) {
    for (const shaders::ReflectedBinding& r : stage->reflected_bindings()) {
      if (sets.size() <= r.set) sets.resize(r.set + 1);
      std::vector<VkDescriptorSetLayoutBinding>& bindings = sets[r.set].bindings;
      auto it = std::find_if(bindings.begin(), bindings.end(),
                             [&](const VkDescriptorSetLayoutBinding& b) { return b.binding == r.binding; });
      if (it == bindings.end()) {
        bindings.push_back({r.binding, r.type, r.count, VkShaderStageFlags(stage->stage), nullptr});
      } else if (it->descriptorType != r.type || it->descriptorCount != r.count) {
        throw VulkanError(VK_ERROR_INITIALIZATION_FAILED, std::string("merging bindings: set ") +
                                                              std::to_string(r.set) + " binding " +
                                                              std::to_string(r.binding) + " ('" + r.name +
                                                              "') is declared differently in " + stage->name);
      } else {
        it->stageFlags |= stage->stage;
      }
    }
  }
  return sets;
}

UniqueDescriptorSetLayout create_set_layout(const Device& device, const SetBindings& set, const std::string& what) {
  VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  info.bindingCount = uint32_t(set.bindings.size());
  info.pBindings = set.bindings.data();
  VkDescriptorSetLayout layout = VK_NULL_HANDLE;
  check(vkCreateDescriptorSetLayout(device.get(), &info, nullptr, &layout), "creating " + what);
  return UniqueDescriptorSetLayout(device.get(), layout);
}

namespace {

UniqueShaderModule create_module(const Device& device, const shaders::ShaderBlob& blob) {
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = blob.code_size_bytes();
  info.pCode = blob.code;
  VkShaderModule module = VK_NULL_HANDLE;
  check(vkCreateShaderModule(device.get(), &info, nullptr, &module),
        std::string("creating the shader module ") + blob.name);
  return UniqueShaderModule(device.get(), module);
}

VkPipelineColorBlendAttachmentState blend_state(Blend blend) {
  VkPipelineColorBlendAttachmentState state{};
  state.colorWriteMask =
      VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
  if (blend == Blend::none) return state;
  state.blendEnable = VK_TRUE;
  state.srcColorBlendFactor = blend == Blend::premultiplied_alpha ? VK_BLEND_FACTOR_ONE : VK_BLEND_FACTOR_SRC_ALPHA;
  state.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
  state.colorBlendOp = VK_BLEND_OP_ADD;
  state.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
  state.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
  state.alphaBlendOp = VK_BLEND_OP_ADD;
  return state;
}

}  // namespace

Pipeline create_graphics_pipeline(const Device& device, const GraphicsPipelineDesc& desc) {
  if (!desc.vertex || !desc.fragment)
    throw VulkanError(VK_ERROR_INITIALIZATION_FAILED,
                      std::string("creating ") + desc.debug_name + ": a vertex and a fragment shader are required");
  const shaders::ShaderBlob* stages[] = {desc.vertex, desc.fragment};

  Pipeline pipeline;
  std::vector<SetBindings> sets = merge_reflected_sets(stages);
  if (!desc.declared_sets.empty()) {
    for (size_t s = 0; s < sets.size(); ++s) {
      for (const VkDescriptorSetLayoutBinding& r : sets[s].bindings) {
        const VkDescriptorSetLayoutBinding* d = nullptr;
        if (s < desc.declared_sets.size())
          for (const VkDescriptorSetLayoutBinding& b : desc.declared_sets[s].bindings)
            if (b.binding == r.binding) d = &b;
        if (!d || d->descriptorType != r.descriptorType || d->descriptorCount != r.descriptorCount ||
            (d->stageFlags & r.stageFlags) != r.stageFlags)
          throw VulkanError(VK_ERROR_INITIALIZATION_FAILED,
                            std::string("creating ") + desc.debug_name + ": set " + std::to_string(s) + " binding " +
                                std::to_string(r.binding) +
                                " used by the shaders is not declared (or differs) in the "
                                "pipeline's declared set layouts");
      }
    }
    sets.assign(desc.declared_sets.begin(), desc.declared_sets.end());
  }
  for (const SetBindings& set : sets)
    pipeline.set_layouts.push_back(
        create_set_layout(device, set, std::string("a descriptor-set layout for ") + desc.debug_name));

  for (const shaders::ShaderBlob* stage : stages) {
    if (stage->push_constant_size == 0) continue;
    pipeline.push_constant_size = std::max(pipeline.push_constant_size, stage->push_constant_size);
    pipeline.push_constant_stages |= stage->stage;
  }
  if (pipeline.push_constant_size > device.info().limits.maxPushConstantsSize)
    throw VulkanError(VK_ERROR_INITIALIZATION_FAILED, std::string("creating ") + desc.debug_name + ": " +
                                                          std::to_string(pipeline.push_constant_size) +
                                                          " bytes of push constants exceed the device's " +
                                                          std::to_string(device.info().limits.maxPushConstantsSize));

  std::vector<VkDescriptorSetLayout> raw_layouts;
  for (const UniqueDescriptorSetLayout& l : pipeline.set_layouts) raw_layouts.push_back(l.get());
  VkPushConstantRange push_range{pipeline.push_constant_stages, 0, pipeline.push_constant_size};
  VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layout_info.setLayoutCount = uint32_t(raw_layouts.size());
  layout_info.pSetLayouts = raw_layouts.data();
  layout_info.pushConstantRangeCount = pipeline.push_constant_size ? 1 : 0;
  layout_info.pPushConstantRanges = &push_range;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  check(vkCreatePipelineLayout(device.get(), &layout_info, nullptr, &layout),
        std::string("creating the pipeline layout of ") + desc.debug_name);
  pipeline.layout = UniquePipelineLayout(device.get(), layout);

  UniqueShaderModule modules[] = {create_module(device, *desc.vertex), create_module(device, *desc.fragment)};

  std::vector<VkSpecializationMapEntry> entries;
  for (size_t i = 0; i < desc.specialization.size(); ++i)
    entries.push_back(
        {desc.specialization[i].id, uint32_t(i * sizeof(SpecValue) + offsetof(SpecValue, value)), sizeof(uint32_t)});
  VkSpecializationInfo spec{uint32_t(entries.size()), entries.data(), desc.specialization.size_bytes(),
                            desc.specialization.data()};

  VkPipelineShaderStageCreateInfo stage_info[2];
  for (int i = 0; i < 2; ++i) {
    stage_info[i] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    stage_info[i].stage = stages[i]->stage;
    stage_info[i].module = modules[i].get();
    stage_info[i].pName = stages[i]->entry_point;
    stage_info[i].pSpecializationInfo = entries.empty() ? nullptr : &spec;
  }

  VkPipelineVertexInputStateCreateInfo vertex_input{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = desc.topology;
  VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.polygonMode = VK_POLYGON_MODE_FILL;
  raster.cullMode = desc.cull;
  raster.frontFace = desc.front_face;
  raster.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  depth.depthTestEnable = desc.depth_test;
  depth.depthWriteEnable = desc.depth_write;
  depth.depthCompareOp = desc.depth_compare;
  std::span<const VkFormat> color_formats =
      desc.color_formats.empty() ? std::span<const VkFormat>(&desc.color_format, 1) : desc.color_formats;
  std::vector<VkPipelineColorBlendAttachmentState> attachments(color_formats.size(), blend_state(desc.blend));
  VkPipelineColorBlendStateCreateInfo blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  blend.attachmentCount = uint32_t(attachments.size());
  blend.pAttachments = attachments.data();
  VkDynamicState dynamic_states[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dynamic.dynamicStateCount = 2;
  dynamic.pDynamicStates = dynamic_states;

  VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  rendering.colorAttachmentCount = uint32_t(color_formats.size());
  rendering.pColorAttachmentFormats = color_formats.data();
  rendering.depthAttachmentFormat = desc.depth_format;

  VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &rendering};
  info.stageCount = 2;
  info.pStages = stage_info;
  info.pVertexInputState = &vertex_input;
  info.pInputAssemblyState = &assembly;
  info.pViewportState = &viewport;
  info.pRasterizationState = &raster;
  info.pMultisampleState = &multisample;
  info.pDepthStencilState = &depth;
  info.pColorBlendState = &blend;
  info.pDynamicState = &dynamic;
  info.layout = pipeline.layout.get();
  VkPipeline raw = VK_NULL_HANDLE;
  check(vkCreateGraphicsPipelines(device.get(), VK_NULL_HANDLE, 1, &info, nullptr, &raw),
        std::string("creating ") + desc.debug_name);
  pipeline.pipeline = UniquePipeline(device.get(), raw);
  return pipeline;
}

UniqueDescriptorPool create_descriptor_pool(const Device& device, const DescriptorPoolDesc& desc) {
  VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  info.maxSets = desc.max_sets;
  info.poolSizeCount = uint32_t(desc.sizes.size());
  info.pPoolSizes = desc.sizes.data();
  VkDescriptorPool pool = VK_NULL_HANDLE;
  check(vkCreateDescriptorPool(device.get(), &info, nullptr, &pool), "creating a descriptor pool");
  return UniqueDescriptorPool(device.get(), pool);
}

VkDescriptorSet allocate_descriptor_set(const Device& device, VkDescriptorPool pool, VkDescriptorSetLayout layout) {
  VkDescriptorSetAllocateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  info.descriptorPool = pool;
  info.descriptorSetCount = 1;
  info.pSetLayouts = &layout;
  VkDescriptorSet set = VK_NULL_HANDLE;
  check(vkAllocateDescriptorSets(device.get(), &info, &set), "allocating a descriptor set");
  return set;
}

void write_combined_image_sampler(const Device& device, VkDescriptorSet set, uint32_t binding, VkImageView view,
                                  VkSampler sampler) {
  VkDescriptorImageInfo image{sampler, view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  write.dstSet = set;
  write.dstBinding = binding;
  write.descriptorCount = 1;
  write.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  write.pImageInfo = &image;
  vkUpdateDescriptorSets(device.get(), 1, &write, 0, nullptr);
}

void write_buffer_descriptor(const Device& device, VkDescriptorSet set, uint32_t binding, VkDescriptorType type,
                             VkBuffer buffer, VkDeviceSize range) {
  VkDescriptorBufferInfo info{buffer, 0, range};
  VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  write.dstSet = set;
  write.dstBinding = binding;
  write.descriptorCount = 1;
  write.descriptorType = type;
  write.pBufferInfo = &info;
  vkUpdateDescriptorSets(device.get(), 1, &write, 0, nullptr);
}

UniqueSampler create_sampler(const Device& device, const SamplerDesc& desc) {
  VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  info.magFilter = desc.filter;
  info.minFilter = desc.min_filter == VK_FILTER_MAX_ENUM ? desc.filter : desc.min_filter;
  info.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  info.addressModeU = desc.address;
  info.addressModeV = desc.address_v == VK_SAMPLER_ADDRESS_MODE_MAX_ENUM ? desc.address : desc.address_v;
  info.addressModeW = desc.address;
  info.maxLod = 0.0f;
  VkSampler sampler = VK_NULL_HANDLE;
  check(vkCreateSampler(device.get(), &info, nullptr, &sampler), "creating a sampler");
  return UniqueSampler(device.get(), sampler);
}

}  // namespace relume::gpu
