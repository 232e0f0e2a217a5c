#include "prerender/layers/layer_renderer.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>

#include <glm/gtc/type_ptr.hpp>

#include "engine/gpu/context.h"
#include "engine/gpu/error.h"
#include "engine/gpu/image_limits.h"
#include "engine/gpu/target.h"
#include "engine/view/dimetric.h"
#include "relume/prerender.h"
#include "relume_shaders/prerender_layers_frag.h"
#include "relume_shaders/prerender_layers_vert.h"

namespace relume::prerender {

static_assert(sizeof(gpu::LayerMaterialPush) == shaders::prerender_layers_frag_push_constant_size);
static_assert(sizeof(MeshVertex) == gpu::kLayerVertexFloats * sizeof(float), "vertices are uploaded as-is");

namespace {

// Float targets: normals and positions keep full precision until the encoder rounds them once.
constexpr VkFormat kLayerFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
// What one sample of a view takes on the device: the float layer targets, depth and the readback.
constexpr uint64_t kTargetBytesPerSample = gpu::kLayerOutCount * 16 + 4 + 16;
constexpr VkFormat kTargetFormats[gpu::kLayerOutCount] = {kLayerFormat, kLayerFormat, kLayerFormat, kLayerFormat};

VkSamplerAddressMode address_mode(Wrap wrap) {
  switch (wrap) {
    case Wrap::clamp_to_edge: return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    case Wrap::mirrored_repeat: return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
    case Wrap::repeat:
    default: return VK_SAMPLER_ADDRESS_MODE_REPEAT;
  }
}

VkFilter filter_mode(Filter filter) { return filter == Filter::nearest ? VK_FILTER_NEAREST : VK_FILTER_LINEAR; }

gpu::Pipeline make_pipeline(const gpu::Device& device, VkCullModeFlags cull, const char* name) {
  // glTF front faces are counter-clockwise seen from the camera; our clip matrix flips y for
  // Vulkan's y-down framebuffer and depth for "nearer is smaller", which keeps that winding.
  return gpu::create_graphics_pipeline(device, {.vertex = &shaders::prerender_layers_vert,
                                                .fragment = &shaders::prerender_layers_frag,
                                                .color_formats = kTargetFormats,
                                                .depth_format = kDepthFormat,
                                                .depth_test = true,
                                                .depth_write = true,
                                                .depth_compare = VK_COMPARE_OP_LESS,
                                                .cull = cull,
                                                .front_face = VK_FRONT_FACE_COUNTER_CLOCKWISE,
                                                .debug_name = name});
}

// The range of "toward the camera" distances the posed model can reach, with a margin, so the
// depth buffer never clips it.
void fit_depth_range(SpriteCamera& camera, const PosedModel& posed) {
  double lo = std::numeric_limits<double>::max(), hi = -lo;
  for (int corner = 0; corner < 8; ++corner) {
    glm::dvec3 p((corner & 1) ? posed.bounds_max.x : posed.bounds_min.x,
                 (corner & 2) ? posed.bounds_max.y : posed.bounds_min.y,
                 (corner & 4) ? posed.bounds_max.z : posed.bounds_min.z);
    double t = view::toward_camera(camera.angle_deg, model_to_world(camera, p));
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  double margin = 1.0 + 0.01 * (hi - lo);
  camera.depth_far = lo - margin;
  camera.depth_near = hi + margin;
}

glm::mat4 model_to_world_matrix(const SpriteCamera& camera) {
  glm::dmat4 m(1.0);
  for (int axis = 0; axis < 3; ++axis) {
    glm::dvec3 unit(0.0);
    unit[axis] = 1.0;
    glm::dvec3 column = model_to_world(camera, unit);
    m[axis] = glm::dvec4(column, 0.0);
  }
  return glm::mat4(m);
}

}  // namespace

LayerRenderer::LayerRenderer(const gpu::Device& device, const Model& model, const LayerRendererDesc& desc)
    : device_(device), model_(model), desc_(desc) {
  if (desc.width == 0 || desc.height == 0 || desc.supersample == 0)
    throw gpu::VulkanError(VK_ERROR_INITIALIZATION_FAILED, "creating the layer renderer: empty size or supersampling");
  // Checked before anything is allocated: the size asked for is the user's to change.
  const uint64_t target_width = uint64_t(desc.width) * desc.supersample,
                 target_height = uint64_t(desc.height) * desc.supersample;
  const gpu::ImageLimits limits = gpu::image_limits(device.info());
  if (target_width > limits.max_dimension || target_height > limits.max_dimension)
    throw Error(ErrorKind::input, "--size " + std::to_string(desc.width) + "x" + std::to_string(desc.height) +
                                      " --supersample " + std::to_string(desc.supersample) + ": " +
                                      std::to_string(target_width) + "x" + std::to_string(target_height) +
                                      " samples a view, a side above " + std::to_string(limits.max_dimension) +
                                      " px, " + limits.dimension_source);
  target_width_ = uint32_t(target_width);
  target_height_ = uint32_t(target_height);
  gpu::check_image_extent(limits, {target_width_, target_height_}, kTargetBytesPerSample,
                          "--size " + std::to_string(desc.width) + "x" + std::to_string(desc.height) + " --supersample " +
                              std::to_string(desc.supersample),
                          "the layer targets, depth and readback of one view");

  single_sided_ = make_pipeline(device, VK_CULL_MODE_BACK_BIT, "layer pipeline (single-sided)");
  double_sided_ = make_pipeline(device, VK_CULL_MODE_NONE, "layer pipeline (double-sided)");

  uint32_t material_count = uint32_t(model.materials().size());
  VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1},
                                  {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1},
                                  {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 2 * std::max(material_count, 1u)}};
  pool_ = gpu::create_descriptor_pool(device, {.max_sets = 1 + material_count, .sizes = sizes});
  view_set_ = gpu::allocate_descriptor_set(device, pool_.get(), single_sided_.set_layouts[gpu::kSetFrame].get());

  view_buffer_ = gpu::create_buffer(device, {.size = sizeof(gpu::LayerView),
                                             .usage = VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                             .memory = gpu::MemoryUse::upload,
                                             .debug_name = "layer view uniforms"});
  gpu::write_buffer_descriptor(device, view_set_, gpu::kBindingLayerView, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
                               view_buffer_.get());

  white_ = std::make_unique<GpuTexture>();
  white_->image = gpu::create_image(device, {.width = 1,
                                             .height = 1,
                                             .format = VK_FORMAT_R8G8B8A8_UNORM,
                                             .usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                                             .debug_name = "white texture"});
  const std::byte white[4] = {std::byte{255}, std::byte{255}, std::byte{255}, std::byte{255}};
  gpu::upload_image(device, white_->image, white);
  white_->sampler = gpu::create_sampler(device, {});

  textures_.resize(2 * model.textures().size());
  for (const Material& material : model.materials()) {
    VkDescriptorSet set =
        gpu::allocate_descriptor_set(device, pool_.get(), single_sided_.set_layouts[gpu::kSetPage].get());
    const GpuTexture& base = texture_for(material.base_color.texture, true);
    const GpuTexture& mr = texture_for(material.metallic_roughness.texture, false);
    gpu::write_combined_image_sampler(device, set, gpu::kBindingLayerBaseColor, base.image.view.get(),
                                      base.sampler.get());
    gpu::write_combined_image_sampler(device, set, gpu::kBindingLayerMetallicRoughness, mr.image.view.get(),
                                      mr.sampler.get());
    material_sets_.push_back(set);
  }

  for (uint32_t i = 0; i < gpu::kLayerOutCount; ++i)
    targets_[i] =
        gpu::create_image(device, {.width = target_width_,
                                   .height = target_height_,
                                   .format = kLayerFormat,
                                   .usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                                   .debug_name = "layer target"});
  readback_ = gpu::create_buffer(device, {.size = VkDeviceSize(target_width_) * target_height_ * sizeof(glm::vec4),
                                          .usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                          .memory = gpu::MemoryUse::readback,
                                          .debug_name = "layer readback"});
  depth_ = gpu::create_image(device, {.width = target_width_,
                                      .height = target_height_,
                                      .format = kDepthFormat,
                                      .usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                                      .debug_name = "layer depth"});
}

LayerRenderer::~LayerRenderer() = default;

const LayerRenderer::GpuTexture& LayerRenderer::texture_for(int32_t index, bool srgb) {
  if (index < 0) return *white_;
  std::unique_ptr<GpuTexture>& slot = textures_[2 * size_t(index) + (srgb ? 1 : 0)];
  if (slot) return *slot;
  const Texture& source = model_.textures()[size_t(index)];
  if (source.image.channels != 4 || source.image.type != PixelType::u8)
    throw gpu::VulkanError(VK_ERROR_FORMAT_NOT_SUPPORTED,
                           "uploading texture " + std::to_string(index) + ": the loader must provide RGBA8");
  slot = std::make_unique<GpuTexture>();
  // Colour textures are sRGB-encoded: the sampler decodes them to linear, as glTF specifies.
  slot->image = gpu::create_image(device_, {.width = source.image.width,
                                            .height = source.image.height,
                                            .format = srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM,
                                            .usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                                            .debug_name = "model texture"});
  gpu::upload_image(device_, slot->image, source.image.pixels);
  slot->sampler = gpu::create_sampler(device_, {.filter = filter_mode(source.mag_filter),
                                                .address = address_mode(source.wrap_s),
                                                .min_filter = filter_mode(source.min_filter),
                                                .address_v = address_mode(source.wrap_t)});
  return *slot;
}

void LayerRenderer::ensure_geometry_capacity(size_t vertex_floats, size_t index_count) {
  VkDeviceSize vertex_bytes = std::max<VkDeviceSize>(vertex_floats * sizeof(float), 256);
  VkDeviceSize index_bytes = std::max<VkDeviceSize>(index_count * sizeof(uint32_t), 256);
  if (vertex_buffer_.size < vertex_bytes) {
    vertex_buffer_ = gpu::create_buffer(device_, {.size = vertex_bytes,
                                                  .usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                                  .memory = gpu::MemoryUse::upload,
                                                  .debug_name = "posed vertices"});
    gpu::write_buffer_descriptor(device_, view_set_, gpu::kBindingLayerVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                 vertex_buffer_.get());
  }
  if (index_buffer_.size < index_bytes)
    index_buffer_ = gpu::create_buffer(device_, {.size = index_bytes,
                                                 .usage = VK_BUFFER_USAGE_INDEX_BUFFER_BIT,
                                                 .memory = gpu::MemoryUse::upload,
                                                 .debug_name = "posed indices"});
}

ViewLayers LayerRenderer::render(const PosedModel& posed, const SpriteCamera& sprite_camera) {
  SpriteCamera camera = sprite_camera;
  fit_depth_range(camera, posed);

  // All batches share one vertex and one index buffer; indices are rebased on the CPU.
  size_t vertex_count = 0, index_count = 0;
  for (const DrawBatch& batch : posed.batches) {
    vertex_count += batch.vertices.size();
    index_count += batch.indices.size();
  }
  ensure_geometry_capacity(vertex_count * gpu::kLayerVertexFloats, index_count);
  auto* vertices = static_cast<MeshVertex*>(vertex_buffer_.mapped);
  auto* indices = static_cast<uint32_t*>(index_buffer_.mapped);
  struct Draw {
    uint32_t material, first_index, index_count;
  };
  std::vector<Draw> draws;
  size_t vertex_base = 0, index_base = 0;
  for (const DrawBatch& batch : posed.batches) {
    if (batch.material >= material_sets_.size())
      throw gpu::VulkanError(VK_ERROR_UNKNOWN, "rendering layers: a batch names material " +
                                                   std::to_string(batch.material) + " that the model does not have");
    std::memcpy(vertices + vertex_base, batch.vertices.data(), batch.vertices.size() * sizeof(MeshVertex));
    for (size_t i = 0; i < batch.indices.size(); ++i)
      indices[index_base + i] = uint32_t(vertex_base + batch.indices[i]);
    draws.push_back({batch.material, uint32_t(index_base), uint32_t(batch.indices.size())});
    vertex_base += batch.vertices.size();
    index_base += batch.indices.size();
  }
  gpu::LayerView view{model_to_clip(camera), model_to_world_matrix(camera)};
  std::memcpy(view_buffer_.mapped, &view, sizeof(view));

  device_.submit_once(
      [&](VkCommandBuffer cmd) {
        for (gpu::Image& target : targets_)
          gpu::transition(cmd, target.get(), target.aspect, gpu::kFreshColorAttachment);
        gpu::transition(cmd, depth_.get(), depth_.aspect, gpu::kFreshDepthAttachment);

        VkRenderingAttachmentInfo colors[gpu::kLayerOutCount];
        for (uint32_t i = 0; i < gpu::kLayerOutCount; ++i)  // cleared to zero everywhere = not covered
          colors[i] = gpu::attachment(targets_[i].view.get(), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                                      VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_STORE);
        VkClearValue far{};
        far.depthStencil = {1.0f, 0};
        const VkRenderingAttachmentInfo depth =
            gpu::attachment(depth_.view.get(), VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_ATTACHMENT_LOAD_OP_CLEAR,
                            VK_ATTACHMENT_STORE_OP_DONT_CARE, far);
        gpu::begin_rendering(cmd, {target_width_, target_height_}, colors, &depth);
        if (!draws.empty()) vkCmdBindIndexBuffer(cmd, index_buffer_.get(), 0, VK_INDEX_TYPE_UINT32);

        const gpu::Pipeline* bound = nullptr;
        for (const Draw& draw : draws) {
          const Material& material = model_.materials()[draw.material];
          const gpu::Pipeline& pipeline = material.double_sided ? double_sided_ : single_sided_;
          if (bound != &pipeline) {
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.get());
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.layout.get(), gpu::kSetFrame, 1,
                                    &view_set_, 0, nullptr);
            bound = &pipeline;
          }
          vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.layout.get(), gpu::kSetPage, 1,
                                  &material_sets_[draw.material], 0, nullptr);
          uint32_t flags = 0;
          if (material.base_color.texture >= 0) flags |= gpu::kLayerFlagBaseColorTexture;
          if (material.metallic_roughness.texture >= 0) flags |= gpu::kLayerFlagMetallicRoughnessTexture;
          if (material.alpha_mode == AlphaMode::mask) flags |= gpu::kLayerFlagAlphaMask;
          if (material.alpha_mode == AlphaMode::blend) flags |= gpu::kLayerFlagAlphaBlend;
          if (material.double_sided) flags |= gpu::kLayerFlagDoubleSided;
          gpu::LayerMaterialPush push{
              material.base_color_factor,
              {material.metallic_factor, material.roughness_factor, material.alpha_cutoff, 0.0f},
              {flags, 0, 0, 0}};
          vkCmdPushConstants(cmd, pipeline.layout.get(), pipeline.push_constant_stages, 0, sizeof(push), &push);
          vkCmdDrawIndexed(cmd, draw.index_count, 1, draw.first_index, 0, 0);
        }
        vkCmdEndRendering(cmd);
      },
      "rendering sprite layers");

  ViewLayers layers;
  FloatImage* outputs[gpu::kLayerOutCount] = {&layers.albedo, &layers.normal, &layers.position, &layers.material};
  for (uint32_t i = 0; i < gpu::kLayerOutCount; ++i) {
    *outputs[i] = FloatImage::make(target_width_, target_height_);
    gpu::read_image(device_, targets_[i], VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                    std::as_writable_bytes(std::span(outputs[i]->texels)), readback_);
  }
  return layers;
}

}  // namespace relume::prerender
