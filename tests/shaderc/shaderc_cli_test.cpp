// Runs the built relume-shaderc on the shaders in data/ and checks what it writes and prints.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cctype>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path kShaderc = RELUME_SHADERC_PATH;
const fs::path kData = RELUME_SHADERC_TEST_DATA;
const fs::path kSpirvVal = RELUME_SPIRV_VAL;

std::string read_file(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream contents;
  contents << file.rdbuf();
  return contents.str();
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

RunResult run(const fs::path& program, const std::vector<std::string>& args, const fs::path& log_dir) {
  fs::path out = log_dir / "stdout.txt", err = log_dir / "stderr.txt";
  std::string command = shell_quote(program.string());
  for (const std::string& a : args) command += " " + shell_quote(a);
  command += " >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string());
  int status = std::system(command.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// Each test gets an empty folder of its own (ctest may run them in parallel).
class ShadercCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    work = fs::path(RELUME_SHADERC_TEST_TMP) / info->name();
    fs::remove_all(work);
    fs::create_directories(work / "logs");
    gen = work / "gen";
  }

  // Compiles data/<name> into gen/relume_shaders/<id>.{h,cpp} plus depfile and SPIR-V.
  RunResult compile(const std::string& name, std::vector<std::string> extra = {}) {
    std::string id = name;
    for (char& c : id)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    header = gen / "relume_shaders" / (id + ".h");
    source = gen / "relume_shaders" / (id + ".cpp");
    depfile = gen / (id + ".d");
    spv = gen / (id + ".spv");
    std::vector<std::string> args = {
        "--input",       (kData / name).string(),
        "--name",        name,
        "--include-dir", (kData / "include").string(),
        "--out-header",  header.string(),
        "--out-source",  source.string(),
        "--depfile",     depfile.string(),
        "--spv",         spv.string(),
    };
    args.insert(args.end(), extra.begin(), extra.end());
    return run(kShaderc, args, work / "logs");
  }

  // Failures must not leave outputs (or temp files) behind.
  void expect_no_outputs() {
    if (!fs::exists(gen)) return;
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(gen))
      EXPECT_FALSE(e.is_regular_file()) << "left behind: " << e.path();
  }

  fs::path work, gen, header, source, depfile, spv;
};

TEST_F(ShadercCli, CompilesGoodShaderWithIncludes) {
  RunResult r = compile("good.frag");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");

  std::string h = read_file(header);
  EXPECT_EQ(h.rfind("// generated from shaders/glsl/good.frag by relume-shaderc; do not edit\n", 0), 0u) << h;
  EXPECT_TRUE(contains(h, "#pragma once"));
  EXPECT_TRUE(contains(h, "#include \"shader_blob.h\""));
  EXPECT_TRUE(contains(h, "namespace relume::shaders {"));
  EXPECT_TRUE(contains(h, "extern const ShaderBlob good_frag;"));
  EXPECT_TRUE(contains(h, "inline constexpr uint32_t good_frag_push_constant_size = 48;"));
  EXPECT_TRUE(contains(h, "inline constexpr uint32_t good_frag_set_tex = 1;"));
  EXPECT_TRUE(contains(h, "inline constexpr uint32_t good_frag_binding_tex = 2;"));
  EXPECT_TRUE(contains(h, "inline constexpr uint32_t good_frag_binding_Globals = 4;")) << "nameless block: block name";
  EXPECT_TRUE(contains(h, "inline constexpr uint32_t good_frag_spec_SAMPLES = 3;"));
  EXPECT_TRUE(contains(h, "inline constexpr uint32_t good_frag_spec_USE_FOG = 7;"));

  std::string s = read_file(source);
  EXPECT_TRUE(contains(s, "#include \"good_frag.h\""));
  EXPECT_TRUE(contains(s, "0x07230203,")) << "SPIR-V magic";
  EXPECT_TRUE(contains(s, "const ShaderBlob good_frag = {"));
  EXPECT_TRUE(contains(s, ".name = \"good.frag\","));
  EXPECT_TRUE(contains(s, ".stage = VK_SHADER_STAGE_FRAGMENT_BIT,"));
  EXPECT_TRUE(contains(s, ".entry_point = \"main\","));
  EXPECT_TRUE(contains(s, ".push_constant_size = 48,"));
  EXPECT_TRUE(contains(s, ".binding_count = 8,"));
  EXPECT_TRUE(contains(s, ".spec_constant_count = 2,"));
  // Sorted by (set, binding); arrays carry their size.
  const char* bindings =
      "    {0, 0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, \"camera\"},\n"
      "    {0, 1, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, 4, \"layers\"},\n"
      "    {0, 3, VK_DESCRIPTOR_TYPE_SAMPLER, 1, \"linear_sampler\"},\n"
      "    {0, 4, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, \"Globals\"},\n"
      "    {1, 2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, \"tex\"},\n"
      "    {2, 0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, \"lights\"},\n"
      "    {2, 1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, \"out_image\"},\n"
      "    {3, 0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 2, \"shadow_maps\"},\n";
  EXPECT_TRUE(contains(s, bindings)) << s.substr(s.find("good_frag_bindings"));
  EXPECT_TRUE(contains(s, "    {3, \"SAMPLES\"},\n    {7, \"USE_FOG\"},\n"));

  // The code words in the source are exactly the .spv file.
  std::string bytes = read_file(spv);
  ASSERT_EQ(bytes.size() % 4, 0u);
  EXPECT_TRUE(contains(s, ".code_word_count = " + std::to_string(bytes.size() / 4) + ","));
}

TEST_F(ShadercCli, DepfileListsShaderAndEveryInclude) {
  ASSERT_EQ(compile("good.frag").exit_code, 0);
  std::string d = read_file(depfile);
  EXPECT_EQ(d.rfind(spv.string() + ":", 0), 0u) << "target is the .spv (first output): " << d;
  EXPECT_TRUE(contains(d, (kData / "good.frag").string()));
  EXPECT_TRUE(contains(d, (kData / "common" / "lighting.h").string()));
  EXPECT_TRUE(contains(d, (kData / "common" / "constants.h").string())) << "nested, relative to lighting.h";
  EXPECT_TRUE(contains(d, (kData / "include" / "palette.h").string())) << "found via --include-dir";
  EXPECT_FALSE(contains(d, "broken"));
}

TEST_F(ShadercCli, SubfolderNameAndParentRelativeInclude) {
  RunResult r = compile("sub/bar.vert");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(read_file(header), "extern const ShaderBlob sub_bar_vert;"));
  EXPECT_TRUE(contains(read_file(header), "sub_bar_vert_push_constant_size = 0;"));
  EXPECT_TRUE(contains(read_file(source), ".stage = VK_SHADER_STAGE_VERTEX_BIT,"));
  EXPECT_TRUE(contains(read_file(source), ".bindings = nullptr,"));
  EXPECT_TRUE(contains(read_file(depfile), (kData / "common" / "constants.h").string()));
}

TEST_F(ShadercCli, VertexPushBlockWithMat4AndUniformBufferArray) {
  RunResult r = compile("vertex.vert");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(read_file(header), "vertex_vert_push_constant_size = 100;"));  // 64 + 16 + 16 + 4
  EXPECT_TRUE(contains(read_file(source), "{0, 0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 3, \"bones\"},"));
}

TEST_F(ShadercCli, ComputeTexelBuffersRuntimeArrayAndDefines) {
  RunResult r = compile("compute.comp", {"-DWORKGROUP=64"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string s = read_file(source);
  EXPECT_TRUE(contains(s, ".stage = VK_SHADER_STAGE_COMPUTE_BIT,"));
  EXPECT_TRUE(contains(s, "{0, 0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 0, \"data\"},")) << "unsized array: count 0";
  EXPECT_TRUE(contains(s, "{0, 1, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 1, \"input_texels\"},"));
  EXPECT_TRUE(contains(s, "{0, 2, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, 1, \"output_texels\"},"));
  EXPECT_TRUE(contains(read_file(header), "compute_comp_push_constant_size = 4;"));
}

TEST_F(ShadercCli, ComputeWithoutDefineFailsAtErrorDirective) {
  RunResult r = compile("compute.comp");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, (kData / "compute.comp").string() + ":5: error:")) << r.err;
  expect_no_outputs();
}

TEST_F(ShadercCli, RejectsBrokenShaderWithFileAndLine) {
  RunResult r = compile("broken.frag");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, (kData / "broken.frag").string() + ":7: error:")) << r.err;
  EXPECT_TRUE(contains(r.err, "undefined_thing")) << r.err;
  expect_no_outputs();
}

TEST_F(ShadercCli, ErrorInIncludedHeaderNamesTheHeader) {
  RunResult r = compile("broken_include.frag");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, (kData / "bad" / "broken.h").string() + ":3: error:")) << r.err;
  EXPECT_TRUE(contains(r.err, "not_declared_here")) << r.err;
  expect_no_outputs();
}

TEST_F(ShadercCli, MissingIncludeIsReported) {
  RunResult r = compile("missing_include.frag");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, (kData / "missing_include.frag").string() + ":3: error:")) << r.err;
  EXPECT_TRUE(contains(r.err, "nope/does_not_exist.h")) << r.err;
  expect_no_outputs();
}

TEST_F(ShadercCli, FailedRebuildKeepsPreviousOutputsIntact) {
  ASSERT_EQ(compile("good.frag").exit_code, 0);
  std::string before = read_file(source);
  // Same outputs, broken input: nothing may be half-overwritten.
  std::vector<std::string> args = {"--input",      (kData / "broken.frag").string(),
                                   "--name",       "good.frag",
                                   "--out-header", header.string(),
                                   "--out-source", source.string()};
  EXPECT_EQ(run(kShaderc, args, work / "logs").exit_code, 1);
  EXPECT_EQ(read_file(source), before);
}

TEST_F(ShadercCli, UnchangedCppOutputsAreNotRewritten) {
  ASSERT_EQ(compile("good.frag").exit_code, 0);
  fs::file_time_type header_time = fs::last_write_time(header);
  fs::file_time_type source_time = fs::last_write_time(source);
  fs::file_time_type old = fs::file_time_type::clock::now() - std::chrono::hours(1);
  fs::last_write_time(spv, old);
  ASSERT_EQ(compile("good.frag").exit_code, 0);
  EXPECT_EQ(fs::last_write_time(header), header_time);
  EXPECT_EQ(fs::last_write_time(source), source_time);
  EXPECT_GT(fs::last_write_time(spv), old) << "the depfile target is always refreshed";
}

TEST_F(ShadercCli, DepfileTargetIsHeaderWithoutSpv) {
  fs::path h = gen / "x.h", d = gen / "x.d";
  std::vector<std::string> args = {
      "--input",      (kData / "sub/bar.vert").string(), "--name",    "sub/bar.vert", "--out-header", h.string(),
      "--out-source", (gen / "x.cpp").string(),          "--depfile", d.string()};
  ASSERT_EQ(run(kShaderc, args, work / "logs").exit_code, 0);
  EXPECT_EQ(read_file(d).rfind(h.string() + ":", 0), 0u) << read_file(d);
}

TEST_F(ShadercCli, UsageErrorsExitWithTwo) {
  fs::path logs = work / "logs";
  EXPECT_EQ(run(kShaderc, {}, logs).exit_code, 2);
  EXPECT_EQ(run(kShaderc, {"--bogus"}, logs).exit_code, 2);
  RunResult no_outputs = run(kShaderc, {"--input", (kData / "good.frag").string(), "--name", "good.frag"}, logs);
  EXPECT_EQ(no_outputs.exit_code, 2);
  EXPECT_TRUE(contains(no_outputs.err, "--out-header")) << no_outputs.err;
  RunResult bad_stage = run(kShaderc,
                            {"--input", (kData / "include" / "palette.h").string(), "--name", "palette.h",
                             "--out-header", (gen / "a.h").string(), "--out-source", (gen / "a.cpp").string()},
                            logs);
  EXPECT_EQ(bad_stage.exit_code, 2);
  EXPECT_TRUE(contains(bad_stage.err, "stage")) << bad_stage.err;
  EXPECT_EQ(run(kShaderc, {"--input", (kData / "good.frag").string(), "-D1BAD=2"}, logs).exit_code, 2);
  expect_no_outputs();
}

TEST_F(ShadercCli, SpirvValAcceptsEveryGoodShader) {
  struct Case {
    std::string name;
    std::vector<std::string> extra;
  };
  const Case cases[] = {
      {"good.frag", {}}, {"vertex.vert", {}}, {"compute.comp", {"-DWORKGROUP=64"}}, {"sub/bar.vert", {}}};
  for (const Case& c : cases) {
    RunResult r = compile(c.name, c.extra);
    ASSERT_EQ(r.exit_code, 0) << c.name << ": " << r.err;
    RunResult val = run(kSpirvVal, {"--target-env", "vulkan1.3", spv.string()}, work / "logs");
    EXPECT_EQ(val.exit_code, 0) << c.name << ": " << val.out << val.err;
  }
}

}  // namespace
