#include "bench/gl2/gl2_renderer.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "bench/gl2/gl2_shaders.h"
#include "engine/atlas/binary_tree_packer.h"
#include "engine/lighting/light_binning.h"
#include "engine/runtime/renderer.h"
#include "engine/runtime/sprite_pages.h"

namespace relume::gl2 {

std::string_view name(Variant v) {
  switch (v) {
    case Variant::initial: return "initial";
    case Variant::cpu_speed: return "cpu-speed";
    case Variant::uniforms: return "uniforms";
    case Variant::glstate: return "glstate";
    case Variant::tex_packing: return "tex-packing";
    case Variant::vbo_packing: return "vbo-packing";
    case Variant::fshader_if: return "fshader-if";
    case Variant::bbox_attrib: return "bbox-attrib";
    case Variant::cull_pixels: return "cull-pixels";
    case Variant::less_lights: return "less-lights";
  }
  return "?";
}

LightLimits light_limits(Variant v) { return v >= Variant::less_lights ? LightLimits{2, 6} : LightLimits{4, 8}; }

namespace {

std::string hex(unsigned v) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%04X", v);
  return text;
}

const char* egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
    default: return "unknown EGL error";
  }
}

[[noreturn]] void egl_fail(const std::string& call) {
  const EGLint e = eglGetError();
  throw Gl2Error(call + " failed: " + egl_error_name(e) + " (" + hex(unsigned(e)) + ")");
}

const char* gl_error_name(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
    case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    default: return "unknown GL error";
  }
}

// KHR_debug's error messages (synchronous, so on the thread that made the failing call): they say
// which call failed and why, which glGetError alone does not.
thread_local std::vector<std::string> t_debug_errors;

void GLAPIENTRY on_debug_message(GLenum, GLenum type, GLuint, GLenum, GLsizei length, const GLchar* message,
                                 const void*) {
  if (type != GL_DEBUG_TYPE_ERROR || t_debug_errors.size() >= 8) return;
  t_debug_errors.emplace_back(message, length >= 0 ? size_t(length) : std::strlen(message));
}

// Builds its message only on failure: a frame's check allocates nothing.
void check_gl(std::string_view where) {
  GLenum e = glGetError();
  if (e == GL_NO_ERROR) {
    t_debug_errors.clear();
    return;
  }
  std::string message = std::string(where) + ": " + gl_error_name(e) + " (" + hex(e) + ")";
  for (int i = 0; i < 8 && (e = glGetError()) != GL_NO_ERROR; ++i) message += std::string(", ") + gl_error_name(e);
  for (const std::string& m : t_debug_errors) message += "; " + m;
  t_debug_errors.clear();
  throw Gl2Error(message);
}

std::string gl_string(GLenum what) {
  const GLubyte* s = glGetString(what);
  return s ? reinterpret_cast<const char*>(s) : "";
}

std::string client_extensions() {
  const char* s = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  return s && *s ? s : "none";
}

// eglTerminate ends every context on the display, and one surfaceless display is shared by the process:
// the last Context terminates it.
int g_live_contexts = 0;

}  // namespace

struct Context::State {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  ~State() {
    if (context != EGL_NO_CONTEXT) {
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display, context);
    }
    if (display != EGL_NO_DISPLAY && --g_live_contexts == 0) {
      eglTerminate(display);
      eglReleaseThread();
    }
  }
};

Context::Context() : state_(std::make_unique<State>()) {
  if (!epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_EXT_platform_base") ||
      !epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless"))
    throw Gl2Error("EGL: no EGL_MESA_platform_surfaceless (client extensions: " +
                   client_extensions() + ")");
  EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) egl_fail("eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA)");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) egl_fail("eglInitialize(surfaceless display)");
  state_->display = display;
  ++g_live_contexts;
  if (!epoxy_has_egl_extension(display, "EGL_KHR_surfaceless_context"))
    throw Gl2Error("EGL: the surfaceless display has no EGL_KHR_surfaceless_context");
  if (!eglBindAPI(EGL_OPENGL_API)) egl_fail("eglBindAPI(EGL_OPENGL_API)");

  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  if (!eglChooseConfig(display, config_attribs, &config, 1, &configs)) egl_fail("eglChooseConfig(EGL_OPENGL_BIT)");
  if (configs == 0) {
    if (!epoxy_has_egl_extension(display, "EGL_KHR_no_config_context"))
      throw Gl2Error("eglChooseConfig: no config renders desktop OpenGL");
    config = EGL_NO_CONFIG_KHR;
  }
  // No version asked: Mesa then gives its newest compatibility profile, which runs GL 2.1 code unchanged.
  const EGLint context_attribs[] = {EGL_NONE};
  state_->context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
  if (state_->context == EGL_NO_CONTEXT) egl_fail("eglCreateContext(desktop OpenGL)");
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, state_->context))
    egl_fail("eglMakeCurrent(EGL_NO_SURFACE)");

  if (epoxy_gl_version() < 21) throw Gl2Error("GL_VERSION " + version() + ": the GL2 path needs OpenGL 2.1");
  // The off-screen target only (a GL2 game draws to its window): core FBOs or ARB_framebuffer_object.
  if (epoxy_gl_version() < 30 && !epoxy_has_gl_extension("GL_ARB_framebuffer_object"))
    throw Gl2Error("GL_VERSION " + version() + ": no framebuffer objects (GL 3.0 or GL_ARB_framebuffer_object)");
  if (epoxy_gl_version() >= 43 || epoxy_has_gl_extension("GL_KHR_debug")) {
    glDebugMessageCallback(on_debug_message, nullptr);
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
  }
  check_gl("GL context setup");
}

Context::~Context() = default;

std::string Context::renderer() const { return gl_string(GL_RENDERER); }
std::string Context::version() const { return gl_string(GL_VERSION); }

namespace {

// What each variant does differently; every variant includes the ones before it.
struct Features {
  bool no_frame_allocations, cache_uniforms, state_once, tex_pages, vbo_pages, shader_if, bbox_attrib, clip;
  LightLimits limits;
};

Features features(Variant v) {
  return {v >= Variant::cpu_speed,  v >= Variant::uniforms,    v >= Variant::glstate,
          v >= Variant::tex_packing, v >= Variant::vbo_packing, v >= Variant::fshader_if,
          v >= Variant::bbox_attrib, v >= Variant::cull_pixels, light_limits(v)};
}

constexpr GLuint kAttribCorner = 0, kAttribTexel = 1, kAttribBoxMin = 2, kAttribBoxSize = 3;
constexpr uint32_t kPageSize = 1024, kPagePadding = 1;  // as the Vulkan renderer's sprite pages
constexpr uint32_t kNone = ~0u;

// The box is in every vertex (the paper's 6 floats a vertex), read from bbox-attrib on.
struct Vertex {
  float corner[2];  // image px relative to the sprite's origin
  float texel[2];   // texels of the facing's texture or page
  float box_min[3];
  float box_size[3];
};

struct TextureSet {  // one facing's (before tex-packing) or one sprite page's
  GLuint color = 0, normal = 0, offset = 0;
  uint32_t width = 0, height = 0;
};

struct Buffers {  // one facing's (before vbo-packing) or one page's
  GLuint vbo = 0, ibo = 0;
};

struct FacingGl {
  uint32_t textures = kNone, buffers = kNone;
  uintptr_t first_index = 0;  // byte offset of its 6 indices in the index buffer
};

struct SpriteGl {
  const runtime::SpriteTexels* texels = nullptr;
  runtime::PagedSprite paged;  // what runtime::nearest_facing and the placement read, rects in texture texels
  std::vector<FacingGl> facings;
};

enum class UniformType : uint8_t { vec2, vec3, vec4, int1, int2 };

struct Uniform {
  GLint location = -1;  // -1: not in this variant's program
  UniformType type = UniformType::vec3;
  GLsizei count = 1;
  bool valid = false;  // `last` holds what was set this frame
  std::array<std::byte, 8 * 3 * 4> last{};
};

struct Uniforms {
  Uniform view, origin, quad, position, box_min, box_size, inv_size, clip_min, clip_max, ambient, dir_toward,
      dir_colour, point_position, point_colour, point_falloff, light_count, color, normal, offset;
};

// The light uniforms' contents, slots in the frame's order; unused slots stay 0 (no colour: they add nothing).
struct FrameLights {
  std::array<float, 3> ambient{};
  std::array<float, 4 * 3> dir_toward{}, dir_colour{};
  std::array<float, 8 * 3> point_position{}, point_colour{}, point_falloff{};
  std::array<GLint, 2> count{};
  uint32_t dropped = 0;
};

void put(float* out, const glm::dvec3& v) { out[0] = float(v.x), out[1] = float(v.y), out[2] = float(v.z); }

// As the Vulkan renderer's prepare_lights/to_gpu: unit directions, colour * intensity, camera-relative
// positions, a point light of intensity <= 0 and a negative k read as the reference reads them.
FrameLights pack_lights(const lighting::LightSet* lights, const glm::dvec3& centre, LightLimits limits) {
  FrameLights l;
  if (!lights) return l;
  const glm::dvec3 ambient = lighting::clamp_radiance(glm::dvec3(lights->ambient.colour));
  l.ambient = {float(ambient.r), float(ambient.g), float(ambient.b)};
  uint32_t nd = 0, np = 0;
  for (const lighting::DirectionalLight& d : lights->directional) {
    const std::optional<glm::dvec3> toward = lighting::unit_direction(d.toward);
    if (!toward) continue;  // no direction: adds nothing (the reference), takes no slot
    if (nd == limits.directional) {
      ++l.dropped;
      continue;
    }
    put(&l.dir_toward[3 * nd], *toward);
    put(&l.dir_colour[3 * nd], lighting::clamp_radiance(glm::dvec3(d.colour) * double(d.intensity)));
    ++nd;
  }
  for (const lighting::PointLight& p : lights->point) {
    if (np == limits.point) {
      ++l.dropped;
      continue;
    }
    const double intensity = p.intensity > 0.0f ? double(p.intensity) : 0.0;
    put(&l.point_position[3 * np], p.position - centre);
    put(&l.point_colour[3 * np], lighting::clamp_radiance(glm::dvec3(p.colour) * intensity));
    put(&l.point_falloff[3 * np], {std::max(double(p.k), 0.0), double(p.range), double(uint32_t(p.falloff))});
    ++np;
  }
  l.dropped += uint32_t(lights->spot.size());  // the paper's renderer has no spot lights
  l.count = {GLint(nd), GLint(np)};
  return l;
}

// One object as drawn: prepare_object() of engine/runtime/renderer.cpp, in double, for the paper's quads.
struct Placed {
  const SpriteGl* sprite = nullptr;
  uint32_t facing = 0;
  glm::vec2 origin{0.0f};
  glm::vec3 position{0.0f};  // camera-relative
  glm::vec3 box_min{0.0f}, box_size{0.0f};
  glm::vec4 quad{-1e9f, -1e9f, 1e9f, 1e9f};  // cull-pixels: the screen rect the quad is cut to
  glm::vec3 clip_min{-1e30f}, clip_max{1e30f};  // cull-pixels: offset-texture space
  uint64_t area = 0;
};

std::optional<Placed> place(const SpriteGl& s, const runtime::CpuObject& object, const lighting::View& view,
                            view::Placement placement, bool clip) {
  const runtime::PagedSprite& sprite = s.paged;
  if (sprite.facings.empty()) return std::nullopt;
  const double zoom = view.zoom;
  const uint32_t facing = runtime::nearest_facing(sprite, object.rotation_deg, object.pose).index;
  const runtime::PagedFacing& f = sprite.facings[facing];
  if (f.empty) return std::nullopt;
  const glm::dvec2 o = runtime::placed_origin(view, placement, sprite, object.position);
  double x0 = o.x + zoom * (f.trim_x - sprite.origin_x), y0 = o.y + zoom * (f.trim_y - sprite.origin_y);
  double x1 = x0 + zoom * f.rect.w, y1 = y0 + zoom * f.rect.h;
  const glm::dvec3 box_size = sprite.box_max - sprite.box_min;
  Placed p;
  if (clip && object.clip) {
    double cx0 = 1e300, cy0 = 1e300, cx1 = -1e300, cy1 = -1e300;
    for (int c = 0; c < 8; ++c) {
      const glm::dvec3 corner{c & 1 ? object.clip->max.x : object.clip->min.x,
                              c & 2 ? object.clip->max.y : object.clip->min.y,
                              c & 4 ? object.clip->max.z : object.clip->min.z};
      const glm::dvec2 sc = lighting::to_screen(view, object.position + corner);
      cx0 = std::min(cx0, sc.x), cy0 = std::min(cy0, sc.y), cx1 = std::max(cx1, sc.x), cy1 = std::max(cy1, sc.y);
    }
    const glm::dvec4 q{std::floor(cx0) - 1.0, std::floor(cy0) - 1.0, std::ceil(cx1) + 1.0, std::ceil(cy1) + 1.0};
    p.quad = glm::vec4(q);
    x0 = std::max(x0, q.x), y0 = std::max(y0, q.y), x1 = std::min(x1, q.z), y1 = std::min(y1, q.w);
    // In the offset texture's space, in double, so texels on a clip plane are decided as the reference does.
    p.clip_min = glm::vec3(glm::clamp((object.clip->min - sprite.box_min) / box_size, glm::dvec3(-1e30), glm::dvec3(1e30)));
    p.clip_max = glm::vec3(glm::clamp((object.clip->max - sprite.box_min) / box_size, glm::dvec3(-1e30), glm::dvec3(1e30)));
  }
  if (x1 <= std::max(x0, 0.0) || y1 <= std::max(y0, 0.0) || x0 >= view.width || y0 >= view.height) return std::nullopt;
  p.sprite = &s;
  p.facing = facing;
  p.origin = glm::vec2(o);
  p.position = glm::vec3(object.position - view.centre);
  p.box_min = glm::vec3(sprite.box_min);
  p.box_size = glm::vec3(box_size);
  p.area = uint64_t(std::max(0.0, std::min(x1, double(view.width)) - std::max(x0, 0.0)) *
                    std::max(0.0, std::min(y1, double(view.height)) - std::max(y0, 0.0)));
  return p;
}

GLuint compile(GLenum stage, const std::string& source) {
  const GLuint shader = glCreateShader(stage);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    std::array<char, 4096> log{};
    glGetShaderInfoLog(shader, GLsizei(log.size()), nullptr, log.data());
    glDeleteShader(shader);
    throw Gl2Error(std::string("glCompileShader(") + (stage == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                   "): " + log.data());
  }
  return shader;
}

GLuint create_texture(GLint internal_format, uint32_t w, uint32_t h, GLenum type, const void* pixels) {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
  glTexImage2D(GL_TEXTURE_2D, 0, internal_format, GLsizei(w), GLsizei(h), 0, GL_RGBA, type, pixels);
  return t;
}

// The paper's sprites were 8-bit in every layer; we feed its renderer our 16-bit normal and offset
// texels (GL_RGBA16) so that both paths light exactly the same data.
TextureSet create_textures(uint32_t w, uint32_t h, const runtime::FacingTexels* f) {
  TextureSet t;
  t.width = w, t.height = h;
  t.color = create_texture(GL_RGBA8, w, h, GL_UNSIGNED_BYTE, f ? f->color.pixels.data() : nullptr);
  t.normal = create_texture(GL_RGBA16, w, h, GL_UNSIGNED_SHORT, f ? f->normal.pixels.data() : nullptr);
  t.offset = create_texture(GL_RGBA16, w, h, GL_UNSIGNED_SHORT, f ? f->offset.pixels.data() : nullptr);
  return t;
}

void check_layers(const runtime::SpriteTexels& s, const runtime::FacingTexels& f) {
  auto ok = [&](const CpuImage& i, PixelType type) {
    return i.width == f.width && i.height == f.height && i.channels == 4 && i.type == type &&
           i.pixels.size() == i.row_bytes() * i.height;
  };
  if (!ok(f.color, PixelType::u8) || !ok(f.normal, PixelType::u16) || !ok(f.offset, PixelType::u16))
    throw std::invalid_argument("gl2: " + s.folder.string() + ": a facing's layers are not RGBA8 / RGBA16 / RGBA16 of its size");
}

}  // namespace

struct Renderer::State {
  Variant variant = Variant::initial;
  Features f{};
  uint32_t width = 0, height = 0;
  GLuint program = 0, fbo = 0, color_rb = 0;
  Uniforms u;
  std::vector<SpriteGl> sprites;
  std::unordered_map<const runtime::SpriteTexels*, uint32_t> sprite_index;
  std::vector<TextureSet> textures;
  std::vector<Buffers> buffers;
  std::vector<Placed> placed;  // cpu-speed on: reused every frame
  FrameLights lights;          // cpu-speed on: packed once per frame
  uint32_t bound_textures = kNone, bound_buffers = kNone;
  uint32_t lights_dropped = 0;
  float view[3] = {};  // this frame's 2/width, 2/height, zoom
  Gl2Stats stats;

  void set(Uniform& uniform, const void* data);
  void set_state();
  void bind_textures(uint32_t index);
  void bind_buffers(uint32_t index);
  void draw(const Placed& p, const FrameLights& lights);
  void upload(std::span<const runtime::SpriteTexels* const> sprites);
  void build_program();
};

void Renderer::State::set(Uniform& uniform, const void* data) {
  if (uniform.location < 0) return;
  static constexpr size_t kComponents[] = {2, 3, 4, 1, 2};
  const size_t bytes = size_t(uniform.count) * kComponents[size_t(uniform.type)] * 4;
  if (f.cache_uniforms) {
    if (uniform.valid && std::memcmp(uniform.last.data(), data, bytes) == 0) return;
    std::memcpy(uniform.last.data(), data, bytes);
    uniform.valid = true;
  }
  const auto* fv = static_cast<const GLfloat*>(data);
  const auto* iv = static_cast<const GLint*>(data);
  switch (uniform.type) {
    case UniformType::vec2: glUniform2fv(uniform.location, uniform.count, fv); break;
    case UniformType::vec3: glUniform3fv(uniform.location, uniform.count, fv); break;
    case UniformType::vec4: glUniform4fv(uniform.location, uniform.count, fv); break;
    case UniformType::int1: glUniform1iv(uniform.location, uniform.count, iv); break;
    case UniformType::int2: glUniform2iv(uniform.location, uniform.count, iv); break;
  }
  ++stats.uniform_calls;
  stats.uniform_bytes += bytes;
}

// Every piece of fixed state the frame needs: before every draw until glstate (the paper's first
// renderer did so that no draw depended on what an earlier one left), then once per frame.
void Renderer::State::set_state() {
  glUseProgram(program);
  glViewport(0, 0, GLsizei(width), GLsizei(height));
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glEnableVertexAttribArray(kAttribCorner);
  glEnableVertexAttribArray(kAttribTexel);
  if (f.bbox_attrib) {
    glEnableVertexAttribArray(kAttribBoxMin);
    glEnableVertexAttribArray(kAttribBoxSize);
  } else {  // another renderer on this context may have left them on
    glDisableVertexAttribArray(kAttribBoxMin);
    glDisableVertexAttribArray(kAttribBoxSize);
  }
}

void Renderer::State::bind_textures(uint32_t index) {
  const TextureSet& t = textures[index];
  const GLuint names[3] = {t.color, t.normal, t.offset};
  for (GLenum unit = 0; unit < 3; ++unit) {
    glActiveTexture(GL_TEXTURE0 + unit);
    glBindTexture(GL_TEXTURE_2D, names[unit]);
  }
  stats.texture_binds += 3;
  bound_textures = index;
}

void Renderer::State::bind_buffers(uint32_t index) {
  glBindBuffer(GL_ARRAY_BUFFER, buffers[index].vbo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[index].ibo);
  stats.buffer_binds += 2;
  // The attribute pointers belong to the bound vertex buffer: set with it.
  const auto at = [](size_t offset) { return reinterpret_cast<const void*>(offset); };
  const GLsizei stride = sizeof(Vertex);
  glVertexAttribPointer(kAttribCorner, 2, GL_FLOAT, GL_FALSE, stride, at(offsetof(Vertex, corner)));
  glVertexAttribPointer(kAttribTexel, 2, GL_FLOAT, GL_FALSE, stride, at(offsetof(Vertex, texel)));
  if (f.bbox_attrib) {
    glVertexAttribPointer(kAttribBoxMin, 3, GL_FLOAT, GL_FALSE, stride, at(offsetof(Vertex, box_min)));
    glVertexAttribPointer(kAttribBoxSize, 3, GL_FLOAT, GL_FALSE, stride, at(offsetof(Vertex, box_size)));
  }
  bound_buffers = index;
}

// One sprite: uniforms (view, lights, object), buffers, textures, the draw (the paper's order).
void Renderer::State::draw(const Placed& p, const FrameLights& l) {
  if (!f.state_once) set_state();
  const FacingGl& facing = p.sprite->facings[p.facing];
  const TextureSet& t = textures[facing.textures];
  set(u.view, view);
  set(u.origin, &p.origin);
  set(u.position, &p.position);
  if (!f.bbox_attrib) {
    set(u.box_min, &p.box_min);
    set(u.box_size, &p.box_size);
  }
  const glm::vec2 inv_size{1.0f / float(t.width), 1.0f / float(t.height)};
  set(u.inv_size, &inv_size);
  if (f.clip) {
    set(u.quad, &p.quad);
    set(u.clip_min, &p.clip_min);
    set(u.clip_max, &p.clip_max);
  }
  set(u.ambient, l.ambient.data());
  set(u.dir_toward, l.dir_toward.data());
  set(u.dir_colour, l.dir_colour.data());
  set(u.point_position, l.point_position.data());
  set(u.point_colour, l.point_colour.data());
  set(u.point_falloff, l.point_falloff.data());
  if (f.shader_if) set(u.light_count, l.count.data());
  static constexpr GLint kUnits[3] = {0, 1, 2};
  set(u.color, &kUnits[0]);
  set(u.normal, &kUnits[1]);
  set(u.offset, &kUnits[2]);

  if (!f.vbo_pages || bound_buffers != facing.buffers) bind_buffers(facing.buffers);
  if (!f.tex_pages || bound_textures != facing.textures) bind_textures(facing.textures);
  glDrawElements(GL_TRIANGLES, 6, GL_UNSIGNED_INT, reinterpret_cast<const void*>(facing.first_index));
  ++stats.draws;
  stats.pixels_rasterized += p.area;
}

void Renderer::State::build_program() {
  const std::string header = "#version 120\n#define DIR_LIGHTS " + std::to_string(f.limits.directional) +
                             "\n#define POINT_LIGHTS " + std::to_string(f.limits.point) + "\n" +
                             (f.shader_if ? "#define SHADER_IF\n" : "") + (f.bbox_attrib ? "#define BBOX_ATTRIB\n" : "") +
                             (f.clip ? "#define CLIP\n" : "");
  const GLuint vs = compile(GL_VERTEX_SHADER, header + kVertexShader);
  GLuint fs = 0;
  try {
    fs = compile(GL_FRAGMENT_SHADER, header + kFragmentShader);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glBindAttribLocation(program, kAttribCorner, "a_corner");
  glBindAttribLocation(program, kAttribTexel, "a_texel");
  glBindAttribLocation(program, kAttribBoxMin, "a_box_min");
  glBindAttribLocation(program, kAttribBoxSize, "a_box_size");
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    std::array<char, 4096> log{};
    glGetProgramInfoLog(program, GLsizei(log.size()), nullptr, log.data());
    throw Gl2Error(std::string("glLinkProgram: ") + log.data());
  }
  const auto find = [&](Uniform& uniform, const char* uniform_name, UniformType type, uint32_t count = 1) {
    uniform.location = glGetUniformLocation(program, uniform_name);
    uniform.type = type;
    uniform.count = GLsizei(count);
  };
  using T = UniformType;
  find(u.view, "u_view", T::vec3);
  find(u.origin, "u_origin", T::vec2);
  find(u.quad, "u_quad", T::vec4);
  find(u.position, "u_position", T::vec3);
  find(u.box_min, "u_box_min", T::vec3);
  find(u.box_size, "u_box_size", T::vec3);
  find(u.inv_size, "u_inv_size", T::vec2);
  find(u.clip_min, "u_clip_min", T::vec3);
  find(u.clip_max, "u_clip_max", T::vec3);
  find(u.ambient, "u_ambient", T::vec3);
  find(u.dir_toward, "u_dir_toward", T::vec3, f.limits.directional);
  find(u.dir_colour, "u_dir_colour", T::vec3, f.limits.directional);
  find(u.point_position, "u_point_position", T::vec3, f.limits.point);
  find(u.point_colour, "u_point_colour", T::vec3, f.limits.point);
  find(u.point_falloff, "u_point_falloff", T::vec3, f.limits.point);
  find(u.light_count, "u_light_count", T::int2);
  find(u.color, "u_color", T::int1);
  find(u.normal, "u_normal", T::int1);
  find(u.offset, "u_offset", T::int1);
}

// Before tex-packing every facing gets its own three textures of its trimmed size (not a power of two)
// and before vbo-packing its own vertex and index buffer; then facings go into 1024 x 1024 pages
// through the paper's packer (engine/atlas), one vertex and index buffer per page.
void Renderer::State::upload(std::span<const runtime::SpriteTexels* const> list) {
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  const uint32_t page_size = std::min<uint32_t>(kPageSize, uint32_t(std::max(max_size, 1)));
  std::vector<atlas::BinaryTreePacker> packers;
  std::vector<std::vector<Vertex>> page_vertices;
  std::vector<std::vector<GLuint>> page_indices;
  struct PendingCopy {
    uint32_t page;
    atlas::Rect rect;
    const runtime::FacingTexels* facing;
  };
  std::vector<PendingCopy> copies;
  const auto make_buffers = [&](std::span<const Vertex> vertices, std::span<const GLuint> indices) {
    Buffers b;
    glGenBuffers(1, &b.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, b.vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size_bytes()), vertices.data(), GL_STATIC_DRAW);
    glGenBuffers(1, &b.ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size_bytes()), indices.data(), GL_STATIC_DRAW);
    buffers.push_back(b);
    return uint32_t(buffers.size() - 1);
  };

  sprites.reserve(list.size());
  for (const runtime::SpriteTexels* texels : list) {
    if (!texels) throw std::invalid_argument("gl2: a null sprite");
    if (sprite_index.contains(texels)) continue;
    SpriteGl& s = sprites.emplace_back();
    sprite_index[texels] = uint32_t(sprites.size() - 1);
    s.texels = texels;
    s.paged.name = texels->folder.string();
    s.paged.view_angle_deg = texels->view_angle_deg;
    s.paged.origin_x = texels->origin_x, s.paged.origin_y = texels->origin_y;
    s.paged.width = texels->width, s.paged.height = texels->height;
    s.paged.box_min = texels->box_min, s.paged.box_max = texels->box_max;
    s.paged.glossy = texels->glossy;
    s.paged.poses = runtime::sprite_poses(*texels);
    s.paged.animations = texels->animations;
    for (const runtime::FacingTexels& ft : texels->facings) {
      runtime::PagedFacing& pf = s.paged.facings.emplace_back();
      FacingGl& fg = s.facings.emplace_back();
      pf.facing_deg = ft.facing_deg;
      pf.trim_x = ft.x, pf.trim_y = ft.y;
      pf.empty = ft.width == 0 || ft.height == 0;
      if (pf.empty) continue;
      check_layers(*texels, ft);
      if (!f.tex_pages) {
        textures.push_back(create_textures(ft.width, ft.height, &ft));
        fg.textures = uint32_t(textures.size() - 1);
        pf.rect = {0, 0, ft.width, ft.height};
      } else {
        std::optional<atlas::Rect> rect;
        uint32_t page = 0;
        for (; page < packers.size() && !rect; ++page) rect = packers[page].insert(ft.width, ft.height);
        if (!rect) {
          packers.emplace_back(atlas::PackerDesc{page_size, page_size, kPagePadding});
          if (!packers.back().fits_empty_page(ft.width, ft.height))
            throw std::invalid_argument("gl2: " + texels->folder.string() + ": a facing of " + std::to_string(ft.width) +
                                        " x " + std::to_string(ft.height) + " does not fit a " +
                                        std::to_string(page_size) + " px sprite page");
          rect = packers.back().insert(ft.width, ft.height);
          page = uint32_t(packers.size());
          page_vertices.emplace_back();
          page_indices.emplace_back();
        }
        --page;
        copies.push_back({page, *rect, &ft});
        fg.textures = page;  // page textures are created below, in page order
        pf.rect = *rect;
      }
      // The quad: corners in image px from the origin, texels of the texture it reads, the sprite's box.
      Vertex quad[4];
      const glm::vec3 box_min(texels->box_min), box_size(texels->box_max - texels->box_min);
      for (int c = 0; c < 4; ++c) {
        const double cx = c & 1 ? 1.0 : 0.0, cy = c & 2 ? 1.0 : 0.0;
        quad[c] = {{float(ft.x + cx * ft.width - texels->origin_x), float(ft.y + cy * ft.height - texels->origin_y)},
                   {float(pf.rect.x + cx * ft.width), float(pf.rect.y + cy * ft.height)},
                   {box_min.x, box_min.y, box_min.z},
                   {box_size.x, box_size.y, box_size.z}};
      }
      if (!f.vbo_pages) {
        const GLuint indices[6] = {0, 1, 2, 2, 1, 3};
        fg.buffers = make_buffers(quad, indices);
      } else {
        std::vector<Vertex>& v = page_vertices[fg.textures];
        std::vector<GLuint>& i = page_indices[fg.textures];
        const GLuint base = GLuint(v.size());
        fg.buffers = fg.textures;
        fg.first_index = i.size() * sizeof(GLuint);
        v.insert(v.end(), quad, quad + 4);
        for (GLuint k : {0u, 1u, 2u, 2u, 1u, 3u}) i.push_back(base + k);
      }
    }
  }
  if (f.tex_pages) {
    // Pages start cleared (the texels between facings are never read: quads cover their own rects only).
    const std::vector<uint16_t> zeros(size_t(page_size) * page_size * 4, 0);
    for (size_t p = 0; p < packers.size(); ++p) textures.push_back(create_textures(page_size, page_size, nullptr));
    for (const TextureSet& t : textures)
      for (GLuint name : {t.color, t.normal, t.offset}) {
        glBindTexture(GL_TEXTURE_2D, name);
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, GLsizei(page_size), GLsizei(page_size), GL_RGBA, GL_UNSIGNED_SHORT,
                        zeros.data());
      }
    for (const PendingCopy& c : copies) {
      const TextureSet& t = textures[c.page];
      const GLuint names[3] = {t.color, t.normal, t.offset};
      const CpuImage* images[3] = {&c.facing->color, &c.facing->normal, &c.facing->offset};
      for (int k = 0; k < 3; ++k) {
        glBindTexture(GL_TEXTURE_2D, names[k]);
        glTexSubImage2D(GL_TEXTURE_2D, 0, GLint(c.rect.x), GLint(c.rect.y), GLsizei(c.rect.w), GLsizei(c.rect.h),
                        GL_RGBA, k == 0 ? GL_UNSIGNED_BYTE : GL_UNSIGNED_SHORT, images[k]->pixels.data());
      }
    }
  }
  if (f.vbo_pages)
    for (size_t p = 0; p < page_vertices.size(); ++p) make_buffers(page_vertices[p], page_indices[p]);
  glBindTexture(GL_TEXTURE_2D, 0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
}

Renderer::Renderer(Context&, std::span<const runtime::SpriteTexels* const> sprites, Variant variant, uint32_t width,
                   uint32_t height)
    : state_(std::make_unique<State>()) {
  if (width == 0 || height == 0) throw std::invalid_argument("gl2: a 0-sized framebuffer");
  State& s = *state_;
  s.variant = variant;
  s.f = features(variant);
  s.width = width, s.height = height;
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  s.build_program();
  check_gl("GL2 program (" + std::string(name(variant)) + ")");

  glGenRenderbuffers(1, &s.color_rb);
  glBindRenderbuffer(GL_RENDERBUFFER, s.color_rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, GLsizei(width), GLsizei(height));
  glGenFramebuffers(1, &s.fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, s.fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, s.color_rb);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw Gl2Error("glCheckFramebufferStatus(RGBA8 " + std::to_string(width) + " x " + std::to_string(height) +
                   "): " + hex(status));
  check_gl("GL2 framebuffer");

  s.upload(sprites);
  check_gl("GL2 sprite upload");
}

Renderer::~Renderer() {
  State& s = *state_;
  for (const TextureSet& t : s.textures) {
    const GLuint names[3] = {t.color, t.normal, t.offset};
    glDeleteTextures(3, names);
  }
  for (const Buffers& b : s.buffers) {
    const GLuint names[2] = {b.vbo, b.ibo};
    glDeleteBuffers(2, names);
  }
  glDeleteFramebuffers(1, &s.fbo);
  glDeleteRenderbuffers(1, &s.color_rb);
  glDeleteProgram(s.program);
}

Gl2Stats Renderer::render(const runtime::CpuFrameDesc& frame) {
  const auto start = std::chrono::steady_clock::now();
  State& s = *state_;
  if (frame.width != s.width || frame.height != s.height)
    throw std::invalid_argument("gl2: a " + std::to_string(frame.width) + " x " + std::to_string(frame.height) +
                                " frame for a " + std::to_string(s.width) + " x " + std::to_string(s.height) +
                                " renderer");
  if (frame.options.mode != lighting::Mode::paper)
    throw std::invalid_argument("gl2: the paper's renderer has the paper lighting mode only");
  const lighting::View view{frame.view.angle_deg, frame.view.centre, frame.view.zoom, int(s.width), int(s.height)};
  s.stats = {};
  s.view[0] = 2.0f / float(s.width), s.view[1] = 2.0f / float(s.height), s.view[2] = float(frame.view.zoom);
  for (Uniform* uniform : {&s.u.view, &s.u.origin, &s.u.quad, &s.u.position, &s.u.box_min, &s.u.box_size,
                           &s.u.inv_size, &s.u.clip_min, &s.u.clip_max, &s.u.ambient, &s.u.dir_toward,
                           &s.u.dir_colour, &s.u.point_position, &s.u.point_colour, &s.u.point_falloff,
                           &s.u.light_count, &s.u.color, &s.u.normal, &s.u.offset})
    uniform->valid = false;  // the paper: "reset all uniforms" at the start of a frame
  s.bound_textures = s.bound_buffers = kNone;

  glBindFramebuffer(GL_FRAMEBUFFER, s.fbo);
  glViewport(0, 0, GLsizei(s.width), GLsizei(s.height));
  glClearColor(frame.background.r, frame.background.g, frame.background.b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  if (s.f.state_once) s.set_state();

  const auto sprite_of = [&](const runtime::CpuObject& object) -> const SpriteGl& {
    auto it = s.sprite_index.find(object.sprite);
    if (it == s.sprite_index.end()) throw std::invalid_argument("gl2: an object's sprite was not uploaded");
    const SpriteGl& sprite = s.sprites[it->second];
    if (std::abs(sprite.paged.view_angle_deg - view.angle_deg) > 1e-6)
      throw runtime::ViewAngleMismatch(sprite.paged.name + ": pre-rendered at a view angle of " +
                                       std::to_string(sprite.paged.view_angle_deg) + " degrees, but the view is at " +
                                       std::to_string(view.angle_deg) + " degrees");
    return sprite;
  };
  // Painter's order: frame.objects as given (the paper's map is back to front), off-screen objects culled.
  if (!s.f.no_frame_allocations) {
    // The first renderer: a fresh draw list every frame and every draw's light set rebuilt on the heap.
    std::vector<Placed> placed;
    for (const runtime::CpuObject& object : frame.objects)
      if (std::optional<Placed> p = place(sprite_of(object), object, view, frame.view.placement, s.f.clip)) placed.push_back(*p);
    for (const Placed& p : placed) {
      const auto lights = std::make_unique<FrameLights>(pack_lights(frame.lights, frame.view.centre, s.f.limits));
      s.draw(p, *lights);
      s.lights_dropped = lights->dropped;
    }
    if (placed.empty()) s.lights_dropped = pack_lights(frame.lights, frame.view.centre, s.f.limits).dropped;
  } else {
    s.lights = pack_lights(frame.lights, frame.view.centre, s.f.limits);
    s.lights_dropped = s.lights.dropped;
    s.placed.clear();
    for (const runtime::CpuObject& object : frame.objects)
      if (std::optional<Placed> p = place(sprite_of(object), object, view, frame.view.placement, s.f.clip)) s.placed.push_back(*p);
    for (const Placed& p : s.placed) s.draw(p, s.lights);
  }
  glUseProgram(0);
  s.stats.cpu_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  glFinish();
  check_gl("GL2 frame");
  return s.stats;
}

CpuImage Renderer::read_color() const {
  const State& s = *state_;
  CpuImage image = CpuImage::make(s.width, s.height, 4, PixelType::u8);
  std::vector<std::byte> rows(image.pixels.size());
  glBindFramebuffer(GL_FRAMEBUFFER, s.fbo);
  glReadPixels(0, 0, GLsizei(s.width), GLsizei(s.height), GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  check_gl("glReadPixels");
  // GL's rows go bottom up; Relume's images top down.
  const size_t row = image.row_bytes();
  for (uint32_t y = 0; y < s.height; ++y)
    std::memcpy(image.pixels.data() + y * row, rows.data() + (s.height - 1 - y) * row, row);
  return image;
}

uint32_t Renderer::lights_dropped() const { return state_->lights_dropped; }
Variant Renderer::variant() const { return state_->variant; }

}  // namespace relume::gl2
