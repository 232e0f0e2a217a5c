// The CLI's frame writer: frames land in order, every one complete, and a failed write stops the
// sequence with its error instead of being lost on the writer thread.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "cli/frame_writer.h"

namespace relume {
namespace {

CpuImage frame(uint8_t value) {
  CpuImage image = CpuImage::make(64, 32, 4, PixelType::u8);
  for (std::byte& b : image.pixels) b = std::byte(value);
  return image;
}

std::filesystem::path scratch(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("relume-frame-writer-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(FrameWriter, WritesEveryFrameInOrder) {
  const std::filesystem::path dir = scratch("order");
  cli::FrameWriter writer({.png_compression = 2}, 2);
  std::vector<std::filesystem::path> written;
  for (int i = 0; i < 12; ++i) {
    writer.push(dir / ("f" + std::to_string(i) + ".png"), frame(uint8_t(i * 20)));
    for (auto& f : writer.take_written()) written.push_back(f);
  }
  writer.finish();
  for (auto& f : writer.take_written()) written.push_back(f);
  ASSERT_EQ(written.size(), 12u);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(written[size_t(i)], dir / ("f" + std::to_string(i) + ".png"));
    CpuImage back = read_png_file(written[size_t(i)]);
    EXPECT_EQ(back.u8(10, 10, 0), uint8_t(i * 20));
  }
  std::filesystem::remove_all(dir);
}

TEST(FrameWriter, AFailedWriteIsRethrownAndStopsTheSequence) {
  const std::filesystem::path dir = scratch("fail");
  cli::FrameWriter writer({}, 1);
  writer.push(dir / "missing-folder" / "f0.png", frame(1));  // the folder does not exist
  EXPECT_THROW(
      {
        for (int i = 1; i < 50; ++i) writer.push(dir / ("f" + std::to_string(i) + ".png"), frame(2));
        writer.finish();
      },
      ImageFileError);
  EXPECT_FALSE(std::filesystem::exists(dir / "missing-folder" / "f0.png"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace relume
