// load_gltf(): file access confined to the model's folder, the GLB container, a pre-pass over the
// JSON for what tinygltf 2.7 would trip over before we can validate (docs/MEASURED.md), the tinygltf parse,
// validation, decoding, and the images (decoded by engine/image, never by tinygltf).
#include <algorithm>
#include <cstring>
#include <fstream>
#include <optional>
#include <set>
#include <span>
#include <sstream>
#include <system_error>

#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

#include "prerender/model/gltf_scene.h"

namespace relume::prerender {
namespace {

using gltf::Context;
using Json = nlohmann::json;

constexpr int kMaxJsonDepth = 64;  // tinygltf turns extras/extensions into Values recursively
// Names the process limit when the bound is it (LoadOptions may set its own).
std::string file_limit_hint(uint64_t max_bytes) {
  return max_bytes == current_limits().file_bytes ? " (" + limit_hint("file_bytes", max_bytes) + ")" : std::string();
}
const std::set<std::string> kSupportedExtensions = {"KHR_texture_transform", "KHR_materials_unlit",
                                                    "KHR_mesh_quantization"};

// --- Files: every read goes through here --------------------------------------------------------

struct ModelFiles {
  std::filesystem::path folder;  // canonical; nothing outside it is read
  std::string folder_prefix;     // folder + "/", as tinygltf joins paths
  uint64_t max_bytes = 0;
  std::string refusal;  // the first reason a tinygltf FS callback was refused, for its error
};

bool is_data_uri(std::string_view uri) { return uri.substr(0, 5) == "data:"; }

std::string n(uint64_t value) { return std::to_string(value); }

// Strict percent-decoding: "%" must be followed by two hex digits, and nothing may decode to NUL.
std::optional<std::string> percent_decode(std::string_view uri, std::string* problem) {
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    char c = uri[i];
    if (c == '%') {
      int hi = i + 2 < uri.size() ? hex(uri[i + 1]) : -1;
      int lo = i + 2 < uri.size() ? hex(uri[i + 2]) : -1;
      if (hi < 0 || lo < 0) return *problem = "invalid percent-escape", std::nullopt;
      c = char(hi * 16 + lo);
      i += 2;
    }
    if (c == '\0') return *problem = "contains a NUL byte", std::nullopt;
    out += c;
  }
  return out;
}

// A decoded URI that may name a file: relative, no scheme, no "..", no empty segments.
std::optional<std::string> relative_path_problem(std::string_view path) {
  if (path.empty()) return "is empty";
  if (path.find('\0') != std::string_view::npos) return "contains a NUL byte";
  if (path.front() == '/') return "is an absolute path";
  if (path.find('\\') != std::string_view::npos) return "contains a backslash";
  size_t first_end = path.find('/');
  if (path.substr(0, first_end).find(':') != std::string_view::npos)
    return "has a URI scheme (only relative paths and data: URIs are allowed)";
  for (size_t start = 0; start <= path.size();) {
    size_t end = std::min(path.find('/', start), path.size());
    std::string_view segment = path.substr(start, end - start);
    if (segment == "..") return "contains '..' (files must lie in the model's folder)";
    if (segment.empty()) return "contains an empty path segment";
    start = end + 1;
  }
  return std::nullopt;
}

// Checks a relative path and returns the canonical file it names, or sets `problem`.
std::optional<std::filesystem::path> resolve(const ModelFiles& files, const std::string& relative,
                                             std::string* problem) {
  if (auto bad = relative_path_problem(relative)) return *problem = *bad, std::nullopt;
  std::error_code ec;
  std::filesystem::path path = std::filesystem::canonical(files.folder / relative, ec);
  if (ec) return *problem = "cannot be opened: " + ec.message(), std::nullopt;
  // A symbolic link may point anywhere: the target must still be inside the folder.
  auto [f, p] = std::mismatch(files.folder.begin(), files.folder.end(), path.begin(), path.end());
  if (f != files.folder.end()) return *problem = "resolves outside the model's folder", std::nullopt;
  std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec || status.type() != std::filesystem::file_type::regular)
    return *problem = "is not a regular file", std::nullopt;
  uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) return *problem = "cannot be sized: " + ec.message(), std::nullopt;
  if (size > files.max_bytes)
    return *problem = "is " + std::to_string(size) + " bytes, above the limit of " + std::to_string(files.max_bytes) +
                      file_limit_hint(files.max_bytes),
           std::nullopt;
  return path;
}

// Reads a file already resolved (regular, within the size limit).
bool read_file(const std::filesystem::path& path, uint64_t max_bytes, std::vector<unsigned char>* out,
               std::string* problem) {
  std::error_code ec;
  uint64_t size = std::filesystem::file_size(path, ec);
  if (ec || size > max_bytes) return *problem = "cannot be read within the size limit", false;
  std::ifstream in(path, std::ios::binary);
  out->resize(size);
  if (!in || !in.read(reinterpret_cast<char*>(out->data()), std::streamsize(size)))
    return *problem = "cannot be read", false;
  return true;
}

// tinygltf's FS callbacks. tinygltf joins the base folder we give it with the decoded URI, and then
// tries "./" + URI (the working directory): only paths under the folder are accepted.
std::optional<std::filesystem::path> resolve_callback(ModelFiles& files, const std::string& joined) {
  if (joined.compare(0, files.folder_prefix.size(), files.folder_prefix) != 0) return std::nullopt;
  std::string relative = joined.substr(files.folder_prefix.size()), problem;
  auto path = resolve(files, relative, &problem);
  if (!path && files.refusal.empty()) files.refusal = "'" + relative + "' " + problem;
  return path;
}

bool fs_file_exists(const std::string& path, void* user) {
  return resolve_callback(*static_cast<ModelFiles*>(user), path).has_value();
}

std::string fs_expand_path(const std::string& path, void*) { return path; }  // no ~ or $VAR expansion

bool fs_read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  ModelFiles& files = *static_cast<ModelFiles*>(user);
  auto resolved = resolve_callback(files, path);
  std::string problem = "refused";
  if (!resolved || !read_file(*resolved, files.max_bytes, out, &problem)) {
    if (err) *err += problem;
    return false;
  }
  return true;
}

bool fs_write_whole_file(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "the loader never writes files";
  return false;
}

// tinygltf calls this for data-URI images (with the decoded bytes: kept for us to decode later) and
// for bufferView images (with a pointer we never read: those are decoded from validated ranges).
bool keep_image_bytes(tinygltf::Image* image, int, std::string*, std::string*, int, int, const unsigned char* bytes,
                      int size, void*) {
  if (image->bufferView < 0 && bytes && size > 0) image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

// --- GLB container ------------------------------------------------------------------------------

struct Container {
  std::string_view json;
  bool binary = false;
  uint64_t bin_length = 0;   // 0: no BIN chunk (or an empty one)
  uint64_t used_length = 0;  // header, JSON and BIN chunks: all tinygltf gets to see
};

uint32_t read_u32(const std::vector<unsigned char>& bytes, size_t offset) {
  uint32_t value = 0;
  std::memcpy(&value, bytes.data() + offset, 4);  // GLB is little-endian, like every host we build for
  return value;
}

// Checks the GLB header and chunk table strictly (tinygltf 2.7 lets a BIN chunk header run 8 bytes past
// the declared length, and refuses an empty BIN chunk that the spec allows), so that tinygltf only
// sees a sound container: header, JSON chunk and a non-empty BIN chunk.
Container split_container(const std::vector<unsigned char>& bytes, const Context& ctx) {
  if (bytes.size() < 4 || std::memcmp(bytes.data(), "glTF", 4) != 0)
    return {std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), false, 0, bytes.size()};
  if (bytes.size() < 20) ctx.fail("GLB", "the file is too short for a GLB header");
  uint32_t version = read_u32(bytes, 4), length = read_u32(bytes, 8);
  if (version != 2)
    ctx.fail("GLB", "container version " + std::to_string(version) + " is not supported (glTF 2.0 uses 2)");
  if (length != bytes.size())
    ctx.fail("GLB", "header length " + std::to_string(length) + " does not match the file size " +
                        std::to_string(bytes.size()));
  uint32_t json_length = read_u32(bytes, 12);
  if (read_u32(bytes, 16) != 0x4E4F534Au) ctx.fail("GLB", "the first chunk is not JSON");
  if (json_length == 0 || uint64_t(json_length) > length - 20u)
    ctx.fail("GLB", "JSON chunk length " + std::to_string(json_length) + " does not fit the file");
  Container container{std::string_view(reinterpret_cast<const char*>(bytes.data()) + 20, json_length), true, 0,
                      20ull + json_length};
  for (uint64_t offset = 20ull + json_length; offset < length;) {
    if (length - offset < 8) ctx.fail("GLB", "truncated chunk header at byte " + std::to_string(offset));
    uint32_t chunk_length = read_u32(bytes, size_t(offset)), type = read_u32(bytes, size_t(offset) + 4);
    if (uint64_t(chunk_length) > length - offset - 8)
      ctx.fail("GLB", "chunk at byte " + std::to_string(offset) + " (" + std::to_string(chunk_length) +
                          " bytes) runs past the end of the file");
    if (chunk_length % 4 != 0) ctx.fail("GLB", "chunk at byte " + std::to_string(offset) + " is not padded to 4 bytes");
    if (type == 0x004E4942u) {
      if (offset != 20ull + json_length) ctx.fail("GLB", "the BIN chunk must follow the JSON chunk");
      container.bin_length = chunk_length;
      if (chunk_length > 0) container.used_length = offset + 8 + chunk_length;
    }
    offset += 8ull + chunk_length;  // other chunk types are skipped, as the spec says
  }
  return container;
}

// --- JSON pre-pass ------------------------------------------------------------------------------

std::optional<uint64_t> json_uint(const Json& object, const char* key) {
  auto it = object.find(key);
  if (it == object.end() || !it->is_number_unsigned()) return std::nullopt;
  return it->get<uint64_t>();
}

const Json& json_array(const Json& root, const char* key) {
  static const Json empty = Json::array();
  auto it = root.find(key);
  return it != root.end() && it->is_array() ? *it : empty;
}

// What tinygltf does not check or gets wrong before our validation can run: required extensions,
// file URIs (tinygltf would follow "../", absolute paths and the working directory), and image
// bufferView ranges (tinygltf forms a pointer into the buffer without checking them).
void pre_pass(const Json& root, const ModelFiles& files, const Container& container, Context& ctx) {
  if (!root.is_object()) ctx.fail("", "not a glTF file: the JSON root is not an object");
  auto asset = root.find("asset");
  if (asset == root.end() || !asset->is_object()) ctx.fail("asset", "missing: not a glTF file");
  auto version = asset->find("version");
  if (version == asset->end() || !version->is_string() || version->get<std::string>().rfind("2.", 0) != 0)
    ctx.fail("asset.version", (version != asset->end() ? version->dump() : "missing") + ": only glTF 2.x is supported");

  const Json& required = json_array(root, "extensionsRequired");
  for (size_t i = 0; i < required.size(); ++i) {
    std::string name = required[i].is_string() ? required[i].get<std::string>() : required[i].dump();
    if (!kSupportedExtensions.count(name)) ctx.fail("extensionsRequired", name + " is not supported");
  }
  const Json& used = json_array(root, "extensionsUsed");
  for (const Json& e : used) {
    std::string name = e.is_string() ? e.get<std::string>() : e.dump();
    if (name == "KHR_mesh_quantization") ctx.quantization = true;
    if (!kSupportedExtensions.count(name)) ctx.warn("extensionsUsed: " + name + " is not supported; ignored");
  }

  auto check_uri = [&](const Json& object, const std::string& path) {
    auto uri = object.find("uri");
    if (uri == object.end()) return;
    if (!uri->is_string()) ctx.fail(path + ".uri", "is not a string");
    const std::string& text = uri->get_ref<const std::string&>();
    if (is_data_uri(text)) return;
    if (text.find('+') != std::string::npos)  // tinygltf's URL decoder turns '+' into a space
      ctx.fail(path + ".uri", "'" + text + "' contains '+': write it as %2B");
    std::string problem;
    auto decoded = percent_decode(text, &problem);
    if (decoded && resolve(files, *decoded, &problem)) return;
    ctx.fail(path + ".uri", "'" + text + "' " + problem);
  };
  const Json& buffers = json_array(root, "buffers");
  for (size_t i = 0; i < buffers.size(); ++i) {
    std::string path = "buffers[" + std::to_string(i) + "]";
    if (!buffers[i].is_object()) ctx.fail(path, "is not an object");
    auto length = json_uint(buffers[i], "byteLength");
    if (!length) ctx.fail(path + ".byteLength", "missing or not an unsigned integer");
    if (!buffers[i].contains("uri")) {
      if (!container.binary || i != 0) ctx.fail(path + ".uri", "missing (only a GLB's first buffer may omit it)");
      if (*length > container.bin_length)
        ctx.fail(path + ".byteLength",
                 n(*length) + " is more than the GLB's BIN chunk holds (" + n(container.bin_length) + " bytes)");
      if (*length == 0) ctx.fail(path + ".byteLength", "is 0");
    }
    check_uri(buffers[i], path);
  }
  // Fields tinygltf would refuse with a message that names no object, or check after reading others.
  const Json& views = json_array(root, "bufferViews");
  for (size_t i = 0; i < views.size(); ++i) {
    std::string path = "bufferViews[" + n(i) + "]";
    if (!views[i].is_object()) ctx.fail(path, "is not an object");
    for (const char* key : {"buffer", "byteLength"})
      if (!json_uint(views[i], key)) ctx.fail(path + "." + key, "missing or not an unsigned integer");
    for (const char* key : {"byteOffset", "byteStride"})
      if (views[i].contains(key) && !json_uint(views[i], key)) ctx.fail(path + "." + key, "is not an unsigned integer");
  }
  const Json& accessors = json_array(root, "accessors");
  for (size_t i = 0; i < accessors.size(); ++i)
    if (accessors[i].is_object() && accessors[i].contains("bufferView")) {
      auto view = json_uint(accessors[i], "bufferView");
      if (!view || *view >= views.size())
        ctx.fail("accessors[" + n(i) + "].bufferView", "no such bufferView (the file has " + n(views.size()) + ")");
    }
  const Json& meshes = json_array(root, "meshes");
  for (size_t i = 0; i < meshes.size(); ++i) {
    if (!meshes[i].is_object()) ctx.fail("meshes[" + n(i) + "]", "is not an object");
    const Json& primitives = json_array(meshes[i], "primitives");
    for (size_t p = 0; p < primitives.size(); ++p)
      if (primitives[p].is_object() && primitives[p].contains("indices")) {
        auto index = json_uint(primitives[p], "indices");
        if (!index || *index >= accessors.size())
          ctx.fail("meshes[" + n(i) + "].primitives[" + n(p) + "].indices",
                   "no such accessor (the file has " + n(accessors.size()) + ")");
      }
  }
  const Json& images = json_array(root, "images");
  for (size_t i = 0; i < images.size(); ++i) {
    std::string path = "images[" + std::to_string(i) + "]";
    if (!images[i].is_object()) ctx.fail(path, "is not an object");
    check_uri(images[i], path);
    if (!images[i].contains("bufferView")) continue;
    auto view = json_uint(images[i], "bufferView");
    if (!view || *view >= views.size() || !views[*view].is_object())
      ctx.fail(path + ".bufferView", "no such bufferView (the file has " + std::to_string(views.size()) + ")");
    const Json& v = views[*view];
    auto buffer = json_uint(v, "buffer");
    auto offset = v.contains("byteOffset") ? json_uint(v, "byteOffset") : std::optional<uint64_t>(0);
    auto length = json_uint(v, "byteLength");
    std::string view_path = "bufferViews[" + std::to_string(*view) + "]";
    if (!buffer || *buffer >= buffers.size()) ctx.fail(view_path + ".buffer", "no such buffer");
    if (!offset || !length) ctx.fail(view_path, "byteOffset/byteLength missing or not unsigned integers");
    uint64_t buffer_length = *json_uint(buffers[*buffer], "byteLength");
    if (*offset > buffer_length || *length > buffer_length - *offset)
      ctx.fail(path + ".bufferView",
               "bufferView " + std::to_string(*view) + " runs past the end of buffer " + std::to_string(*buffer));
  }
}

Json parse_json(std::string_view text, const Context& ctx) {
  Json::parser_callback_t limit_depth = [&](int depth, Json::parse_event_t, Json&) {
    if (depth > kMaxJsonDepth) ctx.fail("", "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    return true;
  };
  try {
    return Json::parse(text.begin(), text.end(), limit_depth);
  } catch (const Json::parse_error& e) {
    // The library's own text names its internals; the user needs to know what the file is not.
    ctx.fail("", "not a glTF file: neither a GLB container nor valid JSON (syntax error at byte " +
                     std::to_string(e.byte) + ")");
  } catch (const Json::exception& e) {
    ctx.fail("", std::string("not a glTF file: invalid JSON (") + e.what() + ")");
  }
}

// --- Images -------------------------------------------------------------------------------------

CpuImage decode_gltf_image(const tinygltf::Model& model, size_t index, const ModelFiles& files,
                           const LoadOptions& options, const Context& ctx) {
  const tinygltf::Image& image = model.images[index];
  std::string path = "images[" + std::to_string(index) + "]";
  std::vector<unsigned char> file_bytes;
  std::span<const unsigned char> bytes(image.image);
  if (image.bufferView >= 0) {  // range validated against the buffer in validate()
    const tinygltf::BufferView& view = model.bufferViews[size_t(image.bufferView)];
    bytes = std::span(model.buffers[size_t(view.buffer)].data).subspan(view.byteOffset, view.byteLength);
  } else if (!image.uri.empty()) {  // tinygltf keeps uri only for external files
    std::string problem;
    auto decoded = percent_decode(image.uri, &problem);
    auto resolved = decoded ? resolve(files, *decoded, &problem) : std::nullopt;
    if (!resolved || !read_file(*resolved, files.max_bytes, &file_bytes, &problem))
      ctx.fail(path + ".uri", "'" + image.uri + "' " + problem);
    bytes = file_bytes;
  }
  try {
    return decode_image_memory(std::as_bytes(bytes), path, ReadLimits{options.max_image_dimension});
  } catch (const ImageFileError& e) {
    ctx.fail("", e.what());  // already starts with "images[i]: "
  }
}

Wrap wrap_mode(int gl) {
  if (gl == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return Wrap::clamp_to_edge;
  if (gl == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) return Wrap::mirrored_repeat;
  return Wrap::repeat;
}

// Mipmapped minification filters keep their base filter (NEAREST_MIPMAP_* -> nearest).
Filter filter_mode(int gl) {
  return gl == TINYGLTF_TEXTURE_FILTER_NEAREST || gl == TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST ||
                 gl == TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR
             ? Filter::nearest
             : Filter::linear;
}

void split_lines(const std::string& text, const std::string& prefix, std::vector<std::string>& out) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty()) out.push_back(prefix + line);
}

}  // namespace

std::unique_ptr<Model> load_gltf(const std::filesystem::path& file, const LoadOptions& options) {
  auto result = std::make_unique<gltf::GltfModel>();
  Context ctx{file, &result->warnings_, false, options.up_axis};

  // The model file itself may be anywhere; the files it references must lie next to it.
  std::error_code ec;
  std::filesystem::path canonical = std::filesystem::canonical(file, ec);
  if (ec) ctx.fail("", "cannot open: " + ec.message());
  if (std::filesystem::status(canonical, ec).type() != std::filesystem::file_type::regular)
    ctx.fail("", "not a regular file");
  ModelFiles files{canonical.parent_path(), "", options.max_file_bytes, {}};
  files.folder_prefix = files.folder.string() + "/";
  std::vector<unsigned char> bytes;
  std::string problem;
  uint64_t size = std::filesystem::file_size(canonical, ec);
  if (ec) ctx.fail("", "cannot be sized: " + ec.message());
  if (size > options.max_file_bytes)
    ctx.fail("", "the file is " + n(size) + " bytes, above the limit of " + n(options.max_file_bytes) +
                     file_limit_hint(options.max_file_bytes));
  if (!read_file(canonical, options.max_file_bytes, &bytes, &problem)) ctx.fail("", problem);

  Container container = split_container(bytes, ctx);
  pre_pass(parse_json(container.json, ctx), files, container, ctx);
  if (container.used_length < bytes.size()) {     // drop an empty BIN chunk and unknown chunks
    bytes.resize(size_t(container.used_length));  // shrinking keeps container.json valid
    uint32_t length = uint32_t(bytes.size());
    std::memcpy(bytes.data() + 8, &length, 4);
  }

  tinygltf::TinyGLTF parser;
  parser.SetFsCallbacks({&fs_file_exists, &fs_expand_path, &fs_read_whole_file, &fs_write_whole_file, &files});
  parser.SetImageLoader(&keep_image_bytes, nullptr);
  tinygltf::Model model;
  std::string error, warning;
  bool ok = false;
  try {
    std::string base = files.folder.string();
    ok = container.binary
             ? parser.LoadBinaryFromMemory(&model, &error, &warning, bytes.data(), unsigned(bytes.size()), base)
             : parser.LoadASCIIFromString(&model, &error, &warning, container.json.data(),
                                          unsigned(container.json.size()), base);
  } catch (const std::exception& e) {  // e.g. std::out_of_range from buffer code paths
    error = e.what();
  }
  if (!ok) {
    std::string reason = files.refusal.empty() ? error : files.refusal + " (" + error + ")";
    while (!reason.empty() && (reason.back() == '\n' || reason.back() == ' ')) reason.pop_back();
    ctx.fail("", "cannot parse: " + (reason.empty() ? std::string("unknown tinygltf error") : reason));
  }
  split_lines(warning, "tinygltf: ", result->warnings_);

  gltf::validate(model, ctx);
  std::vector<int> used_textures = gltf::decode(model, ctx, *result);

  // Decode each image once, even when several textures share it.
  std::vector<std::optional<CpuImage>> images(model.images.size());
  for (int t : used_textures) {
    const tinygltf::Texture& texture = model.textures[size_t(t)];
    auto& image = images[size_t(texture.source)];
    if (!image) image = decode_gltf_image(model, size_t(texture.source), files, options, ctx);
    Texture out;
    out.image = *image;
    if (texture.sampler >= 0) {
      const tinygltf::Sampler& sampler = model.samplers[size_t(texture.sampler)];
      out.wrap_s = wrap_mode(sampler.wrapS);
      out.wrap_t = wrap_mode(sampler.wrapT);
      out.mag_filter = filter_mode(sampler.magFilter);
      out.min_filter = filter_mode(sampler.minFilter);
    }
    result->textures_.push_back(std::move(out));
  }
  return result;
}

}  // namespace relume::prerender
