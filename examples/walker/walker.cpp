// relume-walker: a character walks the paper's map, carrying a lamp; torches flicker at the map's corners.
// Relume owns the device and the window; the game only moves things and calls draw().
//
//   relume-walker SEED_ASSETS [--headless] [--autopilot] [--frames N] [--out FILE.png] [--width W] [--height H]
//
// Keys: arrows or WASD walk (in screen directions), Shift runs, Esc quits. Headless, or with --autopilot,
// the character walks a loop around the map on its own. Exit code 0, or 1 with a message on any error
// (including a validation message when RELUME_VALIDATION=1).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <relume/relume.h>

namespace {

struct Options {
  std::filesystem::path seed_assets;
  bool headless = false;
  bool autopilot = false;
  int frames = 0;  // 0: until the window closes (headless: 120)
  std::filesystem::path out;
  uint32_t width = 1024, height = 768;
};

[[noreturn]] void usage_error(const std::string& message) {
  std::fprintf(stderr, "relume-walker: %s\nusage: relume-walker SEED_ASSETS [--headless] [--autopilot] "
                       "[--frames N] [--out FILE.png] [--width W] [--height H]\n", message.c_str());
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage_error(a + " needs a value");
      return argv[++i];
    };
    auto number = [&](long lo, long hi) {
      const std::string v = value();
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end || n < lo || n > hi)
        usage_error(a + ": '" + v + "' is not a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      return n;
    };
    if (a == "--headless") o.headless = true;
    else if (a == "--autopilot") o.autopilot = true;
    else if (a == "--frames") o.frames = int(number(1, 1000000));
    else if (a == "--out") o.out = value();
    else if (a == "--width") o.width = uint32_t(number(16, 8192));
    else if (a == "--height") o.height = uint32_t(number(16, 8192));
    else if (!a.empty() && a[0] == '-') usage_error("unknown option " + a);
    else if (o.seed_assets.empty()) o.seed_assets = a;
    else usage_error("one seed-assets folder only");
  }
  if (o.seed_assets.empty()) usage_error("the seed-assets folder (with maps/testMap.yaml) is required");
  if (o.headless) o.autopilot = true;
  if (o.headless && o.frames == 0) o.frames = 120;
  return o;
}

// Screen directions on the ground: right is world (1, 1)/sqrt(2), up the screen is (-1, 1)/sqrt(2).
relume::Vec3 ground_direction(double right, double up) {
  const double r = 1.0 / std::sqrt(2.0);
  return {(right - up) * r, (right + up) * r, 0.0};
}

struct Torch {
  relume::ObjectHandle flame;
  relume::LightHandle light;
  float base = 1.0f;
  double phase = 0.0;
};

// Flicker: a few incommensurate sines, so it never visibly repeats; stays within +-20%.
float flicker(double t, double phase) {
  return float(1.0 + 0.10 * std::sin(13.0 * t + phase) + 0.06 * std::sin(31.0 * t + 2.3 * phase) +
               0.04 * std::sin(57.0 * t + 0.7 * phase));
}

int run(const Options& o) {
  relume::RuntimeDesc desc;
  desc.title = "relume walker";
  desc.width = o.width, desc.height = o.height;
  desc.headless = o.headless;
  relume::Runtime relume(desc);

  const relume::Runtime::SceneContents map = relume.load_scene(o.seed_assets / "maps/testMap.yaml");
  if (map.objects.empty()) throw relume::Error(relume::ErrorKind::input, "the map has no tiles");

  // The walkable ground: the map's level-0 tiles, each a square of the tile sprite's width on the ground.
  struct Ground {
    double x, y;
  };
  std::vector<Ground> ground;
  double ground_z = 1e300;
  for (relume::ObjectHandle h : map.objects) ground_z = std::min(ground_z, relume.object(h).position.z);
  const relume::SpriteInfo tile = relume.sprite_info(relume.object(map.objects.front()).sprite);
  for (relume::ObjectHandle h : map.objects) {
    const relume::Vec3 p = relume.object(h).position;
    if (p.z == ground_z) ground.push_back({p.x, p.y});
  }
  const double half_tile = std::max(tile.texel_max.x, tile.texel_max.y);
  auto walkable = [&](double x, double y) {
    return std::any_of(ground.begin(), ground.end(), [&](const Ground& g) {
      return std::abs(x - g.x) <= half_tile && std::abs(y - g.y) <= half_tile;
    });
  };
  // The ground tile nearest to fractions (fr, fu) of the map's extent along screen right and screen up.
  auto ground_at = [&](double fr, double fu) {
    double r0 = 1e300, r1 = -1e300, u0 = 1e300, u1 = -1e300;
    for (const Ground& g : ground)
      r0 = std::min(r0, g.x + g.y), r1 = std::max(r1, g.x + g.y), u0 = std::min(u0, g.y - g.x), u1 = std::max(u1, g.y - g.x);
    const double r = r0 + fr * (r1 - r0), u = u0 + fu * (u1 - u0);
    const Ground* best = &ground.front();
    for (const Ground& g : ground)
      if (std::hypot(g.x + g.y - r, g.y - g.x - u) < std::hypot(best->x + best->y - r, best->y - best->x - u)) best = &g;
    return *best;
  };
  ground_z += tile.texel_max.z;  // the tiles' top face: their highest texels

  // The character stands on the ground: its sprite's lowest texel on the tiles' top face.
  const relume::SpriteHandle player_sprite = relume.load_sprite(o.seed_assets / "sprites/player");
  const double feet = -relume.sprite_info(player_sprite).texel_min.z;
  const Ground start = ground_at(0.5, 0.5);
  relume::Vec3 at{start.x, start.y, ground_z + feet};
  const relume::ObjectHandle player = relume.create_object({.sprite = player_sprite, .position = at});
  const relume::Vec3 lamp_offset{0, 0, 60};
  const relume::LightHandle lamp = relume.create_light(relume::PointLightDesc{
      .position = {at.x, at.y, at.z + lamp_offset.z}, .colour = {1.0f, 0.85f, 0.6f}, .intensity = 1.6f,
      .falloff = relume::Falloff::paper_squared, .k = 1.0f, .shadows = true, .shadow_softness = 4.0f});

  // Torches on four ground tiles around the map: a glowing sphere each, its light just above it (a light
  // inside the sphere would light only its inside). The lamp alone casts shadows (each shadow-casting
  // light marches a ray per lit pixel: on a CPU rasterizer that is the frame's largest cost).
  const relume::SpriteHandle flame_sprite = relume.load_sprite(o.seed_assets / "sprites/lights/point");
  const relume::SpriteInfo flame = relume.sprite_info(flame_sprite);
  std::vector<Torch> torches;
  int i = 0;
  for (double fr : {0.2, 0.8})
    for (double fu : {0.2, 0.8}) {
      const Ground g = ground_at(fr, fu);
      const relume::Vec3 p{g.x, g.y, ground_z - flame.texel_min.z + 24.0};
      Torch t;
      t.flame = relume.create_object({.sprite = flame_sprite, .position = p});
      t.base = 1.3f;
      t.phase = 1.7 * i++;
      t.light = relume.create_light(relume::PointLightDesc{
          .position = {p.x, p.y, p.z + flame.texel_max.z + 12.0}, .colour = {1.0f, 0.55f, 0.25f},
          .intensity = t.base, .falloff = relume::Falloff::paper_squared, .k = 1.2f});
      torches.push_back(t);
    }

  // Night: the map's own lights dimmed to moonlight, so the lamp and the torches do the work.
  for (relume::LightHandle h : map.lights) relume.set_light_intensity(h, 0.25f);
  relume::LightingDesc lit = relume.lighting();
  lit.ambient = {0.16f, 0.16f, 0.24f};
  relume.set_lighting(lit);

  const double walk_speed = 140.0;  // world px per second
  double t = 0.0, walked = 0.0, total_cpu_ms = 0.0;
  int frame = 0;
  relume::FrameInfo info;
  using Clock = std::chrono::steady_clock;
  Clock::time_point last = Clock::now();
  relume::Camera camera = relume.camera();
  camera.centre = at;
  while (relume.poll() && (o.frames == 0 || frame < o.frames)) {
    const Clock::time_point now = Clock::now();
    // Headless runs in fixed steps, so the same run draws the same frames.
    const double dt = o.headless ? 1.0 / 60.0 : std::min(0.1, std::chrono::duration<double>(now - last).count());
    last = now;
    t += dt;
    if (!o.headless && relume.key_down(relume::Key::escape)) break;

    double right = 0, up = 0;
    if (o.autopilot) {
      // A loop around the map's middle: right, up, left, down, 2 s each.
      const int leg = int(t / 2.0) % 4;
      right = leg == 0 ? 1 : leg == 2 ? -1 : 0;
      up = leg == 1 ? 1 : leg == 3 ? -1 : 0;
    } else {
      right = double(relume.key_down(relume::Key::right) || relume.key_down(relume::Key::d)) -
              double(relume.key_down(relume::Key::left) || relume.key_down(relume::Key::a));
      up = double(relume.key_down(relume::Key::up) || relume.key_down(relume::Key::w)) -
           double(relume.key_down(relume::Key::down) || relume.key_down(relume::Key::s));
    }
    if (right != 0 || up != 0) {
      const double len = std::hypot(right, up);
      const relume::Vec3 dir = ground_direction(right / len, up / len);
      const double speed = walk_speed * (!o.headless && relume.key_down(relume::Key::left_shift) ? 2.0 : 1.0);
      // Off the ground it does not go: along each axis on its own, so it slides along an edge.
      relume::Vec3 next = at;
      if (walkable(at.x + dir.x * speed * dt, at.y)) next.x += dir.x * speed * dt;
      if (walkable(next.x, at.y + dir.y * speed * dt)) next.y += dir.y * speed * dt;
      walked += std::hypot(next.x - at.x, next.y - at.y);
      at = next;
      relume.set_position(player, at);
      // Face the way it walks (the nearest of the sprite's pre-rendered rotations is drawn).
      relume.set_rotation(player, std::atan2(dir.y, dir.x) * 180.0 / M_PI);
    }
    relume.set_light_position(lamp, {at.x, at.y, at.z + lamp_offset.z});
    for (const Torch& torch : torches) relume.set_light_intensity(torch.light, torch.base * flicker(t, torch.phase));

    // The camera follows, lagging a little.
    const double follow = 1.0 - std::exp(-4.0 * dt);
    camera.centre = {camera.centre.x + (at.x - camera.centre.x) * follow,
                     camera.centre.y + (at.y - camera.centre.y) * follow, camera.centre.z};
    relume.set_camera(camera);

    info = relume.draw();
    total_cpu_ms += info.cpu_ms;
    ++frame;
  }
  if (!o.out.empty()) relume::write_png(o.out, relume.read_image());

  const uint32_t messages = relume.validation_messages();
  std::printf("relume-walker: walked %.0f px in %d frames on %s: %u objects drawn, %u point lights, "
              "%.2f ms CPU per frame; %u validation messages\n",
              walked, frame, relume.device_name().c_str(), info.objects_drawn, info.point_lights,
              frame ? total_cpu_ms / frame : 0.0, messages);
  return messages == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse(argc, argv);
  try {
    return run(options);
  } catch (const relume::Error& e) {
    std::fprintf(stderr, "relume-walker: %s\n", e.what());
    return 1;
  }
}
