// Every SPIR-V module embedded in the binaries passes spirv-val for the Vulkan environment we target.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "shader_blob.h"

namespace relume::test {
namespace {

TEST(EmbeddedSpirv, EveryModulePassesSpirvVal) {
  auto shaders = relume::shaders::all_shaders();
  ASSERT_GE(shaders.size(), 4u);
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("relume-spirv-val-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const relume::shaders::ShaderBlob* blob : shaders) {
    SCOPED_TRACE(blob->name);
    ASSERT_GT(blob->code_word_count, 5u);
    EXPECT_EQ(blob->code[0], 0x07230203u) << "SPIR-V magic number";
    std::filesystem::path file = dir / (std::string(blob->name) + ".spv");
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary)
        .write(reinterpret_cast<const char*>(blob->code), long(blob->code_size_bytes()));
    std::string command = std::string(RELUME_SPIRV_VAL) + " --target-env vulkan1.3 '" + file.string() + "' 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string output;
    char buffer[512];
    while (fgets(buffer, sizeof buffer, pipe)) output += buffer;
    int status = pclose(pipe);
    EXPECT_EQ(status, 0) << output;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace relume::test
