// The demo's walking character: a low-poly, skinned humanoid with a looping walk, generated in code
// as a self-contained glTF 2.0 file (JSON, one base64 data-URI buffer), so `relume demo` needs no files.
//
// Axes and units: glTF's standard +Y up in the file (load it with UpAxis::y, which makes it Z up); it
// faces and walks toward +X, its left side toward file -Z (model +Y after loading). It stands on
// y = 0 with the body's vertical axis (hips, ankles) over the origin, kDemoCharacterHeight units tall
// in the rest pose, and in every walk pose stays inside |x|, |z| <= kDemoCharacterHalfExtent (file
// axes; |x|, |y| in model space).
//
// Look: skin head with a nose and a hair cap, tapered blue tunic with sleeves, leather belt, skin
// hands, trousers, dark boots: six materials (metallic 0), one primitive each, smooth normals, all
// skinned to one skin.
//
// Skeleton (15 joints, bind pose without rotations): hips (root) -> spine -> chest -> neck -> head;
// chest -> upper_arm.L/R -> forearm.L/R; hips -> thigh.L/R -> shin.L/R -> foot.L/R.
//
// Animation kDemoCharacterWalk: kDemoCharacterWalkPeriodS long, 17 LINEAR keys (every 1/16 s, the
// last equal to the first, so it loops seamlessly); a walk in place, for the game to move. Thighs
// swing from 28 degrees forward to 13 back (the whole leg about +-25), knees bend up to 48 degrees in
// the swing, feet land on the heel and push off from the toe, arms swing 20 degrees against the legs
// with bent elbows, the chest twists 6 degrees, and the hips bob about 0.05 units (up at mid-stride)
// so that the lowest foot touches y = 0 at every key (within 0.003 between keys). The right heel
// strikes at 0.25 s, the left at 0.75 s.
#pragma once

#include <cstdint>
#include <string>

#include "prerender/model/model.h"

namespace relume::prerender {

inline constexpr const char* kDemoCharacterWalk = "walk";  // the one animation's name
inline constexpr double kDemoCharacterWalkPeriodS = 1.0;   // its duration: one full stride, both legs
inline constexpr UpAxis kDemoCharacterUpAxis = UpAxis::y;  // what to load and pre-render it with
inline constexpr double kDemoCharacterHeight = 1.45;       // rest pose, model units (top of the hair)
inline constexpr double kDemoCharacterHalfExtent = 0.5;    // horizontal reach of any walk pose from the origin
// The smallest even sprite that holds every facing of 8 (evenly spaced) of every walk pose with 2 px
// to spare, at the demo's view (30 degrees, 45.44 px per unit) with the origin at the image centre,
// as demo_models.h sizes its props.
inline constexpr uint32_t kDemoCharacterSpriteWidth = 42;
inline constexpr uint32_t kDemoCharacterSpriteHeight = 120;

// The character's glTF JSON text; the same bytes on every call.
std::string demo_character_gltf();

}  // namespace relume::prerender
