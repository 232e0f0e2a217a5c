#include "compile.h"

#include <cctype>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string_view>

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>
#include <spirv-tools/libspirv.hpp>

namespace fs = std::filesystem;

namespace relume::shaderc {
namespace {

// A runaway include cycle should end in a clear error, not a stack overflow.
constexpr size_t kMaxIncludeDepth = 32;

bool read_text_file(const fs::path& path, std::string& text) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return false;
  std::ostringstream contents;
  contents << file.rdbuf();
  text = contents.str();
  return !file.bad();
}

bool file_exists(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

// Resolves "x.h" next to the including file first, then in the include dirs, like a C compiler.
// The resolved absolute path is handed back to glslang as the header name, so its diagnostics
// (and our depfile) name real files.
class FileIncluder : public glslang::TShader::Includer {
 public:
  explicit FileIncluder(const std::vector<fs::path>& include_dirs) : include_dirs_(include_dirs) {}

  IncludeResult* includeLocal(const char* header_name, const char* includer_name, size_t depth) override {
    if (depth > kMaxIncludeDepth) return nullptr;  // includeSystem reports it
    fs::path candidate = fs::path(includer_name).parent_path() / header_name;
    return file_exists(candidate) ? open(candidate) : nullptr;
  }

  IncludeResult* includeSystem(const char* header_name, const char* /*includer_name*/, size_t depth) override {
    if (depth > kMaxIncludeDepth)
      return failure("include depth exceeds " + std::to_string(kMaxIncludeDepth) + " (recursive #include?)");
    for (const fs::path& dir : include_dirs_) {
      fs::path candidate = dir / header_name;
      if (file_exists(candidate)) return open(candidate);
    }
    std::string dirs;
    for (const fs::path& dir : include_dirs_) dirs += (dirs.empty() ? "" : ", ") + dir.string();
    return failure(std::string("cannot find include file \"") + header_name +
                   "\" next to the including file or in the include dirs (" + (dirs.empty() ? "none" : dirs) + ")");
  }

  void releaseInclude(IncludeResult* result) override {
    if (!result) return;
    delete static_cast<std::string*>(result->userData);
    delete result;
  }

  const std::vector<fs::path>& opened() const { return opened_; }

 private:
  IncludeResult* open(const fs::path& candidate) {
    fs::path path = fs::absolute(candidate).lexically_normal();
    auto text = std::make_unique<std::string>();
    if (!read_text_file(path, *text)) return failure("cannot read include file " + path.string());
    bool seen = false;
    for (const fs::path& p : opened_) seen = seen || p == path;
    if (!seen) opened_.push_back(path);
    std::string* data = text.release();
    return new IncludeResult(path.string(), data->data(), data->size(), data);
  }

  // An empty header name tells glslang the include failed; the data is the message it prints.
  IncludeResult* failure(std::string message) {
    auto* data = new std::string(std::move(message));
    return new IncludeResult("", data->data(), data->size(), data);
  }

  std::vector<fs::path> include_dirs_;
  std::vector<fs::path> opened_;
};

EShLanguage glslang_stage(VkShaderStageFlagBits stage) {
  switch (stage) {
    case VK_SHADER_STAGE_VERTEX_BIT: return EShLangVertex;
    case VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT: return EShLangTessControl;
    case VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT: return EShLangTessEvaluation;
    case VK_SHADER_STAGE_GEOMETRY_BIT: return EShLangGeometry;
    case VK_SHADER_STAGE_FRAGMENT_BIT: return EShLangFragment;
    default: return EShLangCompute;
  }
}

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

// Finds "<file>:<line>: " at the start of a glslang message; the file name may itself contain ':'.
bool split_location(std::string_view text, std::string_view& file, std::string_view& line, std::string_view& message) {
  for (size_t colon = text.find(':'); colon != std::string_view::npos; colon = text.find(':', colon + 1)) {
    size_t digits = colon + 1;
    while (digits < text.size() && std::isdigit(static_cast<unsigned char>(text[digits]))) ++digits;
    if (colon == 0 || digits == colon + 1 || digits >= text.size() || text[digits] != ':') continue;
    file = text.substr(0, colon);
    line = text.substr(colon + 1, digits - colon - 1);
    message = text.substr(digits + 1);
    while (!message.empty() && message.front() == ' ') message.remove_prefix(1);
    return true;
  }
  return false;
}

// Rewrites glslang's "ERROR: file:12: msg" lines as "file:12: error: msg" so editors and CI
// annotate the right line. Returns true when any error was printed.
bool print_info_log(const char* log, const fs::path& main_file, bool failed) {
  bool any_error = false;
  std::istringstream lines(log ? log : "");
  for (std::string raw; std::getline(lines, raw);) {
    std::string_view text = raw;
    while (!text.empty() && (text.back() == '\r' || text.back() == ' ')) text.remove_suffix(1);
    if (text.empty()) continue;

    std::string_view severity = failed ? "error" : "warning";
    if (starts_with(text, "ERROR: ")) {
      severity = "error";
      text.remove_prefix(7);
    } else if (starts_with(text, "WARNING: ")) {
      severity = "warning";
      text.remove_prefix(9);
    } else if (starts_with(text, "NOTE: ")) {
      severity = "note";
      text.remove_prefix(6);
    }
    // glslang's summaries ("1 compilation errors.  No code generated.", "'' : compilation
    // terminated") repeat nothing useful.
    if (text.find("compilation errors.") != std::string_view::npos ||
        text.find("compilation warnings.") != std::string_view::npos ||
        text.find("'' : compilation terminated") != std::string_view::npos)
      continue;
    any_error = any_error || severity == "error";

    std::string_view file, line, message;
    if (split_location(text, file, line, message)) {
      // A string number instead of a name ("-1:3") is the preamble, i.e. the -D defines.
      bool preamble = file.find_first_not_of("-0123456789") == std::string_view::npos;
      std::string where = preamble ? main_file.string() : std::string(file) + ":" + std::string(line);
      std::fprintf(stderr, "%s: %.*s: %s%.*s\n", where.c_str(), int(severity.size()), severity.data(),
                   preamble ? "in -D defines: " : "", int(message.size()), message.data());
    } else {
      std::fprintf(stderr, "%s: %.*s: %.*s\n", main_file.string().c_str(), int(severity.size()), severity.data(),
                   int(text.size()), text.data());
    }
  }
  return any_error;
}

void print_error(const fs::path& file, const std::string& message) {
  std::fprintf(stderr, "%s: error: %s\n", file.string().c_str(), message.c_str());
}

}  // namespace

bool stage_from_path(const fs::path& path, VkShaderStageFlagBits& stage) {
  std::string ext = path.extension().string();
  if (ext == ".vert")
    stage = VK_SHADER_STAGE_VERTEX_BIT;
  else if (ext == ".frag")
    stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  else if (ext == ".comp")
    stage = VK_SHADER_STAGE_COMPUTE_BIT;
  else if (ext == ".geom")
    stage = VK_SHADER_STAGE_GEOMETRY_BIT;
  else if (ext == ".tesc")
    stage = VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT;
  else if (ext == ".tese")
    stage = VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT;
  else
    return false;
  return true;
}

const char* stage_bit_name(VkShaderStageFlagBits stage) {
  switch (stage) {
    case VK_SHADER_STAGE_VERTEX_BIT: return "VK_SHADER_STAGE_VERTEX_BIT";
    case VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT: return "VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT";
    case VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT: return "VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT";
    case VK_SHADER_STAGE_GEOMETRY_BIT: return "VK_SHADER_STAGE_GEOMETRY_BIT";
    case VK_SHADER_STAGE_FRAGMENT_BIT: return "VK_SHADER_STAGE_FRAGMENT_BIT";
    case VK_SHADER_STAGE_COMPUTE_BIT: return "VK_SHADER_STAGE_COMPUTE_BIT";
    default: return "VK_SHADER_STAGE_ALL";
  }
}

bool compile_glsl(const CompileOptions& options, VkShaderStageFlagBits stage, CompileOutput& out) {
  const fs::path& input = options.input;
  std::string source;
  if (!read_text_file(input, source)) {
    print_error(input, "cannot read shader source");
    return false;
  }

  // Shaders get #include without spelling out the extension; -D defines follow it.
  std::string preamble = "#extension GL_GOOGLE_include_directive : require\n";
  for (const Define& d : options.defines) preamble += "#define " + d.name + " " + d.value + "\n";

  EShLanguage lang = glslang_stage(stage);
  glslang::TShader shader(lang);
  std::string input_name = input.string();
  const char* strings[] = {source.c_str()};
  const int lengths[] = {int(source.size())};
  const char* names[] = {input_name.c_str()};
  shader.setStringsWithLengthsAndNames(strings, lengths, names, 1);
  shader.setPreamble(preamble.c_str());
  shader.setEntryPoint("main");
  shader.setEnvInput(glslang::EShSourceGlsl, lang, glslang::EShClientVulkan, 100);
  shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_3);
  shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_6);

  auto messages = EShMessages(EShMsgSpvRules | EShMsgVulkanRules);
  FileIncluder includer(options.include_dirs);
  bool parsed = shader.parse(GetDefaultResources(), 100, false, messages, includer);
  if (print_info_log(shader.getInfoLog(), input, !parsed) || !parsed) return false;

  const glslang::TIntermediate* parsed_ir = shader.getIntermediate();
  if (parsed_ir->getProfile() == EEsProfile || parsed_ir->getVersion() < 450) {
    print_error(input, "relume shaders need '#version 450' or newer (desktop GLSL)");
    return false;
  }

  glslang::TProgram program;
  program.addShader(&shader);
  bool linked = program.link(messages);
  if (print_info_log(program.getInfoLog(), input, !linked) || !linked) return false;

  // No optimizer and no stripping: OpName survives so validation-layer messages name variables.
  glslang::SpvOptions spv_options;
  spv_options.disableOptimizer = true;
  spv_options.stripDebugInfo = false;
  spv::SpvBuildLogger logger;
  out.spirv.clear();
  glslang::GlslangToSpv(*program.getIntermediate(lang), out.spirv, &logger, &spv_options);
  std::string spv_messages = logger.getAllMessages();
  if (!spv_messages.empty()) print_info_log(spv_messages.c_str(), input, false);

  // Validate here so a bad module fails the build instead of the first vkCreateShaderModule.
  bool valid = true;
  spvtools::SpirvTools tools(SPV_ENV_VULKAN_1_3);
  tools.SetMessageConsumer([&](spv_message_level_t level, const char*, const spv_position_t&, const char* message) {
    bool is_error = level == SPV_MSG_FATAL || level == SPV_MSG_INTERNAL_ERROR || level == SPV_MSG_ERROR;
    std::fprintf(stderr, "%s: %s: SPIR-V validation: %s\n", input.string().c_str(), is_error ? "error" : "warning",
                 message);
    valid = valid && !is_error;
  });
  if (!tools.Validate(out.spirv) || !valid) return false;

  out.dependencies.clear();
  out.dependencies.push_back(input);
  for (const fs::path& header : includer.opened()) out.dependencies.push_back(header);
  return true;
}

}  // namespace relume::shaderc
