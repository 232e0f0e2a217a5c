// A test that talks to Vulkan: validation is always on and any message fails the test.
#pragma once

#include <memory>

#include <gtest/gtest.h>

#include "engine/gpu/context.h"

namespace relume::test {

class GpuTest : public ::testing::Test {
 protected:
  void SetUp() override {
    instance_ = std::make_unique<gpu::Instance>(gpu::InstanceDesc{.validation = true});
    ASSERT_TRUE(instance_->validation_enabled());
    device_ = std::make_unique<gpu::Device>(*instance_, gpu::DeviceDesc{});
    RecordProperty("device", device_->info().name);
    RecordProperty("driver", device_->info().driver_info);
  }
  void TearDown() override {
    device_.reset();  // destruction is validated too
    EXPECT_EQ(instance_->validation_counts().errors.load(), 0u) << "validation errors (printed above)";
    EXPECT_EQ(instance_->validation_counts().warnings.load(), 0u) << "validation warnings (printed above)";
    instance_.reset();
  }
  const gpu::Device& device() const { return *device_; }

  std::unique_ptr<gpu::Instance> instance_;
  std::unique_ptr<gpu::Device> device_;
};

}  // namespace relume::test
