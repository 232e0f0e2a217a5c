// The GL2 path: the paper's OpenGL 2 renderer (GLSL 1.10/1.20, one draw per sprite, per-draw uniforms,
// discard, alpha blending in painter's order, no depth buffer), rebuilt to draw the very frame Relume
// draws (the same texels, rects, clip boxes and lights), so the two can be timed and checked side by
// side. Each Variant is one row of the paper's Tables 3.2 and 4.1-4.4, cumulative as in the paper.
// Headless through EGL surfaceless on Mesa (llvmpipe) or any EGL device; GL loaded with libepoxy.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "relume/error.h"
#include "engine/image/cpu_image.h"
#include "engine/runtime/reference_frame.h"

namespace relume::gl2 {

// In the paper's order; each includes every one before it.
enum class Variant : uint8_t {
  initial,      // Table 3.2: a texture set, vertex and index buffer per sprite, all state and uniforms per draw
  cpu_speed,    // Table 4.1: CPU-side fixes (no per-frame allocation)
  uniforms,     // uniforms uploaded only when their value changes
  glstate,      // no redundant GL state changes
  tex_packing,  // Table 4.3: sprite pages (the paper's packer), textures bound when the page changes
  vbo_packing,  // one vertex/index buffer per page
  fshader_if,   // the light loop exits early, one branch per two lights
  bbox_attrib,  // the sprite's bounding box in vertex attributes instead of uniforms
  cull_pixels,  // the clip box uniform: pixels outside it discarded
  less_lights,  // at most 2 directional + 6 point lights (the paper's final renderer)
};
inline constexpr Variant kVariants[] = {Variant::initial,     Variant::cpu_speed,   Variant::uniforms,
                                        Variant::glstate,     Variant::tex_packing, Variant::vbo_packing,
                                        Variant::fshader_if,  Variant::bbox_attrib, Variant::cull_pixels,
                                        Variant::less_lights};
std::string_view name(Variant v);  // the paper's row names: "initial", "cpu-speed", ..., "less-lights"

// The lights a variant's shader holds: 4 directional + 8 point before less-lights, 2 + 6 after.
struct LightLimits {
  uint32_t directional = 4, point = 8;
};
LightLimits light_limits(Variant v);

// What could not be set up, and why (EGL/GL call and its error code, or the missing extension).
struct Gl2Error : Error {
  explicit Gl2Error(const std::string& message) : Error(ErrorKind::gpu, message) {}
};

// An EGL display and a GL context current on the calling thread (surfaceless: it draws into FBOs).
class Context {
 public:
  Context();  // throws Gl2Error
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  std::string renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version() const;   // GL_VERSION

 private:
  struct State;
  std::unique_ptr<State> state_;
};

struct Gl2Stats {
  uint32_t draws = 0;
  uint32_t texture_binds = 0;  // glBindTexture calls
  uint32_t buffer_binds = 0;   // glBindBuffer calls
  uint32_t uniform_calls = 0;  // glUniform* calls
  uint64_t uniform_bytes = 0;  // bytes those calls carried
  uint64_t pixels_rasterized = 0;  // sum of the drawn quads' pixel areas (what the fragment shader runs on)
  double cpu_ms = 0.0;         // issuing the frame's GL calls, before glFinish
};

// Draws CpuFrameDesc frames (paper lighting mode only: the paper's renderer has no other) into an RGBA8
// framebuffer of the given size. The sprites are uploaded once, at construction; frames may draw any
// of them (an object whose sprite is not among them is an std::invalid_argument). A frame with more
// lights than the variant holds draws the first ones and reports it through lights_dropped().
class Renderer {
 public:
  Renderer(Context& context, std::span<const runtime::SpriteTexels* const> sprites, Variant variant, uint32_t width,
           uint32_t height);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Issues the frame and waits for it (glFinish): the frame's whole time on the device.
  Gl2Stats render(const runtime::CpuFrameDesc& frame);
  CpuImage read_color() const;  // RGBA u8, row 0 at the top, as Relume's targets read back
  uint32_t lights_dropped() const;
  Variant variant() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace relume::gl2
