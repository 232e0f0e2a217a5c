// Relume's C++ API for games: load pre-rendered sprites, place objects and lights in the 3D world they
// were rendered for, and draw the lit frame, every frame. The whole public surface is this header,
// relume/error.h and relume/version.h; the CMake package is `find_package(Relume)` with the target
// `Relume::runtime` (pkg-config: `relume`). docs/API.md walks through it.
//
// Two ways to use it:
// - Relume owns the Vulkan instance, device and a window (or an offscreen image when headless): the game
//   polls input, moves things and calls draw(). For a game that only draws 2D.
// - Relume records into the game's own Vulkan device, queue and command buffer, drawing into the game's
//   image (as Dear ImGui's Vulkan backend does). It creates its own pipelines, buffers and pools on that
//   device and shares nothing it did not create.
//
// World space (the sprites' own): X and Y on the ground, Z up, one unit = one screen pixel at zoom 1; the
// dimetric view looks along -Z tilted by the view angle the sprites were pre-rendered at.
//
// Every failure throws relume::Error whose kind says whose fault it is (usage: a wrong call; input: a bad
// sprite folder or scene file, named with its field; gpu: the driver; io: the file system). Calls are not
// thread-safe: one thread drives one Runtime.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <vulkan/vulkan_core.h>

#include "relume/error.h"
#include "relume/limits.h"
#include "relume/version.h"

#define RELUME_API __attribute__((visibility("default")))

namespace relume {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

// Linear RGB (the extended model) or the paper's plain multipliers (the paper model).
struct Rgb {
  float r = 1.0f, g = 1.0f, b = 1.0f;
};

// Handles: 0 is never valid; a destroyed object's handle is refused (Error, usage): a slot's generation
// (32 bits) changes each time it is reused, so a stale handle never names a new object.
struct SpriteHandle {
  uint64_t id = 0;
  friend bool operator==(SpriteHandle a, SpriteHandle b) { return a.id == b.id; }
  friend bool operator!=(SpriteHandle a, SpriteHandle b) { return a.id != b.id; }
};
struct ObjectHandle {
  uint64_t id = 0;
  friend bool operator==(ObjectHandle a, ObjectHandle b) { return a.id == b.id; }
  friend bool operator!=(ObjectHandle a, ObjectHandle b) { return a.id != b.id; }
};
struct LightHandle {
  uint64_t id = 0;
  friend bool operator==(LightHandle a, LightHandle b) { return a.id == b.id; }
  friend bool operator!=(LightHandle a, LightHandle b) { return a.id != b.id; }
};

// ---- Lights (the model is docs/LIGHTING.md). Zero-initialised fields mean the documented defaults.

// How a point or spot light's attenuation falls with distance d (world px).
enum class Falloff : uint8_t {
  paper_linear,    // 1/(1 + k d), the paper's text
  paper_squared,   // (1/(1 + k d/128))^2, the paper's published code
  inverse_square,  // 1/(1 + k d^2), windowed to reach 0 at `range` (range <= 0: no window)
};

// Shadows from sprites onto sprites: each lit pixel's ray toward the light is marched across the frame's
// visible texels (their 3D positions). At most 8 shadow-casting lights at once; each costs a ray march per
// lit pixel, so a scene keeps a few among hundreds of plain ones. docs/LIGHTING.md, "Shadows".
struct PointLightDesc {
  Vec3 position;  // world px
  Rgb colour;
  float intensity = 1.0f;
  Falloff falloff = Falloff::paper_linear;
  float k = 0.01f;
  float range = 0.0f;  // inverse_square only
  bool shadows = false;
  float shadow_softness = 0.0f;  // world px: the light's radius (0: hard edges, one ray; else four)
};

struct SpotLightDesc {
  PointLightDesc light;
  Vec3 direction{0.0, 0.0, -1.0};  // the cone's axis, from the light into the scene
  float inner_deg = 20.0f;         // full inside, smooth to 0 at outer_deg (half angles)
  float outer_deg = 30.0f;
};

struct DirectionalLightDesc {
  Vec3 toward{0.0, 0.0, 1.0};  // direction toward the light, any non-zero length
  Rgb colour;
  float intensity = 1.0f;
  bool shadows = false;
  float shadow_softness = 0.0f;  // world px of spread at the shadow ray's reach
};

enum class LightingModel : uint8_t {
  paper,     // exactly the paper: stored albedo, Lambert, clamped (no specular, no tone map)
  extended,  // linear albedo, Blinn-Phong for glossy sprites, exposure, tone map, sRGB output
};
enum class ToneMap : uint8_t { clamp, reinhard, aces_fitted };

struct LightingDesc {
  LightingModel model = LightingModel::paper;
  Rgb ambient{0.0f, 0.0f, 0.0f};  // the paper's ia: multiplies the albedo everywhere
  double exposure = 1.0;          // extended only
  ToneMap tone_map = ToneMap::clamp;
  bool specular = true;              // extended only
  Rgb background{0.0f, 0.0f, 0.0f};  // linear colour where no sprite is
  // What a sprite cannot know: how far behind its visible surface an occluder extends (its hidden back
  // side), and how far a directional light's shadow ray runs (world px, > 0).
  double shadow_thickness = 40.0;
  double shadow_reach = 320.0;
};

// ---- The camera: which world point is at the centre of the image, and how large.
// Where sprite images land. pixel: each image's top-left corner on the nearest whole pixel (at most half
// a pixel from the projection), so a sprite looks the same wherever the camera pans (no shimmer at
// zoom != 1). exact: the image's origin at the exact projected point, the texel under each pixel
// centre drawn (what the geometry says; texels may double or drop differently as things move).
enum class Placement : uint8_t { pixel, exact };

struct Camera {
  Vec3 centre;         // world px at the centre of the target
  double zoom = 1.0;   // screen px per world px
  Placement placement = Placement::pixel;
};

// ---- Objects: a sprite placed in the world.
// Only the texels whose 3D position lies inside [min, max] (world px relative to the object's position)
// are drawn: the paper's clip boxes, for sprites that overlap their neighbours.
struct ClipBox {
  Vec3 min, max;
};

struct ObjectDesc {
  SpriteHandle sprite;
  Vec3 position;              // world px of the sprite's origin (where the model's origin projects)
  double rotation_deg = 0.0;  // about Z; the nearest pre-rendered facing is drawn
  bool clipped = false;       // draw only inside `clip`
  ClipBox clip;               // max >= min on every axis
};

struct AnimationInfo {
  std::string name;
  double fps = 0.0;
  uint32_t frames = 0;
  double duration_s = 0.0;  // the source animation's length; playing loops every frames / fps
};

struct SpriteInfo {
  std::string name;                        // the sprite folder's name
  uint32_t width = 0, height = 0;          // image size of one view, px
  uint32_t facings = 0;                    // pre-rendered rotations of the rest pose
  std::vector<double> facing_degrees;      // in the order the sprite lists them
  std::vector<AnimationInfo> animations;   // every frame of each is on the GPU: playing uploads nothing
  Vec3 box_min, box_max;                   // the sprite's stated box (world px around the origin)
  // The box its covered texels actually occupy, over every view (tight: the stated box may be larger).
  // To stand a sprite on a surface, put its origin -texel_min.z above it.
  Vec3 texel_min, texel_max;
  double view_angle_deg = 30.0;
};

// How an object plays an animation: its own clock starts at start_s and runs at `speed` (negative plays
// backwards; 0 holds the frame); frame = floor(clock * fps), wrapped when looping, else held at the ends.
struct PlayDesc {
  double speed = 1.0;
  bool loop = true;
  double start_s = 0.0;
};

// What the last frame drew and what it cost on the CPU.
struct FrameInfo {
  uint32_t objects_drawn = 0;
  uint32_t objects_culled = 0;  // off screen or empty
  uint32_t point_lights = 0, spot_lights = 0, directional_lights = 0;  // casting no shadows
  uint32_t shadowed_lights = 0;
  uint32_t draws = 0;
  double cpu_ms = 0.0;  // Relume's recording and uploads
};

// An 8-bit RGBA image, rows top to bottom (display-encoded, what the screen shows).
struct Image {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> rgba;
};

// ---- Keys the owned window reports (a game with its own window uses its own input).
enum class Key : uint16_t {
  left, right, up, down, w, a, s, d, q, e, space, enter, escape, left_shift, f1, f2,
};

// Relume owns the device. `headless`: no window, the frame is drawn into an offscreen image of
// width x height (CI, tests, servers); read it with read_image().
struct RuntimeDesc {
  std::string title = "relume";
  uint32_t width = 1024, height = 768;
  bool headless = false;
  bool vsync = true;
  double view_angle_deg = 30.0;  // sprites pre-rendered at another angle are refused
  bool validation = false;       // Vulkan validation layers (also on with RELUME_VALIDATION=1)
  std::string device;            // index or part of a name; empty: RELUME_DEVICE, else the best device
};

// The game owns the device. It must be a Vulkan 1.3 device with dynamicRendering and synchronization2
// enabled. Relume submits to `queue` only while loading sprites (a one-shot upload it waits for), from
// the calling thread: do not submit to it from another thread meanwhile.
struct EmbeddedDesc {
  VkInstance instance = VK_NULL_HANDLE;
  VkPhysicalDevice physical_device = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  uint32_t queue_family = 0;  // graphics-capable
  VkFormat color_format = VK_FORMAT_R8G8B8A8_UNORM;  // of every image passed to record()
  uint32_t frames_in_flight = 2;
  double view_angle_deg = 30.0;
};

// An image of the game's in COLOR_ATTACHMENT_OPTIMAL, left in that layout by record().
struct EmbeddedTarget {
  VkImage image = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
  VkExtent2D extent{};
};

class RELUME_API Runtime {
 public:
  explicit Runtime(const RuntimeDesc& desc);
  explicit Runtime(const EmbeddedDesc& desc);
  ~Runtime();  // waits for the frames Relume submitted (owned) or for nothing (embedded: the game's job)
  Runtime(Runtime&&) noexcept;
  Runtime& operator=(Runtime&&) noexcept;
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  // -- Sprites: a folder with sprite.json (relume prerender) or the paper's sprite.yaml. Loading the same
  // folder again returns the same handle. Errors name the file and the field.
  SpriteHandle load_sprite(const std::filesystem::path& folder);
  SpriteInfo sprite_info(SpriteHandle sprite) const;
  // Frees the sprite's texels; its handle becomes stale. Refused (Error, usage) while objects show it.
  // A page left holding no loaded sprite is cleared and reused, so loading and unloading whole levels
  // over and over needs no more pages than the most ever loaded at once. A page that still holds a
  // loaded sprite keeps an unloaded one's space until it empties (pages are not repacked). Call it
  // between frames (embedded: after the game submitted the frames it recorded).
  void unload_sprite(SpriteHandle sprite);
  size_t sprite_count() const;
  uint32_t sprite_page_count() const;  // pages opened (GPU memory held): grows to the peak, then reused

  // -- Objects. Creating and destroying are O(1); a destroyed slot is reused.
  ObjectHandle create_object(const ObjectDesc& desc);
  void destroy_object(ObjectHandle object);
  void set_position(ObjectHandle object, const Vec3& position);
  void set_rotation(ObjectHandle object, double rotation_deg);
  ObjectDesc object(ObjectHandle object) const;
  size_t object_count() const;

  // -- Animations (sprites pre-rendered with --animation). An object shows its rest pose until it plays.
  // Unknown names are refused (Error, usage; the message lists the sprite's animations).
  void play(ObjectHandle object, const std::string& animation, const PlayDesc& play = {});
  void stop(ObjectHandle object);                              // back to the rest pose
  void set_animation_time(ObjectHandle object, double time_s);  // sets the playing animation's clock
  // Advances every playing object's clock by dt_s x its speed: call once per game tick.
  void update(double dt_s);

  // -- Lights.
  LightHandle create_light(const PointLightDesc& desc);
  LightHandle create_light(const SpotLightDesc& desc);
  LightHandle create_light(const DirectionalLightDesc& desc);
  void destroy_light(LightHandle light);
  // Point and spot lights move; directional lights refuse (Error, usage).
  void set_light_position(LightHandle light, const Vec3& position);
  void set_light_intensity(LightHandle light, float intensity);
  void set_light_colour(LightHandle light, const Rgb& colour);
  void set_light_shadows(LightHandle light, bool shadows, float softness = 0.0f);
  size_t light_count() const;

  // -- The whole frame.
  void set_lighting(const LightingDesc& lighting);
  const LightingDesc& lighting() const;
  void set_camera(const Camera& camera);
  const Camera& camera() const;
  double view_angle_deg() const;
  // Where a world point appears in the current target (px, y down), and the ground point (height z)
  // under a screen point; for picking and for placing things under the cursor.
  void world_to_screen(const Vec3& world, double& x, double& y) const;
  Vec3 screen_to_world(double x, double y, double z = 0.0) const;

  // A scene file (docs/SCENE_FORMAT.md, or the paper's testMap.yaml): its sprites loaded, its objects and
  // its lights (at time 0) created, its camera and lighting set. Returns what it created.
  struct SceneContents {
    std::vector<ObjectHandle> objects;
    std::vector<LightHandle> lights;
  };
  SceneContents load_scene(const std::filesystem::path& scene_file);

  // -- Owned device only (a Runtime made from RuntimeDesc; Error usage otherwise).
  // Processes window events; false once the user closed the window (always true headless).
  bool poll();
  bool key_down(Key key) const;
  // Draws the frame: into the window's next swapchain image and presents it, or headless into the
  // offscreen image. A minimised window draws nothing and returns the previous info.
  FrameInfo draw();
  // The last drawn frame (headless), or the next presented one copied back (window; draws one frame).
  Image read_image();
  // Width and height of what draw() draws into now.
  VkExtent2D extent() const;

  // -- Embedded only (a Runtime made from EmbeddedDesc).
  // Records the frame into `cmd`, which the game submits. frame_slot < frames_in_flight, and the slot's
  // previous submission must have completed (the game waited on its fence): Relume rewrites its buffers.
  FrameInfo record(VkCommandBuffer cmd, const EmbeddedTarget& target, uint32_t frame_slot);

  // The device Relume draws with (owned or the game's): name, driver.
  std::string device_name() const;
  // Validation messages (errors + warnings) counted so far: owned devices with validation on only.
  uint32_t validation_messages() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The process's limits (relume/limits.h): set before creating a Runtime or loading anything. Every
// limit must be at least 1 (Error, usage).
RELUME_API void set_limits(const Limits& limits);
RELUME_API Limits limits();

// Writes an image as PNG (atomically: a temporary file renamed into place).
RELUME_API void write_png(const std::filesystem::path& file, const Image& image);

}  // namespace relume
