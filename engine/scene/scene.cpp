#include "engine/scene/scene.h"

#include "engine/core/limits.h"
#include "engine/core/utf8.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <map>
#include <set>
#include <sstream>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <nlohmann/json.hpp>

#include "engine/core/json_reader.h"
#include "engine/core/text_file.h"
#include "engine/view/dimetric.h"

namespace relume::scene {

using Json = nlohmann::ordered_json;

const char* to_string(Falloff falloff) {
  switch (falloff) {
    case Falloff::paper_linear: return "paper-linear";
    case Falloff::paper_squared: return "paper-squared";
    case Falloff::inverse_square: return "inverse-square";
  }
  return "?";
}

// ---- light motion --------------------------------------------------------------------------------

namespace {

// sin and cos of an angle in degrees, reduced in degrees first: exact at multiples of 90 (cos 90 is 0,
// not 6e-17) and no precision lost to a large angle before the radian conversion.
void sincos_deg(double deg, double& s, double& c) {
  double r = std::fmod(deg, 360.0);  // exact
  if (r < 0.0) r += 360.0;
  double q = std::floor(r / 90.0 + 0.5);       // nearest quarter turn, 0..4
  double x = (r - 90.0 * q) * (M_PI / 180.0);  // r - 90 q is exact (Sterbenz), |x| <= pi/4
  double sx = std::sin(x), cx = std::cos(x);
  switch (int(q) & 3) {
    case 0: s = sx, c = cx; break;
    case 1: s = cx, c = -sx; break;
    case 2: s = -sx, c = -cx; break;
    default: s = -cx, c = sx; break;
  }
}

// 360 * (fraction of a turn after t): the whole turns are dropped exactly, so late frames keep precision.
double turn_deg(double time_s, double period_s) {
  double turns = time_s / period_s;
  return 360.0 * (turns - std::floor(turns));
}

}  // namespace

glm::dvec3 orbit_position(const LightOrbit& o, double time_s) {
  double s = 0.0, c = 1.0;
  sincos_deg(o.phase_deg + turn_deg(time_s, o.period_s), s, c);
  return {o.center.x + o.radius * c, o.center.y + o.radius * s, o.center.z};
}

glm::dvec3 spin_direction(const glm::dvec3& d, const LightSpin& spin, double time_s) {
  double s = 0.0, c = 1.0;
  sincos_deg(turn_deg(time_s, spin.period_s), s, c);
  return {d.x * c - d.y * s, d.x * s + d.y * c, d.z};
}

PathPlacement path_placement(const ObjectPath& path, double time_s) {
  const size_t n = path.points.size();
  if (n < 2) return {n ? path.points[0] : glm::dvec3(0.0), 0.0};
  const size_t segments = path.closed ? n : n - 1;
  auto end_of = [&](size_t i) { return path.points[(i + 1) % n]; };
  double total = 0.0;
  for (size_t i = 0; i < segments; ++i) total += glm::length(end_of(i) - path.points[i]);
  if (!(total > 0.0)) return {path.points[0], 0.0};
  // Distance along the round; an open path is walked there and back, a round of twice its length.
  const double round = path.closed ? total : 2.0 * total;
  double d = path.speed * (time_s + path.start_s);
  d -= round * std::floor(d / round);
  bool returning = false;
  if (!path.closed && d > total) {
    d = round - d;
    returning = true;
  }
  for (size_t i = 0; i < segments; ++i) {
    const glm::dvec3 a = path.points[i], b = end_of(i);
    const double length = glm::length(b - a);
    if (d > length && i + 1 < segments) {
      d -= length;
      continue;
    }
    const double f = length > 0.0 ? std::min(d / length, 1.0) : 0.0;
    const glm::dvec3 travel = returning ? a - b : b - a;
    return {a + (b - a) * f, std::atan2(travel.y, travel.x) * (180.0 / M_PI)};
  }
  return {path.points[0], 0.0};  // not reached: the loop returns on its last segment
}

LightKeyValue timeline_at(const LightTimeline& timeline, double time_s) {
  const std::vector<LightKey>& keys = timeline.keys;
  if (keys.empty()) return {};
  const std::optional<double> period = timeline.period_s;
  double t = time_s;
  if (period) t -= *period * std::floor(t / *period);
  // The keys around t and t's place between them. Before the first key and after the last, a repeating
  // timeline goes from the last key to the next round's first; one that does not repeat holds the end.
  const LightKey* a = &keys.front();
  const LightKey* b = a;
  double f = 0.0;
  if (t < keys.front().t_s || t >= keys.back().t_s) {
    if (period) {
      a = &keys.back(), b = &keys.front();
      const double gap = keys.front().t_s + *period - keys.back().t_s;  // > 0: period > the last key
      const double from = t < keys.front().t_s ? keys.back().t_s - *period : keys.back().t_s;
      f = (t - from) / gap;
    } else if (t >= keys.back().t_s) {
      a = b = &keys.back();
    }
  } else {
    for (size_t i = 0; i + 1 < keys.size(); ++i)
      if (t < keys[i + 1].t_s) {
        a = &keys[i], b = &keys[i + 1];
        f = (t - a->t_s) / (b->t_s - a->t_s);
        break;
      }
  }
  LightKeyValue v;
  if (a->intensity && b->intensity) v.intensity = *a->intensity + (*b->intensity - *a->intensity) * f;
  if (a->color && b->color) v.color = *a->color + (*b->color - *a->color) * f;
  if (a->direction && b->direction) {
    const glm::dvec3 from = lighting::unit_direction(*a->direction).value_or(glm::dvec3(0.0, 0.0, 1.0));
    const glm::dvec3 to = lighting::unit_direction(*b->direction).value_or(from);
    const glm::dvec3 mid = from + (to - from) * f;
    v.direction = glm::length(mid) > 1e-9 ? glm::normalize(mid) : from;  // opposite keys: hold the first
  }
  return v;
}

double flicker_factor(const LightFlicker& flicker, double time_s) {
  // Three incommensurate partials (no visible period); each phase is a hash of the seed and the partial.
  constexpr double kFrequency[3] = {1.0, 1.7320508, 2.9129}, kWeight[3] = {0.5, 0.3, 0.2};
  double sum = 0.0;
  for (uint32_t k = 0; k < 3; ++k) {
    uint32_t h = flicker.seed * 0x9E3779B1u ^ (k + 1) * 0x85EBCA77u;
    h ^= h >> 15, h *= 0x2C1B3C6Du, h ^= h >> 12, h *= 0x297A2D39u, h ^= h >> 15;
    const double phase = double(h) / 4294967296.0 * 2.0 * M_PI;
    sum += kWeight[k] * std::sin(2.0 * M_PI * flicker.rate_hz * kFrequency[k] * time_s + phase);
  }
  return 1.0 - flicker.amount * 0.5 * (sum + 1.0);  // sum in [-1, 1]
}

const char* to_string(LightingModel model) { return model == LightingModel::paper ? "paper" : "extended"; }
const char* to_string(ToneMap tonemap) {
  switch (tonemap) {
    case ToneMap::clamp: return "none";
    case ToneMap::reinhard: return "reinhard";
    case ToneMap::aces_fitted: return "aces";
  }
  return "?";
}

// ---- writing -------------------------------------------------------------------------------------

namespace {

Json vec(const glm::dvec3& v) { return Json::array({v.x, v.y, v.z}); }

void put_attenuation(Json& j, Falloff falloff, double k, const std::optional<double>& range) {
  j["falloff"] = to_string(falloff);
  j["k"] = k;
  if (range) j["range"] = *range;
}

Json orbit_json(const LightOrbit& o) {
  return {{"orbit",
           {{"center", vec(o.center)}, {"radius", o.radius}, {"period_s", o.period_s}, {"phase_deg", o.phase_deg}}}};
}

Json timeline_json(const LightTimeline& t) {
  Json j;
  if (t.period_s) j["period_s"] = *t.period_s;
  Json keys = Json::array();
  for (const LightKey& k : t.keys) {
    Json key = {{"t_s", k.t_s}};
    if (k.intensity) key["intensity"] = *k.intensity;
    if (k.color) key["color"] = vec(*k.color);
    if (k.direction) key["direction"] = vec(*k.direction);
    keys.push_back(key);
  }
  j["keys"] = keys;
  return j;
}

void put_animation(Json& j, const std::optional<LightTimeline>& timeline, const std::optional<LightFlicker>& flicker) {
  if (timeline) j["timeline"] = timeline_json(*timeline);
  if (flicker) j["flicker"] = {{"amount", flicker->amount}, {"rate_hz", flicker->rate_hz}, {"seed", flicker->seed}};
}

bool keys_direction(const std::optional<LightTimeline>& timeline) {
  return timeline && !timeline->keys.empty() && timeline->keys[0].direction.has_value();
}

}  // namespace

std::string to_json(const Scene& s) {
  Json j;
  j["format"] = kSceneFormatName;
  j["version"] = kSceneFormatVersion;
  j["view"] = {{"angle_deg", s.view.angle_deg},
               {"center", {s.view.center_x, s.view.center_y}},
               {"zoom", s.view.zoom},
               {"placement", std::string(view::placement_name(s.view.placement))}};
  j["output"] = {{"width", s.output.width},
                 {"height", s.output.height},
                 {"background", vec(s.output.background)},
                 {"fps", s.output.fps}};
  Json sprites = Json::array();
  for (const SceneSprite& sp : s.sprites) sprites.push_back({{"name", sp.name}, {"path", sp.path}});
  j["sprites"] = sprites;
  Json objects = Json::array();
  for (const SceneObject& o : s.objects) {
    Json obj = {{"sprite", o.sprite}};
    if (!o.path) obj["position"] = vec(o.position);  // a path places the object (one source of truth)
    obj["rotation_deg"] = o.rotation_deg;
    if (o.clip_box) obj["clip_box"] = {{"min", vec(o.clip_box->min)}, {"max", vec(o.clip_box->max)}};
    if (o.animation)
      obj["animation"] = {{"name", o.animation->name},
                          {"speed", o.animation->speed},
                          {"loop", o.animation->loop},
                          {"start_s", o.animation->start_s}};
    if (o.path) {
      Json points = Json::array();
      for (const glm::dvec3& p : o.path->points) points.push_back(vec(p));
      obj["path"] = {{"points", points},
                     {"speed", o.path->speed},
                     {"closed", o.path->closed},
                     {"start_s", o.path->start_s},
                     {"face_travel", o.path->face_travel}};
    }
    objects.push_back(obj);
  }
  j["objects"] = objects;
  Json lights;
  lights["ambient"] = vec(s.lights.ambient);
  if (s.lights.ambient_timeline) lights["ambient_timeline"] = timeline_json(*s.lights.ambient_timeline);
  Json directional = Json::array();
  for (const SceneDirectionalLight& l : s.lights.directional) {
    Json d;
    if (!keys_direction(l.timeline)) d["direction"] = vec(l.direction);  // else the keys hold it
    d["color"] = vec(l.color);
    d["intensity"] = l.intensity;
    if (l.spin) d["motion"] = {{"spin", {{"period_s", l.spin->period_s}}}};
    if (l.shadow) d["shadow"] = {{"softness", l.shadow->softness}};
    put_animation(d, l.timeline, std::nullopt);
    directional.push_back(d);
  }
  lights["directional"] = directional;
  Json point = Json::array();
  for (const ScenePointLight& l : s.lights.point) {
    // An orbiting light's position is the orbit's (not written: one source of truth in the file).
    Json p;
    if (!l.orbit) p["position"] = vec(l.position);
    p["color"] = vec(l.color);
    p["intensity"] = l.intensity;
    put_attenuation(p, l.falloff, l.k, l.range);
    if (l.orbit) p["motion"] = orbit_json(*l.orbit);
    if (l.shadow) p["shadow"] = {{"softness", l.shadow->softness}};
    put_animation(p, l.timeline, l.flicker);
    point.push_back(p);
  }
  lights["point"] = point;
  Json spot = Json::array();
  for (const SceneSpotLight& l : s.lights.spot) {
    Json p;
    if (!l.orbit) p["position"] = vec(l.position);
    p["direction"] = vec(l.direction);
    p["color"] = vec(l.color);
    p["intensity"] = l.intensity;
    put_attenuation(p, l.falloff, l.k, l.range);
    p["inner_deg"] = l.inner_deg;
    p["outer_deg"] = l.outer_deg;
    if (l.orbit) p["motion"] = orbit_json(*l.orbit);
    if (l.shadow) p["shadow"] = {{"softness", l.shadow->softness}};
    put_animation(p, l.timeline, l.flicker);
    spot.push_back(p);
  }
  lights["spot"] = spot;
  j["lights"] = lights;
  j["lighting"] = {{"model", to_string(s.lighting.model)},
                   {"exposure", s.lighting.exposure},
                   {"tonemap", to_string(s.lighting.tonemap)},
                   {"specular", s.lighting.specular},
                   {"shadow_thickness", s.lighting.shadows.thickness},
                   {"shadow_reach", s.lighting.shadows.reach}};
  // nlohmann writes doubles in the shortest form that reads back to the same bits.
  return j.dump(2) + "\n";
}

void write_scene_json(const Scene& scene, const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << to_json(scene);
  if (!out) throw Error(ErrorKind::io, file.string() + ": cannot be written");
}

// ---- reading -------------------------------------------------------------------------------------

namespace {

// The generic field reader, plus the scene's own compound fields.
struct Reader : JsonReader<SceneFormatError> {
  using JsonReader::choice;
  template <typename E>
  E choice(const Json& j, const std::string& path, std::initializer_list<E> values) const {
    return choice(j, path, values, [](E v) { return to_string(v); });
  }

  void attenuation(const Json& j, const std::string& path, Falloff& falloff, double& k,
                   std::optional<double>& range) const {
    if (const Json* f = optional(j, "falloff"))
      falloff = choice(*f, path + ".falloff", {Falloff::paper_linear, Falloff::paper_squared, Falloff::inverse_square});
    if (const Json* v = optional(j, "k")) k = non_negative(*v, path + ".k");
    if (const Json* v = optional(j, "range")) range = positive(*v, path + ".range");
    // An unbounded inverse-square light reaches every pixel; the per-tile light lists need a bound.
    if (falloff == Falloff::inverse_square && !range) fail(path + ".range", "required for \"inverse-square\"");
  }

  void intensity(const Json& j, const std::string& path, double& value) const {
    if (const Json* v = optional(j, "intensity")) value = non_negative(*v, path + ".intensity");
  }

  // "motion": {"orbit": {...}} of a point or spot light, and its position: either a fixed "position"
  // or an orbit, never both (a position next to an orbit would be a second, ignored answer).
  void placement(const Json& j, const std::string& path, glm::dvec3& position, std::optional<LightOrbit>& orbit) const {
    const Json* m = optional(j, "motion");
    if (!m) {
      position = vec3(at(j, "position", path), path + ".position");
      return;
    }
    if (optional(j, "position")) fail(path + ".position", "not allowed with \"motion\" (the orbit places the light)");
    std::string mp = path + ".motion";
    object(*m, mp, {"orbit"});
    const Json& oj = at(*m, "orbit", mp);
    std::string op = mp + ".orbit";
    object(oj, op, {"center", "radius", "period_s", "phase_deg"});
    LightOrbit o;
    o.center = vec3(at(oj, "center", op), op + ".center");
    o.radius = non_negative(at(oj, "radius", op), op + ".radius");
    o.period_s = positive(at(oj, "period_s", op), op + ".period_s");
    if (const Json* p = optional(oj, "phase_deg")) o.phase_deg = number(*p, op + ".phase_deg");
    orbit = o;
    position = orbit_position(o, 0.0);
  }
};

// "timeline": {"period_s", "keys": [{"t_s", "intensity", "color", "direction"}]}; direction keys only
// where `directions` (directional lights).
LightTimeline read_timeline(const Reader& r, const Json& j, const std::string& path, bool directions) {
  r.object(j, path, {"period_s", "keys"});
  LightTimeline t;
  const Json& keys = r.array(j, "keys", path);
  if (keys.empty()) r.fail(path + ".keys", "expected at least one key");
  for (size_t i = 0; i < keys.size(); ++i) {
    const std::string kp = path + ".keys[" + std::to_string(i) + "]";
    if (directions)
      r.object(keys[i], kp, {"t_s", "intensity", "color", "direction"});
    else
      r.object(keys[i], kp, {"t_s", "intensity", "color"});
    LightKey k;
    k.t_s = r.non_negative(r.at(keys[i], "t_s", kp), kp + ".t_s");
    if (i > 0 && !(k.t_s > t.keys.back().t_s)) r.fail(kp + ".t_s", "keys must be in increasing time");
    if (const Json* v = r.optional(keys[i], "intensity")) k.intensity = r.non_negative(*v, kp + ".intensity");
    if (const Json* v = r.optional(keys[i], "color")) k.color = r.color(*v, kp + ".color");
    if (const Json* v = r.optional(keys[i], "direction")) k.direction = r.direction(*v, kp + ".direction");
    if (!k.intensity && !k.color && !k.direction) r.fail(kp, "a key needs a value (intensity, color or direction)");
    if (i > 0 && (k.intensity.has_value() != t.keys[0].intensity.has_value() ||
                  k.color.has_value() != t.keys[0].color.has_value() ||
                  k.direction.has_value() != t.keys[0].direction.has_value()))
      r.fail(kp, "every key carries the same values as the first");
    t.keys.push_back(k);
  }
  if (const Json* v = r.optional(j, "period_s")) {
    t.period_s = r.positive(*v, path + ".period_s");
    if (!(*t.period_s > t.keys.back().t_s)) r.fail(path + ".period_s", "must be greater than the last key's t_s");
  }
  return t;
}

// "flicker": {"amount", "rate_hz", "seed"}.
LightFlicker read_flicker(const Reader& r, const Json& j, const std::string& path) {
  r.object(j, path, {"amount", "rate_hz", "seed"});
  LightFlicker f;
  f.amount = r.number(r.at(j, "amount", path), path + ".amount");
  if (f.amount < 0.0 || f.amount > 1.0) r.fail(path + ".amount", "expected a number in [0, 1]");
  if (const Json* v = r.optional(j, "rate_hz")) f.rate_hz = r.positive(*v, path + ".rate_hz");
  if (const Json* v = r.optional(j, "seed")) f.seed = r.whole(*v, path + ".seed");
  return f;
}

void read_animation(const Reader& r, const Json& j, const std::string& path, std::optional<LightTimeline>& timeline,
                    std::optional<LightFlicker>& flicker) {
  if (const Json* v = r.optional(j, "timeline")) timeline = read_timeline(r, *v, path + ".timeline", false);
  if (const Json* v = r.optional(j, "flicker")) flicker = read_flicker(r, *v, path + ".flicker");
}

// "path": {"points", "speed", "closed", "start_s", "face_travel"}.
ObjectPath read_path(const Reader& r, const Json& j, const std::string& path) {
  r.object(j, path, {"points", "speed", "closed", "start_s", "face_travel"});
  ObjectPath p;
  const Json& points = r.array(j, "points", path);
  if (points.size() < 2) r.fail(path + ".points", "expected at least two points");
  for (size_t i = 0; i < points.size(); ++i) {
    const std::string pp = path + ".points[" + std::to_string(i) + "]";
    p.points.push_back(r.vec3(points[i], pp));
    if (i > 0 && p.points[i] == p.points[i - 1]) r.fail(pp, "repeats the point before it");
  }
  if (const Json* v = r.optional(j, "closed")) p.closed = r.boolean(*v, path + ".closed");
  if (p.closed && p.points.back() == p.points.front())
    r.fail(path + ".points", "a closed path returns to its first point by itself: leave out the repeat");
  p.speed = r.positive(r.at(j, "speed", path), path + ".speed");
  if (const Json* v = r.optional(j, "start_s")) p.start_s = r.number(*v, path + ".start_s");
  if (const Json* v = r.optional(j, "face_travel")) p.face_travel = r.boolean(*v, path + ".face_travel");
  return p;
}

// "shadow": {"softness": s}: the light casts shadows.
std::optional<SceneShadow> read_shadow(const Reader& r, const Json& j, const std::string& path) {
  const Json* sj = r.optional(j, "shadow");
  if (!sj) return std::nullopt;
  r.object(*sj, path + ".shadow", {"softness"});
  SceneShadow shadow;
  if (const Json* v = r.optional(*sj, "softness")) shadow.softness = r.non_negative(*v, path + ".shadow.softness");
  return shadow;
}

}  // namespace

Scene parse_scene_json(const std::string& text, const std::filesystem::path& file) {
  const Json j = parse_json_document<SceneFormatError>(text, file);
  Reader r{file};
  r.object(j, "(document)", {"format", "version", "view", "output", "sprites", "objects", "lights", "lighting"});
  if (r.at(j, "format", "") != kSceneFormatName) r.fail("format", std::string("expected \"") + kSceneFormatName + "\"");
  const Json& version = r.at(j, "version", "");
  if (!version.is_number_integer() || version.get<int64_t>() != kSceneFormatVersion)
    r.fail("version", "only version " + std::to_string(kSceneFormatVersion) + " is known");

  Scene s;
  if (const Json* v = r.optional(j, "view")) {
    r.object(*v, "view", {"angle_deg", "center", "zoom", "placement"});
    if (const Json* a = r.optional(*v, "angle_deg")) {
      s.view.angle_deg = r.number(*a, "view.angle_deg");
      if (s.view.angle_deg < 0.0 || s.view.angle_deg > 90.0) r.fail("view.angle_deg", "expected degrees in [0, 90]");
    }
    if (const Json* c = r.optional(*v, "center")) {
      if (!c->is_array() || c->size() != 2) r.fail("view.center", "expected [x, y]");
      s.view.center_x = r.number((*c)[0], "view.center[0]");
      s.view.center_y = r.number((*c)[1], "view.center[1]");
    }
    if (const Json* z = r.optional(*v, "zoom")) s.view.zoom = r.positive(*z, "view.zoom");
    if (const Json* p = r.optional(*v, "placement"))
      s.view.placement = r.choice(*p, "view.placement", {view::Placement::pixel, view::Placement::exact},
                                  [](view::Placement mode) { return std::string(view::placement_name(mode)); });
  }
  if (const Json* o = r.optional(j, "output")) {
    r.object(*o, "output", {"width", "height", "background", "fps"});
    s.output.width = r.size(r.at(*o, "width", "output"), "output.width");
    s.output.height = r.size(r.at(*o, "height", "output"), "output.height");
    if (const Json* b = r.optional(*o, "background")) s.output.background = r.color(*b, "output.background");
    if (const Json* f = r.optional(*o, "fps")) s.output.fps = r.positive(*f, "output.fps");
  }

  const Json& sprites = r.array(j, "sprites", "");
  std::set<std::string> names;
  for (std::size_t i = 0; i < sprites.size(); ++i) {
    std::string path = "sprites[" + std::to_string(i) + "]";
    r.object(sprites[i], path, {"name", "path"});
    SceneSprite sp{r.text(r.at(sprites[i], "name", path), path + ".name"),
                   r.text(r.at(sprites[i], "path", path), path + ".path")};
    if (!names.insert(sp.name).second) r.fail(path + ".name", "\"" + sp.name + "\" is named twice");
    // Relative to the scene's folder, or absolute; no NUL or other control character (a NUL would cut
    // the path short where the folder is opened).
    if (has_control_character(sp.path))
      r.fail(path + ".path", "holds a NUL or other control character");
    s.sprites.push_back(std::move(sp));
  }

  const Json& objects = r.array(j, "objects", "");
  if (objects.size() > current_limits().objects)
    r.fail("objects", std::to_string(objects.size()) + " objects, above " +
                          limit_hint("objects", current_limits().objects));
  for (std::size_t i = 0; i < objects.size(); ++i) {
    std::string path = "objects[" + std::to_string(i) + "]";
    const Json& oj = objects[i];
    r.object(oj, path, {"sprite", "position", "rotation_deg", "clip_box", "animation", "path"});
    SceneObject o;
    o.sprite = r.text(r.at(oj, "sprite", path), path + ".sprite");
    if (!names.count(o.sprite)) r.fail(path + ".sprite", "no sprite named \"" + o.sprite + "\"");
    if (const Json* pj = r.optional(oj, "path")) {
      if (r.optional(oj, "position")) r.fail(path + ".position", "not allowed with \"path\" (the path places the object)");
      o.path = read_path(r, *pj, path + ".path");
      o.position = path_placement(*o.path, 0.0).position;
    } else {
      o.position = r.vec3(r.at(oj, "position", path), path + ".position");
    }
    if (const Json* rot = r.optional(oj, "rotation_deg")) o.rotation_deg = r.number(*rot, path + ".rotation_deg");
    if (const Json* cb = r.optional(oj, "clip_box")) {
      r.object(*cb, path + ".clip_box", {"min", "max"});
      ClipBox box{r.vec3(r.at(*cb, "min", path + ".clip_box"), path + ".clip_box.min"),
                  r.vec3(r.at(*cb, "max", path + ".clip_box"), path + ".clip_box.max")};
      for (int a = 0; a < 3; ++a)
        if (!(box.max[a] >= box.min[a])) r.fail(path + ".clip_box", "expected max >= min on every axis");
      o.clip_box = box;
    }
    if (const Json* aj = r.optional(oj, "animation")) {
      const std::string ap = path + ".animation";
      r.object(*aj, ap, {"name", "speed", "loop", "start_s"});
      SceneAnimation a;
      a.name = r.text(r.at(*aj, "name", ap), ap + ".name");
      if (const Json* v = r.optional(*aj, "speed")) a.speed = r.number(*v, ap + ".speed");
      if (const Json* v = r.optional(*aj, "loop")) a.loop = r.boolean(*v, ap + ".loop");
      if (const Json* v = r.optional(*aj, "start_s")) a.start_s = r.number(*v, ap + ".start_s");
      o.animation = std::move(a);
    }
    s.objects.push_back(std::move(o));
  }

  if (const Json* lj = r.optional(j, "lights")) {
    r.object(*lj, "lights", {"ambient", "ambient_timeline", "directional", "point", "spot"});
    if (const Json* a = r.optional(*lj, "ambient")) s.lights.ambient = r.color(*a, "lights.ambient");
    if (const Json* a = r.optional(*lj, "ambient_timeline"))
      s.lights.ambient_timeline = read_timeline(r, *a, "lights.ambient_timeline", false);
    if (r.optional(*lj, "directional")) {
      const Json& list = r.array(*lj, "directional", "lights");
      for (std::size_t i = 0; i < list.size(); ++i) {
        std::string path = "lights.directional[" + std::to_string(i) + "]";
        r.object(list[i], path, {"direction", "color", "intensity", "motion", "shadow", "timeline"});
        SceneDirectionalLight l;
        if (const Json* t = r.optional(list[i], "timeline")) l.timeline = read_timeline(r, *t, path + ".timeline", true);
        if (keys_direction(l.timeline)) {
          if (r.optional(list[i], "direction"))
            r.fail(path + ".direction", "not allowed with direction keys (the timeline turns the light)");
          l.direction = *timeline_at(*l.timeline, 0.0).direction;
        } else {
          l.direction = r.direction(r.at(list[i], "direction", path), path + ".direction");
        }
        l.color = r.color(r.at(list[i], "color", path), path + ".color");
        r.intensity(list[i], path, l.intensity);
        if (const Json* m = r.optional(list[i], "motion")) {
          if (keys_direction(l.timeline))
            r.fail(path + ".motion", "not allowed with direction keys (the timeline turns the light)");
          r.object(*m, path + ".motion", {"spin"});
          const Json& sj = r.at(*m, "spin", path + ".motion");
          r.object(sj, path + ".motion.spin", {"period_s"});
          l.spin = LightSpin{r.positive(r.at(sj, "period_s", path + ".motion.spin"), path + ".motion.spin.period_s")};
        }
        l.shadow = read_shadow(r, list[i], path);
        s.lights.directional.push_back(l);
      }
    }
    if (r.optional(*lj, "point")) {
      const Json& list = r.array(*lj, "point", "lights");
      for (std::size_t i = 0; i < list.size(); ++i) {
        std::string path = "lights.point[" + std::to_string(i) + "]";
        r.object(list[i], path,
                 {"position", "color", "intensity", "falloff", "k", "range", "motion", "shadow", "timeline", "flicker"});
        ScenePointLight l;
        r.placement(list[i], path, l.position, l.orbit);
        l.color = r.color(r.at(list[i], "color", path), path + ".color");
        r.intensity(list[i], path, l.intensity);
        r.attenuation(list[i], path, l.falloff, l.k, l.range);
        l.shadow = read_shadow(r, list[i], path);
        read_animation(r, list[i], path, l.timeline, l.flicker);
        s.lights.point.push_back(l);
      }
    }
    if (r.optional(*lj, "spot")) {
      const Json& list = r.array(*lj, "spot", "lights");
      for (std::size_t i = 0; i < list.size(); ++i) {
        std::string path = "lights.spot[" + std::to_string(i) + "]";
        r.object(list[i], path,
                 {"position", "direction", "color", "intensity", "falloff", "k", "range", "inner_deg", "outer_deg",
                  "motion", "shadow", "timeline", "flicker"});
        SceneSpotLight l;
        r.placement(list[i], path, l.position, l.orbit);
        l.direction = r.direction(r.at(list[i], "direction", path), path + ".direction");
        l.color = r.color(r.at(list[i], "color", path), path + ".color");
        r.intensity(list[i], path, l.intensity);
        r.attenuation(list[i], path, l.falloff, l.k, l.range);
        if (const Json* v = r.optional(list[i], "inner_deg")) l.inner_deg = r.number(*v, path + ".inner_deg");
        if (const Json* v = r.optional(list[i], "outer_deg")) l.outer_deg = r.number(*v, path + ".outer_deg");
        // As the API's SpotLightDesc: an inner angle at or past the outer one is a hard edge at the outer.
        if (!(l.outer_deg > 0.0 && l.outer_deg <= 180.0)) r.fail(path + ".outer_deg", "expected a number in (0, 180]");
        if (!(l.inner_deg >= 0.0 && l.inner_deg <= 180.0)) r.fail(path + ".inner_deg", "expected a number in [0, 180]");
        l.shadow = read_shadow(r, list[i], path);
        read_animation(r, list[i], path, l.timeline, l.flicker);
        s.lights.spot.push_back(l);
      }
    }
  }
  if (const Json* lj = r.optional(j, "lighting")) {
    r.object(*lj, "lighting", {"model", "exposure", "tonemap", "specular", "shadow_thickness", "shadow_reach"});
    if (const Json* m = r.optional(*lj, "model"))
      s.lighting.model = r.choice(*m, "lighting.model", {LightingModel::paper, LightingModel::extended});
    if (const Json* e = r.optional(*lj, "exposure")) s.lighting.exposure = r.positive(*e, "lighting.exposure");
    if (const Json* t = r.optional(*lj, "tonemap"))
      s.lighting.tonemap = r.choice(*t, "lighting.tonemap", {ToneMap::clamp, ToneMap::reinhard, ToneMap::aces_fitted});
    if (const Json* sp = r.optional(*lj, "specular")) s.lighting.specular = r.boolean(*sp, "lighting.specular");
    if (const Json* t = r.optional(*lj, "shadow_thickness"))
      s.lighting.shadows.thickness = r.positive(*t, "lighting.shadow_thickness");
    if (const Json* t = r.optional(*lj, "shadow_reach")) s.lighting.shadows.reach = r.positive(*t, "lighting.shadow_reach");
  }
  const size_t light_count = s.lights.directional.size() + s.lights.point.size() + s.lights.spot.size();
  if (light_count > current_limits().lights)
    r.fail("lights", std::to_string(light_count) + " lights, above " + limit_hint("lights", current_limits().lights));
  size_t casting = 0;
  for (const auto& l : s.lights.directional) casting += l.shadow.has_value();
  for (const auto& l : s.lights.point) casting += l.shadow.has_value();
  for (const auto& l : s.lights.spot) casting += l.shadow.has_value();
  if (casting > lighting::kMaxShadowedLights)
    r.fail("lights", std::to_string(casting) + " lights cast shadows; at most " +
                         std::to_string(lighting::kMaxShadowedLights) + " may (each marches a ray per lit pixel)");
  return s;
}

Scene read_scene_json(const std::filesystem::path& file) {
  return parse_scene_json(read_text_file<SceneFormatError>(file), file);
}

std::filesystem::path sprite_folder(const std::filesystem::path& scene_file, const SceneSprite& sprite) {
  return scene_file.parent_path() / sprite.path;
}

// ---- the paper's map as a scene -----------------------------------------------------------------

namespace {

glm::dvec3 rgb(uint32_t hex) {
  return {double((hex >> 16) & 0xff) / 255.0, double((hex >> 8) & 0xff) / 255.0, double(hex & 0xff) / 255.0};
}

bool is_flat_tile(const PaperMap& map, uint32_t sprite) { return map.tiles.at(sprite).ends_with("/flat"); }

// PaperSceneOptions::cull_hidden_sides: in staggered order the sides of tile (c, r) project onto the
// cells (c', r-1) for the two neighbours below (odd rows are shifted half a cell right) and (c, r-2).
bool paper_sides_hidden(const PaperMap& map, const PlacedTile& t) {
  if (!is_flat_tile(map, t.sprite) || t.row < 2) return false;
  const auto flat_at_level = [&](int64_t column, uint32_t row) {
    if (column < 0 || column >= int64_t(map.width)) return false;
    const std::vector<uint32_t>& stack = map.cells[row][size_t(column)];
    return stack.size() > t.level && is_flat_tile(map, stack[t.level]);
  };
  const int64_t c = t.column, left = t.row % 2 ? c : c - 1;
  return flat_at_level(left, t.row - 1) && flat_at_level(left + 1, t.row - 1) && flat_at_level(c, t.row - 2);
}

}  // namespace

Scene scene_from_paper_map(const PaperMap& map, const PaperSceneOptions& options) {
  Scene s;
  s.output = options.output;
  s.view.angle_deg = 30.0;  // the paper's tiles are rendered at 30 degrees only
  // One sprite per distinct folder: a map may list a folder twice (its tiles then share the sprite).
  std::set<std::string> listed;
  for (const std::string& tile : map.tiles)
    if (listed.insert(tile).second)
      s.sprites.push_back({tile, (std::filesystem::path(options.seed_assets) / tile).generic_string()});

  const PaperMapGeometry& g = options.geometry;
  for (const PlacedTile& t : map.placed) {
    SceneObject o{map.tiles.at(t.sprite), t.position, 0.0, std::nullopt};
    // The cell-level box (the paper's renderer grew it by 4 px so tile edges are not cut).
    const double h = g.cell_world / 2.0 + 4.0, v = g.level_world / 2.0 + 4.0;
    if (options.cell_clip_boxes) o.clip_box = ClipBox{{-h, -h, -v}, {h, h, v}};
    if (options.cull_hidden_sides && paper_sides_hidden(map, t))
      o.clip_box = ClipBox{{-h, -h, g.level_world / 2.0 - 4.0}, {h, h, v}};
    s.objects.push_back(std::move(o));
  }

  // View: the ground point (z = 0) under the centre of the screen rectangle spanned by the cells'
  // origins at level 0 (for the default geometry, cell (c, r) projects to (128 c + 64 (r mod 2), 32 r)).
  if (map.width > 0 && map.height > 0) {
    glm::dvec2 lo{1e300}, hi{-1e300};
    for (uint32_t r = 0; r < map.height; ++r)
      for (uint32_t c = 0; c < map.width; ++c) {
        glm::dvec2 p = view::project(s.view.angle_deg, paper_cell_position(c, r, 0, g));
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
    glm::dvec2 mid = (lo + hi) * 0.5;
    // Invert sx = (x + y)/sqrt(2), sy = (y - x)/sqrt(2) sin(a) at z = 0.
    double sum = mid.x * std::sqrt(2.0), diff = mid.y * std::sqrt(2.0) / std::sin(s.view.angle_deg * M_PI / 180.0);
    s.view.center_x = (sum - diff) / 2.0;
    s.view.center_y = (sum + diff) / 2.0;
  }

  // Lights: the paper's demo program (awesome2D demo/demo.d, the program the paper measured) set an
  // ambient of 0.1, directional lights toward (1, 0, 0.8) colour #C0C0F0 and toward (1, 1, 0) #F02020,
  // and point lights at (40, 200, 70) #FF0000 and (100, 400, 70) #FFFF00 with attenuation 1.1 in its
  // squared form. Neither the paper's text nor the demo moves a light (the demo's stay where they are
  // put), so the motion is ours: every point light orbits the map centre at z = 70, each on its own
  // radius and period so the set never repeats in step; the demo's two start (t = 0) at the demo's
  // positions. Lights beyond the demo's are made up deterministically: directional ones around the
  // compass at 45 degrees elevation (fixed), point ones at golden-angle phases on radii 0.4..1 of a ring.
  s.lights.ambient = glm::dvec3(0.1);
  const SceneDirectionalLight demo_directional[2] = {{{1.0, 0.0, 0.8}, rgb(0xC0C0F0)},
                                                     {{1.0, 1.0, 0.0}, rgb(0xF02020)}};
  for (uint32_t i = 0; i < options.directional_lights; ++i) {
    if (i < 2) {
      s.lights.directional.push_back(demo_directional[i]);
    } else {
      double a = double(i) * 2.399963229728653;  // golden angle: no two made-up lights coincide
      s.lights.directional.push_back({{std::cos(a), std::sin(a), 1.0}, glm::dvec3(0.25)});
    }
  }
  const glm::dvec2 demo_point[2] = {{40.0, 200.0}, {100.0, 400.0}};
  const uint32_t demo_colour[2] = {0xFF0000, 0xFFFF00};
  const uint32_t palette[6] = {0x00FF00, 0x0080FF, 0xFF00FF, 0x00FFFF, 0xFFFFFF, 0xFF8000};
  glm::dvec3 centre{s.view.center_x, s.view.center_y, 70.0};
  double ring = 0.35 * std::max(1.0, double(std::max(map.width, map.height))) * g.cell_world;
  for (uint32_t i = 0; i < options.point_lights; ++i) {
    LightOrbit o;
    o.center = centre;
    o.period_s = 8.0 + 4.0 * double(i);  // 8, 12, 16, ... s
    if (i < 2) {
      glm::dvec2 d = demo_point[i] - glm::dvec2(centre);
      o.radius = std::hypot(d.x, d.y);
      o.phase_deg = std::atan2(d.y, d.x) * (180.0 / M_PI);
    } else {
      o.radius = ring * (0.4 + 0.15 * double((i - 2) % 5));
      o.phase_deg = double(i - 2) * 137.50776405003785;  // the golden angle in degrees
    }
    ScenePointLight l;
    l.position = orbit_position(o, 0.0);  // what parse_scene_json derives, so the scene round-trips
    l.color = rgb(i < 2 ? demo_colour[i] : palette[(i - 2) % 6]);
    l.falloff = Falloff::paper_squared;
    l.k = 1.1;
    l.orbit = o;
    s.lights.point.push_back(l);
  }
  return s;
}

}  // namespace relume::scene
