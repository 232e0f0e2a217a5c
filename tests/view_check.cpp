// Checks a `relume view` screenshot against `relume render` of the same scene (View.* tests):
//   relume_view_check VIEW.png RENDER.png [--max-mean-diff D] [--min-match F] [--diff-out DIFF.png]
// - same size;
// - the render shows a scene: at least 20% of its pixels differ from its most common colour;
// - the middle half of the rows (clear of the overlay, which sits along the top and bottom edges)
//   matches: mean absolute difference <= D (8-bit units, default 2) and a fraction >= F (default
//   0.98) of pixels within 4 on every channel; moving lights need a looser D and F;
// - the overlay is there: the top-left corner holds at least 500 more near-white pixels than the
//   render's (the text is white).
// Prints the figures and exits 1 on any failure. --diff-out writes the view with every pixel that is
// off by more than 4 painted magenta, to see where a failing comparison differs.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <string>

#include "engine/image/cpu_image.h"

namespace {

using relume::CpuImage;

int channel(const CpuImage& im, uint32_t x, uint32_t y, uint32_t c) { return im.u8(x, y, c); }

uint32_t rgb(const CpuImage& im, uint32_t x, uint32_t y) {
  return uint32_t(channel(im, x, y, 0)) << 16 | uint32_t(channel(im, x, y, 1)) << 8 | uint32_t(channel(im, x, y, 2));
}

// Near-white pixels in [0, w) x [0, h).
uint32_t bright_pixels(const CpuImage& im, uint32_t w, uint32_t h) {
  uint32_t n = 0;
  for (uint32_t y = 0; y < std::min(h, im.height); ++y)
    for (uint32_t x = 0; x < std::min(w, im.width); ++x)
      n += channel(im, x, y, 0) >= 220 && channel(im, x, y, 1) >= 220 && channel(im, x, y, 2) >= 220;
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(
        stderr,
        "usage: relume_view_check VIEW.png RENDER.png [--max-mean-diff D] [--min-match F] [--diff-out DIFF.png]\n");
    return 2;
  }
  double max_mean_diff = 2.0, min_match = 0.98;
  std::string diff_out;
  for (int i = 3; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--max-mean-diff"))
      max_mean_diff = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--min-match"))
      min_match = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--diff-out"))
      diff_out = argv[i + 1];
    else {
      std::fprintf(stderr, "relume_view_check: unknown option %s\n", argv[i]);
      return 2;
    }
  }
  try {
    CpuImage view = relume::read_png_file(argv[1]), render = relume::read_png_file(argv[2]);
    bool ok = true;
    auto fail = [&](const std::string& what) {
      std::fprintf(stderr, "FAIL: %s\n", what.c_str());
      ok = false;
    };
    if (view.type != relume::PixelType::u8 || render.type != relume::PixelType::u8 || view.channels < 3 ||
        render.channels < 3) {
      std::fprintf(stderr, "FAIL: both images must be 8-bit RGB(A)\n");
      return 1;
    }
    if (view.width != render.width || view.height != render.height) {
      std::fprintf(stderr, "FAIL: view is %ux%u, render %ux%u\n", view.width, view.height, render.width, render.height);
      return 1;
    }

    // Is there a scene at all? Otherwise matching it proves nothing.
    std::map<uint32_t, uint32_t> histogram;
    for (uint32_t y = 0; y < render.height; ++y)
      for (uint32_t x = 0; x < render.width; ++x) ++histogram[rgb(render, x, y)];
    uint32_t most = 0;
    for (auto [colour, n] : histogram) most = std::max(most, n);
    double scene_fraction = 1.0 - double(most) / (double(render.width) * render.height);
    std::printf("render: %.1f%% of pixels differ from its most common colour\n", 100.0 * scene_fraction);
    if (scene_fraction < 0.2) fail("the render is nearly one colour: no scene to compare");

    uint64_t sum = 0, matching = 0, count = 0;
    CpuImage diff = view;
    for (uint32_t y = view.height / 4; y < view.height * 3 / 4; ++y)
      for (uint32_t x = 0; x < view.width; ++x) {
        int worst = 0;
        for (uint32_t c = 0; c < 3; ++c) {
          int d = std::abs(channel(view, x, y, c) - channel(render, x, y, c));
          sum += uint64_t(d);
          worst = std::max(worst, d);
        }
        matching += worst <= 4;
        if (worst > 4) {
          std::byte* p = diff.pixel(x, y);
          p[0] = std::byte{255}, p[1] = std::byte{0}, p[2] = std::byte{255};
        }
        ++count;
      }
    if (!diff_out.empty()) relume::write_image_file(diff_out, diff);
    double mean_diff = double(sum) / double(3 * count), match = double(matching) / double(count);
    std::printf("middle rows: mean difference %.3f (max %.3f), %.2f%% of pixels within 4 (min %.2f%%)\n", mean_diff,
                max_mean_diff, 100.0 * match, 100.0 * min_match);
    if (mean_diff > max_mean_diff) fail("the view differs from the render in the middle rows");
    if (match < min_match) fail("too few pixels of the view match the render");

    // The overlay's first lines: 3 lines of scale-2 text from (8, 8).
    uint32_t view_bright = bright_pixels(view, 480, 70), render_bright = bright_pixels(render, 480, 70);
    std::printf("top-left corner: %u near-white pixels in the view, %u in the render\n", view_bright, render_bright);
    if (view_bright < render_bright + 500) fail("no overlay text in the view's top-left corner");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAIL: %s\n", e.what());
    return 1;
  }
}
