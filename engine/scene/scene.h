// The JSON scene format (docs/SCENE_FORMAT.md): what `relume render` / `relume view` draw. Sprites,
// objects, lights, view and output size, all in world pixels (docs/CONVENTIONS.md), positions in
// double precision so scenes far from the origin (10^6 px) keep every bit.
//
// The light structs here are deliberately plain; engine/lighting/ owns the runtime's light types and
// scene_lights.h converts these to them (motion evaluated at a time).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "relume/error.h"
#include "engine/lighting/lights.h"
#include "engine/lighting/reference.h"
#include "engine/scene/paper_map.h"
#include "engine/view/placement.h"

namespace relume::scene {

inline constexpr int kSceneFormatVersion = 1;
inline constexpr const char* kSceneFormatName = "relume-scene";

// "<file>: <json path>: <problem>", e.g. `scene.json: objects[3].sprite: no sprite named "tree"`.
struct SceneFormatError : Error {
  SceneFormatError(const std::filesystem::path& file, const std::string& path, const std::string& problem)
      : Error(ErrorKind::input, file.string() + ": " + path + ": " + problem) {}
};

struct SceneView {
  double angle_deg = 30.0;                // dimetric view angle; sprites rendered at another angle are refused
  double center_x = 0.0, center_y = 0.0;  // the ground point (x, y, 0), world px, at the output's centre
  double zoom = 1.0;                      // screen px per world px
  view::Placement placement = view::Placement::pixel;  // where sprite images land (engine/view/placement.h)
  bool operator==(const SceneView&) const = default;
};

struct SceneOutput {
  uint32_t width = 1024, height = 768;
  glm::dvec3 background{0.0};  // linear rgb (>= 0) where no sprite covers the output
  double fps = 30.0;           // > 0: frame n is at time n / fps (light motion), see frame_time_s
  bool operator==(const SceneOutput&) const = default;
};

struct SceneSprite {
  std::string name;  // what objects refer to
  std::string path;  // sprite folder (sprite.json or sprite.yaml), relative to the scene file
  bool operator==(const SceneSprite&) const = default;
};

struct ClipBox {
  glm::dvec3 min{0.0}, max{0.0};  // world px relative to the object's position; pixels outside are discarded
  bool operator==(const ClipBox&) const = default;
};

// An object playing one of its sprite's animations: at scene time t its clock reads start_s + speed * t,
// and it shows frame floor(clock * fps), wrapped when it loops, else held at the ends.
struct SceneAnimation {
  std::string name;
  double speed = 1.0;
  bool loop = true;
  double start_s = 0.0;
  bool operator==(const SceneAnimation&) const = default;
};

// An object moving along a fixed path of straight segments at constant speed (a character walking its
// round). At scene time t it has walked speed * (t + start_s) px: round the polygon again and again
// when closed (last point back to the first), else to the last point and back, over and over.
struct ObjectPath {
  std::vector<glm::dvec3> points;  // >= 2, world px; consecutive points differ
  double speed = 1.0;              // > 0, world px per second
  bool closed = true;
  double start_s = 0.0;
  bool face_travel = true;  // the object's rotation is rotation_deg + the heading of travel
  bool operator==(const ObjectPath&) const = default;
};
struct PathPlacement {
  glm::dvec3 position{0.0};
  double heading_deg = 0.0;  // direction of travel about Z, counter-clockwise from +X
};
PathPlacement path_placement(const ObjectPath& path, double time_s);

struct SceneObject {
  std::string sprite;         // a SceneSprite name
  glm::dvec3 position{0.0};   // world px of the sprite's origin
  double rotation_deg = 0.0;  // about Z; the runtime draws the nearest facing
  std::optional<ClipBox> clip_box;
  std::optional<SceneAnimation> animation;  // absent: the rest pose
  // With a path, `position` is not in the file: parsing sets it to the path's position at t = 0.
  std::optional<ObjectPath> path;
  bool operator==(const SceneObject&) const = default;
};

// Point and spot light attenuation: the runtime's own type (engine/lighting/lights.h), so there is one
// list of falloffs. JSON spellings "paper-linear", "paper-squared", "inverse-square" (to_string below).
using Falloff = lighting::Falloff;

// Light motion: fixed paths of time only, so every run renders the same frames.
// A point or spot light on a circle parallel to the ground:
//   position(t) = center + radius (cos a, sin a, 0),  a = phase_deg + 360 deg * t / period_s.
struct LightOrbit {
  glm::dvec3 center{0.0};
  double radius = 0.0;    // >= 0 world px
  double period_s = 1.0;  // > 0: one counter-clockwise turn (seen from +Z)
  double phase_deg = 0.0;
  bool operator==(const LightOrbit&) const = default;
};
// A directional light whose direction turns about Z by 360 deg * t / period_s (counter-clockwise).
struct LightSpin {
  double period_s = 1.0;  // > 0
  bool operator==(const LightSpin&) const = default;
};

// A light whose brightness changes over time along keys (dusk falling, torches lit at nightfall). At time
// t (wrapped by period_s when given, else held at the first and last key) each keyed value is the linear
// interpolation between the keys around t. `intensity` and `color` keys are factors on the light's own
// intensity and colour; `direction` keys (directional lights only) replace its direction, interpolated
// on the sphere (normalised lerp). Every key carries the same values.
struct LightKey {
  double t_s = 0.0;
  std::optional<double> intensity;    // >= 0
  std::optional<glm::dvec3> color;    // >= 0 per channel
  std::optional<glm::dvec3> direction;  // toward the light, not zero
  bool operator==(const LightKey&) const = default;
};
struct LightTimeline {
  std::optional<double> period_s;  // > 0 and > the last key's t_s: the keys repeat
  std::vector<LightKey> keys;      // >= 1, t_s >= 0 strictly increasing
  bool operator==(const LightTimeline&) const = default;
};
struct LightKeyValue {
  double intensity = 1.0;
  glm::dvec3 color{1.0};
  std::optional<glm::dvec3> direction;
};
LightKeyValue timeline_at(const LightTimeline& timeline, double time_s);

// A flame's unsteady brightness: intensity times 1 - amount * n(t), where n in [0, 1] is a smooth,
// deterministic sum of three sines near rate_hz whose phases come from the seed (so torches differ).
struct LightFlicker {
  double amount = 0.0;  // [0, 1]
  double rate_hz = 1.0;  // > 0
  uint32_t seed = 0;
  bool operator==(const LightFlicker&) const = default;
};
double flicker_factor(const LightFlicker& flicker, double time_s);

// A light that casts shadows (JSON "shadow": {"softness": s}); absent: it casts none.
struct SceneShadow {
  double softness = 0.0;  // world px, >= 0 (lighting::Shadow)
  bool operator==(const SceneShadow&) const = default;
};

// New members go last so existing aggregate initialisers keep their meaning.
struct SceneDirectionalLight {
  glm::dvec3 direction{0.0, 0.0, 1.0};  // toward the light at t = 0 (need not be unit length; not zero)
  glm::dvec3 color{1.0};
  double intensity = 1.0;         // >= 0, multiplies color
  std::optional<LightSpin> spin;  // JSON "motion": {"spin": ...}
  std::optional<SceneShadow> shadow;
  // With direction keys, `direction` is not in the file: parsing sets it to the keys' value at t = 0.
  std::optional<LightTimeline> timeline;
  bool operator==(const SceneDirectionalLight&) const = default;
};

// With an orbit, `position` is not in the file: parse_scene_json sets it to orbit_position(orbit, 0)
// (where the light is at t = 0) and to_json does not write it. lights_at() gives the moving position.
struct ScenePointLight {
  glm::dvec3 position{0.0};
  glm::dvec3 color{1.0};
  Falloff falloff = Falloff::paper_squared;
  double k = 1.0;
  std::optional<double> range;      // world px; absent = unbounded (required for inverse_square)
  double intensity = 1.0;           // >= 0, multiplies color
  std::optional<LightOrbit> orbit;  // JSON "motion": {"orbit": ...}
  std::optional<SceneShadow> shadow;
  std::optional<LightTimeline> timeline;
  std::optional<LightFlicker> flicker;
  bool operator==(const ScenePointLight&) const = default;
};

struct SceneSpotLight {
  glm::dvec3 position{0.0};
  glm::dvec3 direction{0.0, 0.0, -1.0};  // the way the light shines
  glm::dvec3 color{1.0};
  Falloff falloff = Falloff::inverse_square;
  double k = 1.0;
  std::optional<double> range;
  double inner_deg = 20.0, outer_deg = 30.0;  // full intensity inside inner, none outside outer (half-angles)
  double intensity = 1.0;
  std::optional<LightOrbit> orbit;  // as ScenePointLight; the direction does not turn with it
  std::optional<SceneShadow> shadow;
  std::optional<LightTimeline> timeline;
  std::optional<LightFlicker> flicker;
  bool operator==(const SceneSpotLight&) const = default;
};

struct SceneLights {
  glm::dvec3 ambient{0.0};
  std::vector<SceneDirectionalLight> directional;
  std::vector<ScenePointLight> point;
  std::vector<SceneSpotLight> spot;
  std::optional<LightTimeline> ambient_timeline;  // intensity and color keys: factors on ambient
  bool operator==(const SceneLights&) const = default;
};

enum class LightingModel { paper, extended };  // paper: the paper's model exactly; extended: linear, HDR, ...
// The scene's tone map is the lighting model's; the scene format spells them "none" (clamp), "reinhard"
// and "aces" (aces_fitted).
using ToneMap = lighting::ToneMap;

struct SceneLighting {
  LightingModel model = LightingModel::paper;
  double exposure = 1.0;
  ToneMap tonemap = ToneMap::clamp;
  bool specular = true;  // extended model only: Blinn-Phong for sprites with a gloss layer (no effect in paper)
  lighting::ShadowSettings shadows;  // "shadow_thickness", "shadow_reach" (world px, > 0)
  bool operator==(const SceneLighting&) const = default;
};

struct Scene {
  SceneView view;
  SceneOutput output;
  std::vector<SceneSprite> sprites;
  std::vector<SceneObject> objects;
  SceneLights lights;
  SceneLighting lighting;
  bool operator==(const Scene&) const = default;
};

// Fixed key order, shortest round-trip numbers: the same scene always gives the same bytes, and
// parse_scene_json(to_json(s)) == s exactly (doubles included) provided every orbiting light's position
// is orbit_position(orbit, 0), the one value the file implies for it.
std::string to_json(const Scene& scene);
// Validates everything a renderer relies on (format, version, types, references, finite numbers,
// unknown keys refused so a typo is an error, not a silently ignored field).
Scene parse_scene_json(const std::string& text, const std::filesystem::path& file_for_errors);
Scene read_scene_json(const std::filesystem::path& file);
// Writes to_json(scene) (replacing the file).
void write_scene_json(const Scene& scene, const std::filesystem::path& file);

// The sprite folder of `sprite`, resolved against the scene file's folder.
std::filesystem::path sprite_folder(const std::filesystem::path& scene_file, const SceneSprite& sprite);

// Where an orbit puts its light at time t (seconds), and a spun direction at t. Exact at quarter
// turns (angles are reduced in degrees first), so t = period/4 lands exactly on an axis.
glm::dvec3 orbit_position(const LightOrbit& orbit, double time_s);
glm::dvec3 spin_direction(const glm::dvec3& direction, const LightSpin& spin, double time_s);

const char* to_string(Falloff falloff);
const char* to_string(LightingModel model);
const char* to_string(ToneMap tonemap);

// How the paper's map becomes a scene.
struct PaperSceneOptions {
  // Path from the folder the scene file will live in to the seed-assets folder (the map's tile paths
  // are relative to seed-assets, scene sprite paths to the scene file).
  std::string seed_assets = "../shared/seed-assets";
  SceneOutput output{1024, 768};  // the paper's first benchmark resolution
  // Lights: the first two of each kind are the paper demo's (see SCENE_FORMAT.md); more are made up
  // deterministically, e.g. {4, 8} and {2, 6} for the paper's two benchmark light sets. Point lights
  // orbit the map centre (the demo's two start, at t = 0, where the demo put them); directional ones
  // stay fixed.
  uint32_t directional_lights = 2;
  uint32_t point_lights = 2;
  // Clip each tile to its cell-level box grown by 4 px, as the paper's renderer did for every tile.
  bool cell_clip_boxes = false;
  // The paper's culling (its "cull-pixels" row): a flat tile whose three front neighbours (the two in
  // the row below and the one two rows below, staggered) hold flat tiles at its level has its sides
  // drawn over by them, so its clip box keeps only its top face (grown by 4 px, as the paper's boxes
  // were). Only hidden texels go: the image is the same, with fewer pixels rasterized.
  bool cull_hidden_sides = false;
  PaperMapGeometry geometry;  // must be what the map was read with
};

// One sprite per map tile type (named by its folder, e.g. "sprites/tiles/grass01/flat"), one object per
// placed tile (in the paper's draw order), the view centred on the map at 30 degrees, zoom 1.
Scene scene_from_paper_map(const PaperMap& map, const PaperSceneOptions& options = {});

}  // namespace relume::scene
