// The validation plumbing itself: if the messenger stopped counting, every other test would pass
// vacuously, so this test makes the layer complain on purpose and expects to hear it.
#include <gtest/gtest.h>

#include "engine/gpu/context.h"

namespace relume::test {
namespace {

TEST(Validation, MessagesAreCounted) {
  gpu::Instance instance({.validation = true});
  ASSERT_TRUE(instance.validation_enabled());
  gpu::Device device(instance, {});
  ASSERT_EQ(instance.validation_counts().total(), 0u);

  // A buffer with no usage flags breaks VUID-VkBufferCreateInfo-usage-requiredbitmask.
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = 256;
  info.usage = 0;
  VkBuffer buffer = VK_NULL_HANDLE;
  testing::internal::CaptureStderr();
  VkResult result = vkCreateBuffer(device.get(), &info, nullptr, &buffer);
  std::string printed = testing::internal::GetCapturedStderr();
  if (result == VK_SUCCESS) vkDestroyBuffer(device.get(), buffer, nullptr);
  EXPECT_GE(instance.validation_counts().errors.load(), 1u);
  EXPECT_NE(printed.find("VUID-VkBufferCreateInfo-usage-requiredbitmask"), std::string::npos) << printed;
}

}  // namespace
}  // namespace relume::test
