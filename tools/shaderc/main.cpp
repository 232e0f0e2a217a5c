// relume-shaderc: compiles one GLSL shader to SPIR-V with the glslang library and writes a C++
// header/source pair holding the words plus reflected bindings, so shaders are linked into the
// binaries rather than loaded from disk. kUsage below documents the command line.
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <glslang/Public/ShaderLang.h>

#include "compile.h"
#include "reflect.h"

namespace fs = std::filesystem;
using namespace relume::shaderc;

namespace {

constexpr int kExitCompileError = 1;
constexpr int kExitUsage = 2;

const char* kUsage =
    "usage: relume-shaderc --input FILE --name NAME --out-header FILE --out-source FILE\n"
    "                      [--include-dir DIR]... [-DNAME[=VALUE]]... [--depfile FILE] [--spv FILE]\n"
    "                      [--source-label TEXT]\n"
    "\n"
    "  --input FILE         GLSL source (#version 450+); the stage comes from the extension:\n"
    "                       .vert .frag .comp .geom .tesc .tese\n"
    "  --name NAME          blob name, the path relative to shaders/glsl (e.g. sub/bar.vert);\n"
    "                       the C++ identifier is NAME with non-alphanumerics as '_' (sub_bar_vert)\n"
    "  --include-dir DIR    searched for #include \"...\" after the including file's folder\n"
    "  -DNAME[=VALUE]       #define NAME VALUE (VALUE defaults to 1); also -D NAME=VALUE\n"
    "  --out-header FILE    generated header (extern ShaderBlob + reflected constants)\n"
    "  --out-source FILE    generated source (SPIR-V words + reflection tables)\n"
    "  --depfile FILE       Make-style depfile listing the input and every include; its target\n"
    "                       is --spv when given, else --out-header\n"
    "  --spv FILE           also write the SPIR-V binary (always rewritten, unlike the C++ files)\n"
    "  --source-label TEXT  path shown in the generated banner (default shaders/glsl/NAME)\n";

struct Args {
  fs::path input;
  std::string name;
  std::vector<fs::path> include_dirs;
  std::vector<Define> defines;
  fs::path out_header;
  fs::path out_source;
  fs::path depfile;
  fs::path spv;
  std::string source_label;
};

int usage_error(const std::string& message) {
  std::fprintf(stderr, "relume-shaderc: error: %s (see --help)\n", message.c_str());
  return kExitUsage;
}

bool is_identifier(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return true;
}

// Same rule as CMake's string(MAKE_C_IDENTIFIER), which the registry generator uses.
std::string c_identifier(const std::string& s) {
  std::string id;
  if (!s.empty() && std::isdigit(static_cast<unsigned char>(s[0]))) id += '_';
  for (char c : s) id += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return id;
}

bool parse_define(const std::string& text, Define& define) {
  size_t eq = text.find('=');
  define.name = text.substr(0, eq);
  define.value = eq == std::string::npos ? "1" : text.substr(eq + 1);
  return is_identifier(define.name);
}

// Returns 0 on success, otherwise the exit code (after printing why).
int parse_args(int argc, char** argv, Args& args) {
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return kExitUsage;
  }
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    }

    // -DNAME=VALUE or -D NAME=VALUE
    if (arg.rfind("-D", 0) == 0) {
      std::string text = arg.substr(2);
      if (text.empty()) {
        if (i + 1 >= argc) return usage_error("-D needs NAME[=VALUE]");
        text = argv[++i];
      }
      Define define;
      if (!parse_define(text, define)) return usage_error("bad define '" + text + "': NAME must be an identifier");
      args.defines.push_back(define);
      continue;
    }

    // --option VALUE or --option=VALUE
    std::string option = arg, value;
    bool has_value = false;
    if (size_t eq = arg.find('='); arg.rfind("--", 0) == 0 && eq != std::string::npos) {
      option = arg.substr(0, eq);
      value = arg.substr(eq + 1);
      has_value = true;
    }
    auto take_value = [&]() -> bool {
      if (has_value) return true;
      if (i + 1 >= argc) return false;
      value = argv[++i];
      return true;
    };

    if (option == "--define") {
      Define define;
      if (!take_value() || !parse_define(value, define))
        return usage_error("--define needs NAME[=VALUE] with NAME an identifier");
      args.defines.push_back(define);
      continue;
    }

    struct PathOption {
      const char* flag;
      fs::path* path;
    };
    const PathOption path_options[] = {
        {"--input", &args.input},
        {"--out-header", &args.out_header},
        {"--out-source", &args.out_source},
        {"--depfile", &args.depfile},
        {"--spv", &args.spv},
    };
    bool matched = false;
    for (const PathOption& p : path_options) {
      if (option != p.flag) continue;
      if (!take_value() || value.empty()) return usage_error(option + " needs a value");
      *p.path = value;
      matched = true;
    }
    if (matched) continue;

    if (option == "--name" || option == "--source-label" || option == "--include-dir") {
      if (!take_value() || value.empty()) return usage_error(option + " needs a value");
      if (option == "--name")
        args.name = value;
      else if (option == "--source-label")
        args.source_label = value;
      else
        args.include_dirs.push_back(fs::absolute(value).lexically_normal());
      continue;
    }
    return usage_error("unknown argument '" + arg + "'");
  }

  if (args.input.empty()) return usage_error("--input is required");
  if (args.name.empty()) return usage_error("--name is required");
  if (args.out_header.empty() || args.out_source.empty())
    return usage_error("--out-header and --out-source are required");
  if (args.source_label.empty()) args.source_label = "shaders/glsl/" + args.name;
  return 0;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string banner(const Args& args) {
  return "// generated from " + args.source_label + " by relume-shaderc; do not edit\n";
}

std::string generate_header(const Args& args, const std::string& id, const Reflection& r) {
  std::ostringstream h;
  h << banner(args) << "#pragma once\n\n#include \"shader_blob.h\"\n\nnamespace relume::shaders {\n\n";
  h << "extern const ShaderBlob " << id << ";\n\n";
  h << "inline constexpr uint32_t " << id << "_push_constant_size = " << r.push_constant_size << ";\n";

  // Named constants let C++ build descriptor writes and layouts without repeating numbers.
  std::vector<std::string> emitted;
  auto emit = [&](const std::string& constant, uint32_t value) {
    for (const std::string& e : emitted)
      if (e == constant) return;  // two resources that sanitize to one name: keep the first
    emitted.push_back(constant);
    h << "inline constexpr uint32_t " << constant << " = " << value << ";\n";
  };
  for (const Binding& b : r.bindings) {
    if (b.name.empty()) continue;
    std::string var = c_identifier(b.name);
    emit(id + "_set_" + var, b.set);
    emit(id + "_binding_" + var, b.binding);
  }
  for (const SpecConstant& s : r.spec_constants)
    if (!s.name.empty()) emit(id + "_spec_" + c_identifier(s.name), s.id);

  h << "\n}  // namespace relume::shaders\n";
  return h.str();
}

std::string generate_source(const Args& args, const std::string& id, const fs::path& header_include,
                            VkShaderStageFlagBits stage, const std::vector<uint32_t>& words, const Reflection& r) {
  std::ostringstream s;
  s << banner(args) << "#include " << quoted(header_include.generic_string()) << "\n\n";
  s << "namespace relume::shaders {\nnamespace {\n\n";

  s << "const uint32_t " << id << "_code[" << words.size() << "] = {\n";
  char hex[16];
  for (size_t i = 0; i < words.size(); ++i) {
    std::snprintf(hex, sizeof(hex), "0x%08x,", words[i]);
    s << ((i % 8) == 0 ? "    " : " ") << hex << ((i % 8) == 7 || i + 1 == words.size() ? "\n" : "");
  }
  s << "};\n";

  if (!r.bindings.empty()) {
    s << "\nconst ReflectedBinding " << id << "_bindings[" << r.bindings.size() << "] = {\n";
    for (const Binding& b : r.bindings)
      s << "    {" << b.set << ", " << b.binding << ", " << descriptor_type_name(b.type) << ", " << b.count << ", "
        << quoted(b.name) << "},\n";
    s << "};\n";
  }
  if (!r.spec_constants.empty()) {
    s << "\nconst ReflectedSpecConstant " << id << "_spec_constants[" << r.spec_constants.size() << "] = {\n";
    for (const SpecConstant& c : r.spec_constants) s << "    {" << c.id << ", " << quoted(c.name) << "},\n";
    s << "};\n";
  }
  s << "\n}  // namespace\n\n";

  // Designated initializers: a reordered ShaderBlob breaks the build instead of scrambling fields.
  s << "const ShaderBlob " << id << " = {\n";
  s << "    .name = " << quoted(args.name) << ",\n";
  s << "    .stage = " << stage_bit_name(stage) << ",\n";
  s << "    .entry_point = \"main\",\n";
  s << "    .code = " << id << "_code,\n";
  s << "    .code_word_count = " << words.size() << ",\n";
  s << "    .bindings = " << (r.bindings.empty() ? "nullptr" : id + "_bindings") << ",\n";
  s << "    .binding_count = " << r.bindings.size() << ",\n";
  s << "    .spec_constants = " << (r.spec_constants.empty() ? "nullptr" : id + "_spec_constants") << ",\n";
  s << "    .spec_constant_count = " << r.spec_constants.size() << ",\n";
  s << "    .push_constant_size = " << r.push_constant_size << ",\n";
  s << "};\n\n}  // namespace relume::shaders\n";
  return s.str();
}

// Make syntax: spaces and '#' need a backslash, '$' doubles.
std::string depfile_escape(const std::string& path) {
  std::string out;
  for (char c : path) {
    if (c == ' ' || c == '#') out += '\\';
    if (c == '$') out += '$';
    out += c;
  }
  return out;
}

std::string generate_depfile(const fs::path& target, const std::vector<fs::path>& deps) {
  std::string d = depfile_escape(target.string()) + ":";
  for (const fs::path& dep : deps) d += " \\\n  " + depfile_escape(dep.string());
  return d + "\n";
}

bool file_has_contents(const fs::path& path, const std::string& contents) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return false;
  std::ostringstream existing;
  existing << file.rdbuf();
  return existing.str() == contents;
}

// Writes via a temp file + rename so a crash or full disk never leaves a truncated output.
// With `keep_identical`, an identical file is left untouched so its includers do not recompile
// (Ninja runs custom commands with restat and prunes what depends on unchanged outputs).
bool write_file(const fs::path& path, const std::string& contents, bool keep_identical) {
  if (keep_identical && file_has_contents(path, contents)) return true;
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  fs::path temp = path;
  temp += ".tmp-" + std::to_string(getpid());
  {
    std::ofstream file(temp, std::ios::binary | std::ios::trunc);
    file.write(contents.data(), std::streamsize(contents.size()));
    file.close();
    if (!file) {
      fs::remove(temp, ec);
      std::fprintf(stderr, "%s: error: cannot write file\n", path.string().c_str());
      return false;
    }
  }
  fs::rename(temp, path, ec);
  if (ec) {
    fs::remove(temp, ec);
    std::fprintf(stderr, "%s: error: cannot replace file\n", path.string().c_str());
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (int rc = parse_args(argc, argv, args)) return rc;

  VkShaderStageFlagBits stage;
  if (!stage_from_path(args.input, stage))
    return usage_error("cannot tell the shader stage of '" + args.input.string() +
                       "': use .vert .frag .comp .geom .tesc or .tese");

  CompileOptions options;
  options.input = fs::absolute(args.input).lexically_normal();
  options.include_dirs = args.include_dirs;
  options.defines = args.defines;

  glslang::InitializeProcess();
  CompileOutput compiled;
  bool ok = compile_glsl(options, stage, compiled);
  glslang::FinalizeProcess();
  if (!ok) return kExitCompileError;

  Reflection reflection;
  std::string error;
  if (!reflect_spirv(compiled.spirv, reflection, error)) {
    std::fprintf(stderr, "%s: error: reflection failed: %s\n", options.input.string().c_str(), error.c_str());
    return kExitCompileError;
  }

  std::string id = c_identifier(args.name);
  // The source includes its header by a path relative to itself, so no include dir is assumed.
  fs::path source_dir = fs::absolute(args.out_source).parent_path();
  fs::path header_include = fs::absolute(args.out_header).lexically_relative(source_dir);
  std::string header = generate_header(args, id, reflection);
  std::string source = generate_source(args, id, header_include, stage, compiled.spirv, reflection);

  // Everything is generated in memory first: a failed compile writes nothing.
  bool written = write_file(args.out_header, header, true) && write_file(args.out_source, source, true);
  // The .spv is always rewritten and is the depfile's target, so the build tool sees the command
  // as done even when the C++ outputs kept their old timestamps (Make has no restat).
  if (written && !args.spv.empty()) {
    std::string bytes(reinterpret_cast<const char*>(compiled.spirv.data()), compiled.spirv.size() * sizeof(uint32_t));
    written = write_file(args.spv, bytes, false);
  }
  // Last, so a depfile only exists for outputs that were written.
  if (written && !args.depfile.empty()) {
    const fs::path& target = args.spv.empty() ? args.out_header : args.spv;
    written = write_file(args.depfile, generate_depfile(target, compiled.dependencies), false);
  }
  return written ? 0 : kExitCompileError;
}
