// The GL2 path's shaders (GLSL 1.20, GL 2.1): the paper's sprite shaders, lit in the paper mode of
// docs/LIGHTING.md term for term as shaders/glsl/relume/lighting.glsl computes it. One source; each
// variant's program is this source with its #defines (gl2_renderer.cpp):
//   DIR_LIGHTS, POINT_LIGHTS  light slots (4 + 8, from less-lights 2 + 6)
//   SHADER_IF                 fshader-if: the light loops exit early, one check per two lights
//   BBOX_ATTRIB               bbox-attrib: the sprite's box comes in vertex attributes, not uniforms
//   CLIP                      cull-pixels: the quad is restricted to the clip box's screen rect and
//                             texels outside the clip box are discarded
#pragma once

namespace relume::gl2 {

// Screen px with y down, as the Vulkan renderer's quads; the paper's shader projected the object with
// a view matrix, here the object's placed screen origin comes from the CPU in double (as
// runtime::placed_origin computes it), so both paths put every texel on the same pixel.
inline constexpr const char* kVertexShader = R"(
attribute vec2 a_corner;  // the quad corner in image px relative to the sprite's origin
attribute vec2 a_texel;   // the same corner in texels of the facing's texture (or its page)
#ifdef BBOX_ATTRIB
attribute vec3 a_box_min;
attribute vec3 a_box_size;
varying vec3 v_box_min;
varying vec3 v_box_size;
#endif
uniform vec3 u_view;    // 2/width, 2/height, zoom
uniform vec2 u_origin;  // screen px of the object's origin (runtime::placed_origin)
#ifdef CLIP
uniform vec4 u_quad;    // screen rect of the clip box's projection (+1 px): the quad is cut to it
#endif
varying vec2 v_texel;

void main() {
  vec2 screen = u_origin + u_view.z * a_corner;
  vec2 texel = a_texel;
#ifdef CLIP
  vec2 cut = clamp(screen, u_quad.xy, u_quad.zw);
  texel += (cut - screen) / u_view.z;
  screen = cut;
#endif
  v_texel = texel;
#ifdef BBOX_ATTRIB
  v_box_min = a_box_min;
  v_box_size = a_box_size;
#endif
  gl_Position = vec4(screen.x * u_view.x - 1.0, 1.0 - screen.y * u_view.y, 0.0, 1.0);
}
)";

inline constexpr const char* kFragmentShader = R"(
uniform sampler2D u_color;   // sRGB codes, straight alpha (RGBA8)
uniform sampler2D u_normal;  // n*0.5 + 0.5 (RGBA16)
uniform sampler2D u_offset;  // position in the box, 0..1 (RGBA16)
uniform vec2 u_inv_size;     // 1 / the texture's size
uniform vec3 u_position;     // the object's origin, camera-relative world px
#ifdef BBOX_ATTRIB
varying vec3 v_box_min;
varying vec3 v_box_size;
#else
uniform vec3 u_box_min;
uniform vec3 u_box_size;
#endif
#ifdef CLIP
uniform vec3 u_clip_min;  // the clip box in offset-texture space (0..1 over the sprite's box)
uniform vec3 u_clip_max;
#endif
uniform vec3 u_ambient;
uniform vec3 u_dir_toward[DIR_LIGHTS];  // unit
uniform vec3 u_dir_colour[DIR_LIGHTS];  // colour * intensity; 0 in unused slots
uniform vec3 u_point_position[POINT_LIGHTS];  // camera-relative world px
uniform vec3 u_point_colour[POINT_LIGHTS];
uniform vec3 u_point_falloff[POINT_LIGHTS];   // k, range, falloff code (lighting::Falloff)
#ifdef SHADER_IF
uniform ivec2 u_light_count;  // directional, point
#endif
varying vec2 v_texel;

// Branch-free (selects only): before fshader-if the shader has no branches but discard.
float attenuation(vec3 f, float d) {
  float linear = 1.0 / (1.0 + f.x * d);
  float squared = 1.0 / (1.0 + f.x * d / 128.0);
  squared *= squared;
  float r = d / max(f.y, 1e-30);
  float window = clamp(1.0 - r * r * r * r, 0.0, 1.0);
  float inverse_square = 1.0 / (1.0 + f.x * d * d) * (f.y > 0.0 ? window * window : 1.0);
  return f.z < 0.5 ? linear : (f.z < 1.5 ? squared : inverse_square);
}

vec3 directional(int i, vec3 n, vec3 md) {
  return md * u_dir_colour[i] * max(dot(n, u_dir_toward[i]), 0.0);
}

vec3 point(int i, vec3 n, vec3 p, vec3 md) {
  vec3 to = u_point_position[i] - p;
  float d = length(to);
  // A light exactly at the texel has no direction and adds nothing (the reference's rule).
  float nl = d > 0.0 ? max(dot(n, to / d), 0.0) : 0.0;
  return md * (u_point_colour[i] * attenuation(u_point_falloff[i], d)) * nl;
}

void main() {
  vec2 tc = (floor(v_texel) + 0.5) * u_inv_size;  // the texel's centre: nearest, exactly
  vec4 color = texture2D(u_color, tc);
  if (color.a <= 0.0) discard;
  vec3 offset = texture2D(u_offset, tc).xyz;
#ifdef CLIP
  if (any(lessThan(offset, u_clip_min)) || any(greaterThan(offset, u_clip_max))) discard;
#endif
#ifdef BBOX_ATTRIB
  vec3 p = u_position + (v_box_min + offset * v_box_size);
#else
  vec3 p = u_position + (u_box_min + offset * u_box_size);
#endif
  vec3 nn = texture2D(u_normal, tc).xyz * 2.0 - 1.0;
  vec3 n = nn / max(length(nn), 1e-20);
  vec3 md = color.rgb;  // paper mode: the stored sRGB codes as they are
  vec3 sum = vec3(0.0);
#ifdef SHADER_IF
  for (int i = 0; i < DIR_LIGHTS; i += 2) {
    if (i >= u_light_count.x) break;
    sum += directional(i, n, md);
    sum += directional(i + 1, n, md);
  }
  for (int i = 0; i < POINT_LIGHTS; i += 2) {
    if (i >= u_light_count.y) break;
    sum += point(i, n, p, md);
    sum += point(i + 1, n, p, md);
  }
#else
  for (int i = 0; i < DIR_LIGHTS; ++i) sum += directional(i, n, md);
  for (int i = 0; i < POINT_LIGHTS; ++i) sum += point(i, n, p, md);
#endif
  gl_FragColor = vec4(clamp(u_ambient * md + sum, 0.0, 1.0), color.a);
}
)";

}  // namespace relume::gl2
