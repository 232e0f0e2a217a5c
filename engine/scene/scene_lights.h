// A scene's lights and lighting settings as the runtime's types (engine/lighting/): the bridge from the
// JSON scene (scene.h) to the reference and the renderer. Motion is evaluated at a time in seconds, in
// double precision, so frame n of every run sees exactly the same lights.
#pragma once

#include <cstdint>

#include "engine/lighting/lights.h"
#include "engine/lighting/reference.h"
#include "engine/scene/scene.h"

namespace relume::scene {

// Every light of the scene at time_s: ambient; directional (toward = direction, spun if it has a spin);
// point and spot (position from the orbit if any; range absent -> 0, i.e. no window). Colours, intensity,
// k, range and cone angles narrow to float here (what the GPU receives); positions stay double.
lighting::LightSet lights_at(const Scene& scene, double time_s);

// The model's options: mode paper/extended, view angle = scene.view.angle_deg, exposure, tone map
// (none -> clamp, reinhard -> reinhard, aces -> aces_fitted).
lighting::Options lighting_options(const Scene& scene);

// Whether specular is drawn: lighting.specular in the extended model (the paper's model has none).
// Separate from lighting::Options, which has no such switch: a renderer skips the specular term when false.
bool specular_enabled(const Scene& scene);

// Time of frame `frame`: frame / output.fps seconds.
double frame_time_s(const Scene& scene, uint32_t frame);

}  // namespace relume::scene
