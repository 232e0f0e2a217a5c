// What relume-bench's runs share: the machine they ran on, the output folder rule, atomic text files.
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/gpu/context.h"
#include "engine/image/cpu_image.h"
#include "engine/runtime/reference_frame.h"
#if RELUME_BENCH_GL2
#include "bench/gl2/gl2_renderer.h"
#endif

namespace relume::bench {

inline double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::string read_first_line(const std::filesystem::path& file);

// Device, driver, Mesa and LLVM versions, CPU, threads, date, load, validation; GL's renderer when
// `gl2_wanted` (a GL context is made once per process, see gl2_context).
nlohmann::json machine_block(const gpu::Device& device, bool validation, bool gl2_wanted);

// Mirrors `relume`'s rule for --out (cli/output_guard.h): only a new folder, an empty one or one this
// program wrote (its marker file) is written into; anything else is the user's (ErrorKind::input).
void prepare_out_dir(const std::filesystem::path& dir);

// The reference as an 8-bit image; with `against`, |against - reference| x 32 instead (the difference to look at).
CpuImage reference_image(const runtime::ReferenceFrame& reference, const CpuImage* against = nullptr);

// `count` windowed inverse-square point lights, the same on every run (a fixed LCG), spread evenly over
// a width x height screen of `view` at 30-110 px above the ground, range 96-192 px, dimmer the more
// there are (each pixel sees about the same total light whatever the count).
std::vector<lighting::PointLight> range_limited_lights(uint32_t count, const runtime::FrameView& view, uint32_t width,
                                                       uint32_t height);

// Through a temporary file and a rename: a failed run never leaves half a file.
void write_text(const std::filesystem::path& file, const std::string& text);

#if RELUME_BENCH_GL2
// The process's one GL context (EGL, surfaceless); null with the reason in `error` when there is none.
gl2::Context* gl2_context(std::string* error);
#endif

}  // namespace relume::bench
