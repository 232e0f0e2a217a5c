// The GPU half of the pre-renderer: draws a posed model from one sprite camera into float layer
// targets (albedo, normal, position, material) and reads them back. Encoding happens on the CPU.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/gpu/handle.h"
#include "engine/gpu/pipeline.h"
#include "engine/gpu/resources.h"
#include "prerender/camera.h"
#include "prerender/layers/layer_images.h"
#include "prerender/model/model.h"

namespace relume::gpu {
class Device;
}

namespace relume::prerender {

struct LayerRendererDesc {
  uint32_t width = 0;  // final sprite image size, before supersampling
  uint32_t height = 0;
  uint32_t supersample = 1;  // targets are supersample x the size on each axis
};

class LayerRenderer {
 public:
  // Uploads the model's textures and builds one descriptor set per material.
  LayerRenderer(const gpu::Device& device, const Model& model, const LayerRendererDesc& desc);
  ~LayerRenderer();
  LayerRenderer(const LayerRenderer&) = delete;
  LayerRenderer& operator=(const LayerRenderer&) = delete;

  // One view: the layers at the supersampled resolution (resolve_supersampled() reduces them).
  ViewLayers render(const PosedModel& posed, const SpriteCamera& camera);

 private:
  struct GpuTexture {
    gpu::Image image;
    gpu::UniqueSampler sampler;
  };
  const GpuTexture& texture_for(int32_t index, bool srgb);
  void ensure_geometry_capacity(size_t vertex_floats, size_t index_count);

  const gpu::Device& device_;
  const Model& model_;
  LayerRendererDesc desc_;
  uint32_t target_width_ = 0;
  uint32_t target_height_ = 0;
  gpu::Pipeline single_sided_;
  gpu::Pipeline double_sided_;
  gpu::UniqueDescriptorPool pool_;
  VkDescriptorSet view_set_ = VK_NULL_HANDLE;
  std::vector<VkDescriptorSet> material_sets_;
  std::vector<std::unique_ptr<GpuTexture>> textures_;  // [2 * index + srgb], created on first use
  std::unique_ptr<GpuTexture> white_;
  gpu::Buffer view_buffer_;
  gpu::Buffer vertex_buffer_;
  gpu::Buffer index_buffer_;
  gpu::Buffer readback_;  // one target's worth, reused by every read-back of every view
  gpu::Image targets_[4];
  gpu::Image depth_;
};

}  // namespace relume::prerender
