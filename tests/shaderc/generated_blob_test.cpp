// Links the library relume_add_shader_library built from data/ and checks the blobs as C++ sees
// them: registry, reflection tables, and the constexpr constants in the generated headers.
#include <gtest/gtest.h>

#include <string_view>

#include "relume_shaders/all.h"

namespace relume::shaders {
namespace {

// The header constants are usable at compile time (descriptor layouts, push ranges).
static_assert(good_frag_push_constant_size == 48);
static_assert(good_frag_set_tex == 1 && good_frag_binding_tex == 2);
static_assert(vertex_vert_push_constant_size == 100);
static_assert(compute_comp_push_constant_size == 4);
static_assert(sub_bar_vert_push_constant_size == 0);

const ReflectedBinding* find_binding(const ShaderBlob& blob, std::string_view name) {
  for (const ReflectedBinding& b : blob.reflected_bindings())
    if (name == b.name) return &b;
  return nullptr;
}

TEST(GeneratedBlobs, RegistryListsEveryShaderInOrder) {
  std::span<const ShaderBlob* const> shaders = all_shaders();
  ASSERT_EQ(shaders.size(), 4u);
  EXPECT_EQ(shaders[0], &good_frag);
  EXPECT_EQ(shaders[1], &vertex_vert);
  EXPECT_EQ(shaders[2], &compute_comp);
  EXPECT_EQ(shaders[3], &sub_bar_vert);
  EXPECT_STREQ(sub_bar_vert.name, "sub/bar.vert");
}

TEST(GeneratedBlobs, CodeIsSpirv) {
  for (const ShaderBlob* blob : all_shaders()) {
    ASSERT_GT(blob->code_word_count, 5u) << blob->name;
    EXPECT_EQ(blob->words()[0], 0x07230203u) << blob->name;
    EXPECT_EQ(blob->words()[1], 0x00010600u) << blob->name << ": SPIR-V 1.6";
    EXPECT_EQ(blob->code_size_bytes(), blob->code_word_count * 4);
    EXPECT_STREQ(blob->entry_point, "main");
  }
}

TEST(GeneratedBlobs, FragmentReflection) {
  EXPECT_EQ(good_frag.stage, VK_SHADER_STAGE_FRAGMENT_BIT);
  EXPECT_EQ(good_frag.push_constant_size, 48u);
  ASSERT_EQ(good_frag.binding_count, 8u);

  const ReflectedBinding* tex = find_binding(good_frag, "tex");
  ASSERT_NE(tex, nullptr);
  EXPECT_EQ(tex->set, 1u);
  EXPECT_EQ(tex->binding, 2u);
  EXPECT_EQ(tex->type, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER);
  EXPECT_EQ(tex->count, 1u);

  const ReflectedBinding* layers = find_binding(good_frag, "layers");
  ASSERT_NE(layers, nullptr);
  EXPECT_EQ(layers->type, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE);
  EXPECT_EQ(layers->count, 4u);

  const ReflectedBinding* camera = find_binding(good_frag, "camera");
  ASSERT_NE(camera, nullptr);
  EXPECT_EQ(camera->type, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER);
  EXPECT_EQ(camera->set, 0u);
  EXPECT_EQ(camera->binding, 0u);

  EXPECT_EQ(find_binding(good_frag, "linear_sampler")->type, VK_DESCRIPTOR_TYPE_SAMPLER);
  EXPECT_EQ(find_binding(good_frag, "lights")->type, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
  EXPECT_EQ(find_binding(good_frag, "out_image")->type, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE);
  EXPECT_EQ(find_binding(good_frag, "shadow_maps")->count, 2u);

  ASSERT_EQ(good_frag.spec_constant_count, 2u);
  EXPECT_EQ(good_frag.reflected_spec_constants()[0].id, 3u);
  EXPECT_STREQ(good_frag.reflected_spec_constants()[0].name, "SAMPLES");
  EXPECT_EQ(good_frag.reflected_spec_constants()[1].id, 7u);
}

TEST(GeneratedBlobs, VertexAndComputeReflection) {
  EXPECT_EQ(vertex_vert.stage, VK_SHADER_STAGE_VERTEX_BIT);
  EXPECT_EQ(vertex_vert.push_constant_size, 100u);
  ASSERT_EQ(vertex_vert.binding_count, 1u);
  EXPECT_EQ(vertex_vert.bindings[0].count, 3u);

  EXPECT_EQ(compute_comp.stage, VK_SHADER_STAGE_COMPUTE_BIT);
  ASSERT_EQ(compute_comp.binding_count, 3u);
  EXPECT_EQ(compute_comp.bindings[0].count, 0u);  // runtime-sized descriptor array
  EXPECT_EQ(compute_comp.spec_constant_count, 0u);
  EXPECT_EQ(compute_comp.spec_constants, nullptr);
}

}  // namespace
}  // namespace relume::shaders
