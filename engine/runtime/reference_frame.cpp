// The whole-frame reference: what every GPU path is checked against (reference_frame.h). It mirrors
// the Vulkan renderer's placement (prepare_object in renderer.cpp) and its passes, but decides every
// texel in double precision:
//   - placement: the nearest facing, the image origin at placed_origin, pixel centre -> image
//     coordinate -> texel, as the sprite quad's interpolated texel coordinate and floor() do;
//   - clip boxes in the offset texture's own space, (clip - box_min) / box_size, as the shader compares;
//   - opaque (alpha >= kOpaqueAlpha): the texel nearest the camera wins. Exact ties go to the later
//     object of CpuFrameDesc::objects, as LESS_OR_EQUAL lets the later G-buffer draw win (the renderer
//     draws the G-buffer in page order, then object order: the same order when the sprites share a page);
//   - translucent (0 < alpha < kOpaqueAlpha): every one at least as near as the pixel's opaque texel
//     (LESS_OR_EQUAL again; any over background) blended with straight alpha, objects back to front by
//     their origin's depth t, ties in object order (the renderer's forward sort key: t, page, object);
//   - background: round(background * 255), what the UNORM target stores.
// Every light is summed (lighting::shade): no binning threshold, so the GPU's culling shows as error.
#include "engine/runtime/reference_frame.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "relume/runtime.h"

namespace relume::runtime {

namespace {

// One object as the frame places it.
struct Placed {
  const CpuObject* object = nullptr;
  const FacingTexels* facing = nullptr;
  glm::dvec2 origin{0.0};                      // placed screen position of the sprite's origin
  glm::dvec3 clip_min{-1e30}, clip_max{1e30};  // offset-texture space (0..1 over the box)
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;          // pixels whose centre falls on the facing's trimmed rect
  double t = 0.0;                              // the origin along the view direction (forward sort key)
};

// A texel decoded, with its world position.
struct Texel {
  DecodedTexel decoded;
  glm::dvec3 position{0.0};  // world px
  double t = 0.0;            // along the view direction, camera-relative (larger: nearer)
};

class Frame {
 public:
  explicit Frame(const CpuFrameDesc& desc)
      : desc_(desc),
        view_{desc.view.angle_deg, desc.view.centre, desc.view.zoom, int(desc.width), int(desc.height)},
        view_dir_(lighting::view_direction(desc.view.angle_deg)) {
    options_ = desc.options;
    options_.view_angle_deg = desc.view.angle_deg;
    if (desc.lights) lights_ = *desc.lights;
    background_ = glm::round(glm::dvec3(desc.background) * 255.0);
    place_objects();
  }

  ReferenceFrame render() {
    ReferenceFrame out;
    out.width = desc_.width, out.height = desc_.height;
    out.display.assign(size_t(out.width) * out.height, background_);
    out.coverage.assign(out.display.size(), Coverage::background);
    // The G-buffer of the whole frame first (shadow rays read any pixel of it), then the shading.
    hits_.assign(out.display.size(), Hit{});
    in_parallel(out.height, [&](uint32_t y0, uint32_t y1) { gbuffer_rows(y0, y1); });
    in_parallel(out.height, [&](uint32_t y0, uint32_t y1) { shade_rows(y0, y1, out); });
    return out;
  }

 private:
  struct Hit {  // the nearest opaque texel of one pixel so far
    int32_t object = -1;
    uint32_t c = 0, r = 0;
    double t = -std::numeric_limits<double>::infinity();
  };

  // Rows [0, rows) in chunks, taken by whichever thread is free: a chunk's pixels belong to it alone.
  template <class Work>
  static void in_parallel(uint32_t rows, const Work& work) {
    constexpr uint32_t kChunk = 4;
    std::atomic<uint32_t> next{0};
    auto run = [&] {
      for (uint32_t y0; (y0 = next.fetch_add(kChunk)) < rows;) work(y0, std::min(y0 + kChunk, rows));
    };
    const uint32_t threads = std::max(1u, std::min(std::thread::hardware_concurrency(), (rows + kChunk - 1) / kChunk));
    std::vector<std::thread> pool;
    for (uint32_t i = 1; i < threads; ++i) pool.emplace_back(run);
    run();
    for (std::thread& t : pool) t.join();
  }

  void place_objects() {
    for (const CpuObject& object : desc_.objects) {
      const SpriteTexels& sprite = *object.sprite;
      if (std::abs(sprite.view_angle_deg - desc_.view.angle_deg) > 1e-6)  // as the renderer, for every object
        throw ViewAngleMismatch(sprite.folder.string() + ": pre-rendered at a view angle of " +
                                std::to_string(sprite.view_angle_deg) + " degrees, but the view is at " +
                                std::to_string(desc_.view.angle_deg) + " degrees (re-render it with --angle)");
      Placed p;
      p.object = &object;
      if (sprite.facings.empty()) continue;
      const std::vector<Pose> poses = sprite_poses(sprite);
      check_pose(sprite.folder.string(), poses.size(), object.pose);
      p.facing = &sprite.facings[nearest_facing_index(sprite.facings, object.rotation_deg, poses[object.pose])];
      if (p.facing->width == 0 || p.facing->height == 0) continue;
      const double zoom = desc_.view.zoom;
      p.origin = placed_origin(view_, desc_.view.placement, sprite.origin_x, sprite.origin_y, object.position);
      // Pixel px is on the facing when its centre's image coordinate origin_x + (px + 0.5 - o.x)/zoom lies
      // in [f.x, f.x + width): px + 0.5 in [qx0, qx1), the renderer's quad.
      const double qx0 = p.origin.x + zoom * (double(p.facing->x) - sprite.origin_x);
      const double qy0 = p.origin.y + zoom * (double(p.facing->y) - sprite.origin_y);
      const double qx1 = qx0 + zoom * p.facing->width, qy1 = qy0 + zoom * p.facing->height;
      auto first = [](double q) { return std::ceil(q - 0.5) - 1.0; };  // one pixel of slack each side:
      auto last = [](double q) { return std::ceil(q - 0.5) + 1.0; };   // the texel lookup decides
      p.x0 = int(std::clamp(first(qx0), 0.0, double(desc_.width)));
      p.y0 = int(std::clamp(first(qy0), 0.0, double(desc_.height)));
      p.x1 = int(std::clamp(last(qx1), 0.0, double(desc_.width)));
      p.y1 = int(std::clamp(last(qy1), 0.0, double(desc_.height)));
      if (p.x0 >= p.x1 || p.y0 >= p.y1) continue;
      if (object.clip) {
        const glm::dvec3 box_size = sprite.box_max - sprite.box_min;
        p.clip_min = glm::clamp((object.clip->min - sprite.box_min) / box_size, glm::dvec3(-1e30), glm::dvec3(1e30));
        p.clip_max = glm::clamp((object.clip->max - sprite.box_min) / box_size, glm::dvec3(-1e30), glm::dvec3(1e30));
      }
      p.t = glm::dot(object.position - desc_.view.centre, view_dir_);
      placed_.push_back(p);
    }
    // The forward pass's order: back to front by the origin's t, ties in object order (stable sort).
    forward_order_.resize(placed_.size());
    for (uint32_t i = 0; i < placed_.size(); ++i) forward_order_[i] = i;
    std::stable_sort(forward_order_.begin(), forward_order_.end(),
                     [&](uint32_t a, uint32_t b) { return placed_[a].t < placed_[b].t; });
  }

  // The facing texel under pixel (px, py) of object p, if any; a texel outside the clip box is not there.
  bool texel_at(const Placed& p, uint32_t px, uint32_t py, uint32_t& c, uint32_t& r) const {
    const SpriteTexels& sprite = *p.object->sprite;
    const double zoom = desc_.view.zoom;
    const double ix = sprite.origin_x + (px + 0.5 - p.origin.x) / zoom;
    const double iy = sprite.origin_y + (py + 0.5 - p.origin.y) / zoom;
    const double fc = std::floor(ix) - p.facing->x, fr = std::floor(iy) - p.facing->y;
    if (fc < 0.0 || fr < 0.0 || fc >= p.facing->width || fr >= p.facing->height) return false;
    c = uint32_t(fc), r = uint32_t(fr);
    if (p.facing->color.u8(c, r, 3) == 0) return false;
    if (!p.object->clip) return true;
    for (uint32_t i = 0; i < 3; ++i) {  // the offset texture's value against the clip box in its space
      uint16_t code;
      std::memcpy(&code, p.facing->offset.pixel(c, r) + i * sizeof code, sizeof code);
      const double o = code / 65535.0;
      if (o < p.clip_min[int(i)] || o > p.clip_max[int(i)]) return false;
    }
    return true;
  }

  Texel decode(const Placed& p, uint32_t c, uint32_t r) const {
    Texel t;
    t.decoded = p.object->texels
                    ? (*p.object->texels)(uint32_t(p.facing - p.object->sprite->facings.data()), c, r)
                    : decode_texel(*p.object->sprite, *p.facing, c, r);
    t.position = p.object->position + t.decoded.offset;
    t.t = glm::dot(t.position - desc_.view.centre, view_dir_);
    return t;
  }

  glm::dvec3 shade(const Texel& texel) const {
    lighting::Surface s;
    s.albedo = texel.decoded.albedo_code;
    if (options_.mode == lighting::Mode::extended)
      for (int i = 0; i < 3; ++i) s.albedo[i] = lighting::srgb_decode(texel.decoded.albedo_code[i]);
    s.normal = texel.decoded.normal;
    s.position = texel.position;
    s.gloss = desc_.specular ? texel.decoded.gloss : 0.0;
    s.metallic = texel.decoded.metallic;
    return lighting::shade(s, lights_, options_, shadow_test_).display;
  }

  // ---- Shadows: the march of lighting.glsl (shadow_ray, shadow_visibility), in double, over hits_.
  glm::dvec2 screen_of(const glm::dvec3& world) const { return lighting::to_screen(view_, world); }

  double shadow_ray(const glm::dvec3& start, const glm::dvec3& target) const {
    const glm::dvec2 s0 = screen_of(start), s1 = screen_of(target);
    const double t0 = glm::dot(start - desc_.view.centre, view_dir_), t1 = glm::dot(target - desc_.view.centre, view_dir_);
    const int steps = int(std::clamp(std::ceil(glm::length(s1 - s0) / double(gpu::kShadowStepPx)), 1.0,
                                     double(gpu::kShadowMaxSteps)));
    const double thickness = lights_.shadows.thickness;
    for (int k = 1; k <= steps; ++k) {
      const double f = double(k) / double(steps);
      const glm::dvec2 q = glm::mix(s0, s1, f);
      if (q.x < 0.0 || q.y < 0.0 || q.x >= desc_.width || q.y >= desc_.height) return 1.0;
      const Hit& h = hits_[size_t(q.y) * desc_.width + size_t(q.x)];
      if (h.object < 0) continue;
      const double ahead = h.t - glm::mix(t0, t1, f);
      if (ahead > double(gpu::kShadowDepthBias) && ahead < thickness) return 0.0;
    }
    return 1.0;
  }

  double shadow_visibility(const lighting::Surface& s, const glm::dvec3& target, double softness) const {
    const glm::dvec3 start = s.position + s.normal * double(gpu::kShadowNormalBias);
    if (!(softness > 0.0)) return shadow_ray(start, target);
    glm::dvec3 d = target - start;
    const double len = glm::length(d);
    if (!(len > 0.0)) return 1.0;
    d /= len;
    const glm::dvec3 u =
        glm::normalize(glm::cross(d, std::abs(d.z) < 0.9 ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0))) * softness;
    const glm::dvec3 v = glm::cross(d, u);
    return 0.25 * (shadow_ray(start, target + u) + shadow_ray(start, target - u) + shadow_ray(start, target + v) +
                   shadow_ray(start, target - v));
  }

  bool overlaps(const Placed& p, uint32_t row0, uint32_t row1) const {
    return uint32_t(p.y0) < row1 && uint32_t(p.y1) > row0;
  }

  // 1. The nearest opaque texel per pixel (the G-buffer pass), later objects winning exact ties.
  void gbuffer_rows(uint32_t row0, uint32_t row1) {
    const uint32_t w = desc_.width;
    std::vector<Hit>& hits = hits_;
    for (uint32_t i = 0; i < placed_.size(); ++i) {
      const Placed& p = placed_[i];
      if (!overlaps(p, row0, row1)) continue;
      for (uint32_t py = std::max(row0, uint32_t(p.y0)); py < std::min(row1, uint32_t(p.y1)); ++py)
        for (uint32_t px = uint32_t(p.x0); px < uint32_t(p.x1); ++px) {
          uint32_t c, r;
          if (!texel_at(p, px, py, c, r) || p.facing->color.u8(c, r, 3) / 255.0 < gpu::kOpaqueAlpha) continue;
          const Texel t = decode(p, c, r);
          Hit& h = hits[size_t(py) * w + px];
          if (t.t >= h.t) h = {int32_t(i), c, r, t.t};
        }
    }
  }

  void shade_rows(uint32_t row0, uint32_t row1, ReferenceFrame& out) const {
    const uint32_t w = desc_.width;
    const std::vector<Hit>& hits = hits_;
    // 2. Those texels lit (the lighting pass): each pixel's survivor only.
    for (uint32_t py = row0; py < row1; ++py)
      for (uint32_t px = 0; px < w; ++px) {
        const Hit& h = hits[size_t(py) * w + px];
        if (h.object < 0) continue;
        const size_t o = size_t(py) * w + px;
        out.display[o] = shade(decode(placed_[size_t(h.object)], h.c, h.r));
        out.coverage[o] = Coverage::opaque;
      }
    // 3. Translucent texels at least as near as the opaque one, back to front (the forward pass).
    for (uint32_t i : forward_order_) {
      const Placed& p = placed_[i];
      if (!overlaps(p, row0, row1)) continue;
      for (uint32_t py = std::max(row0, uint32_t(p.y0)); py < std::min(row1, uint32_t(p.y1)); ++py)
        for (uint32_t px = uint32_t(p.x0); px < uint32_t(p.x1); ++px) {
          uint32_t c, r;
          if (!texel_at(p, px, py, c, r)) continue;
          const double alpha = p.facing->color.u8(c, r, 3) / 255.0;
          if (alpha >= gpu::kOpaqueAlpha) continue;
          const Texel t = decode(p, c, r);
          if (t.t < hits[size_t(py) * w + px].t) continue;  // behind the opaque texel
          const size_t o = size_t(py) * w + px;
          out.display[o] = alpha * shade(t) + (1.0 - alpha) * out.display[o];
          out.coverage[o] = Coverage::translucent;
        }
    }
  }

  const CpuFrameDesc& desc_;
  lighting::View view_;
  glm::dvec3 view_dir_;
  lighting::Options options_;
  lighting::LightSet lights_;
  glm::dvec3 background_{0.0};
  std::vector<Placed> placed_;
  std::vector<uint32_t> forward_order_;
  std::vector<Hit> hits_;  // the whole frame's G-buffer
  lighting::ShadowTest shadow_test_ = [this](const lighting::Surface& s, const glm::dvec3& target, double softness) {
    return shadow_visibility(s, target, softness);
  };
};

}  // namespace

ReferenceFrame render_reference_frame(const CpuFrameDesc& frame) { return Frame(frame).render(); }

FrameError compare_to_reference(const CpuImage& image, const ReferenceFrame& reference) {
  if (image.width != reference.width || image.height != reference.height || image.type != PixelType::u8 ||
      image.channels < 3)
    throw std::invalid_argument("compare_to_reference: the image is " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " with " + std::to_string(image.channels) +
                                " channels, the reference " + std::to_string(reference.width) + "x" +
                                std::to_string(reference.height) + " (an 8-bit RGB(A) image of its size is needed)");
  FrameError e;
  uint64_t over_one = 0, over_half = 0;
  for (uint32_t y = 0; y < image.height; ++y)
    for (uint32_t x = 0; x < image.width; ++x) {
      const size_t i = size_t(y) * image.width + x;
      double worst = 0.0;
      for (uint32_t ch = 0; ch < 3; ++ch)
        worst = std::max(worst, std::abs(double(image.u8(x, y, ch)) - reference.display[i][int(ch)]));
      switch (reference.coverage[i]) {
        case Coverage::background: e.max_background = std::max(e.max_background, worst); break;
        case Coverage::opaque: e.max_opaque = std::max(e.max_opaque, worst), ++e.opaque_pixels; break;
        case Coverage::translucent:
          e.max_translucent = std::max(e.max_translucent, worst), ++e.translucent_pixels;
          break;
      }
      if (worst > e.max) e.max = worst, e.worst_x = x, e.worst_y = y;
      over_one += worst > 1.0;
      over_half += worst > 0.5;
    }
  const double pixels = std::max(1.0, double(image.width) * image.height);
  e.share_over_one = double(over_one) / pixels;
  e.share_over_half = double(over_half) / pixels;
  return e;
}

}  // namespace relume::runtime
