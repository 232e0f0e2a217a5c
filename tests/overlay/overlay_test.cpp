// The text overlay: font data checked against drawings, then GPU renderings compared pixel by pixel
// with a CPU rendering of the same font (relume/font.h) and exact lit-pixel counts.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/gpu/error.h"
#include "engine/gpu/target.h"
#include "engine/overlay/text_overlay.h"
#include "gpu_fixture.h"
#include "relume/font.h"
#include "relume/push/text_overlay.h"

namespace relume::test {
namespace {

using overlay::TextLine;
using Rgba = std::array<uint8_t, 4>;

// Bit `col` (0 = left) of row `row` of the glyph for character c, straight from the shared data.
bool glyph_bit(char c, uint32_t row, uint32_t col) {
  uint32_t word = gpu::kFontGlyphs[(uint8_t(c) - gpu::kFontFirstChar) * gpu::kFontWordsPerGlyph + row / 4];
  return ((word >> (8 * (row % 4))) >> (4 - col)) & 1u;
}

int glyph_pixels(char c) {
  int n = 0;
  for (uint32_t row = 0; row < gpu::kFontGlyphHeight; ++row)
    for (uint32_t col = 0; col < gpu::kFontGlyphWidth; ++col) n += glyph_bit(c, row, col);
  return n;
}

std::vector<std::string> drawing(char c) {
  std::vector<std::string> rows;
  for (uint32_t row = 0; row < gpu::kFontGlyphHeight; ++row) {
    std::string r;
    for (uint32_t col = 0; col < gpu::kFontGlyphWidth; ++col) r += glyph_bit(c, row, col) ? '#' : '.';
    rows.push_back(r);
  }
  return rows;
}

TEST(FontData, DigitsAndReplacementMatchTheirDrawings) {
  EXPECT_EQ(drawing('1'),
            (std::vector<std::string>{"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###.", "....."}));
  EXPECT_EQ(drawing('8'),
            (std::vector<std::string>{".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###.", "....."}));
  EXPECT_EQ(drawing('?'),
            (std::vector<std::string>{".###.", "#...#", "....#", "...#.", "..#..", ".....", "..#..", "....."}));
  EXPECT_EQ(drawing('g')[7], ".###.") << "descender row";
  EXPECT_EQ(glyph_pixels('1'), 10);
  EXPECT_EQ(glyph_pixels('8'), 17);
}

TEST(FontData, EveryGlyphFitsItsCellAndIsDistinct) {
  std::set<std::array<uint32_t, 2>> seen;
  for (uint32_t c = gpu::kFontFirstChar; c <= gpu::kFontLastChar; ++c) {
    SCOPED_TRACE(std::string("char '") + char(c) + "'");
    const uint32_t* g = &gpu::kFontGlyphs[(c - gpu::kFontFirstChar) * gpu::kFontWordsPerGlyph];
    EXPECT_EQ((g[0] | g[1]) & 0xE0E0E0E0u, 0u) << "bits beyond the 5 columns";
    EXPECT_EQ(g[0] == 0 && g[1] == 0, c == ' ') << "only the space is blank";
    EXPECT_TRUE(seen.insert({g[0], g[1]}).second) << "same bits as an earlier glyph";
  }
  EXPECT_EQ(gpu::kFontLastChar - gpu::kFontFirstChar + 1, gpu::kFontGlyphCount);
}

TEST(Printable, UnprintableBytesAndUtf8SequencesBecomeOneQuestionMark) {
  EXPECT_EQ(overlay::printable("0123456789 ms"), "0123456789 ms");
  EXPECT_EQ(overlay::printable(std::string("a\x01\tb\n\x7f", 6)), "a??b??");
  EXPECT_EQ(overlay::printable("16.7 \xC2\xB5s"), "16.7 ?s");  // U+00B5 micro sign, 2 bytes
  EXPECT_EQ(overlay::printable("\xE2\x86\x92x"), "?x");        // U+2192 arrow, 3 bytes
  EXPECT_EQ(overlay::printable("a\x80"
                               "b"),
            "a?b");  // a stray continuation byte
  EXPECT_EQ(overlay::printable(std::string("\0", 1)), "?");
}

TEST(LineMetrics, BoxIsAMarginRoundSixPixelCells) {
  EXPECT_EQ(overlay::line_width("ab", 1), 13u);
  EXPECT_EQ(overlay::line_width("ab", 2), 26u);
  EXPECT_EQ(overlay::line_width("\xC2\xB5", 3), 21u);  // one '?'
  EXPECT_EQ(overlay::line_height(1), 10u);
  EXPECT_EQ(overlay::line_height(3), 30u);
}

// What the overlay should draw into a UNORM target: the box blended as black at kTextBackgroundAlpha,
// then each lit font pixel as a scale x scale square of the line's colour (opaque colours only).
struct Canvas {
  uint32_t width, height;
  std::vector<Rgba> pixels;
  Canvas(uint32_t w, uint32_t h, Rgba clear) : width(w), height(h), pixels(size_t(w) * h, clear) {}
  Rgba& at(int64_t x, int64_t y) { return pixels[size_t(y) * width + size_t(x)]; }
  bool inside(int64_t x, int64_t y) const { return x >= 0 && y >= 0 && x < width && y < height; }
};

uint8_t to_byte(float v) { return uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }

Canvas reference(uint32_t width, uint32_t height, Rgba clear, const std::vector<TextLine>& lines) {
  Canvas canvas(width, height, clear);
  const float a = gpu::kTextBackgroundAlpha;
  for (const TextLine& line : lines) {
    std::string text = overlay::printable(line.text);
    const int64_t s = line.scale;
    if (line.background && !text.empty())
      for (int64_t y = line.y; y < line.y + overlay::line_height(line.scale); ++y)
        for (int64_t x = line.x; x < line.x + overlay::line_width(text, line.scale); ++x) {
          if (!canvas.inside(x, y)) continue;
          Rgba& p = canvas.at(x, y);
          for (int c = 0; c < 3; ++c) p[size_t(c)] = to_byte(p[size_t(c)] / 255.0f * (1 - a));
          p[3] = to_byte(a + p[3] / 255.0f * (1 - a));
        }
    Rgba color{to_byte(line.color[0]), to_byte(line.color[1]), to_byte(line.color[2]), to_byte(line.color[3])};
    for (size_t i = 0; i < text.size(); ++i)
      for (uint32_t row = 0; row < gpu::kFontGlyphHeight; ++row)
        for (uint32_t col = 0; col < gpu::kFontGlyphWidth; ++col) {
          if (!glyph_bit(text[i], row, col)) continue;
          int64_t x0 = line.x + s * int64_t(1 + i * gpu::kFontAdvance + col), y0 = line.y + s * (1 + row);
          for (int64_t y = y0; y < y0 + s; ++y)
            for (int64_t x = x0; x < x0 + s; ++x)
              if (canvas.inside(x, y)) canvas.at(x, y) = color;
        }
  }
  return canvas;
}

Rgba at(const CpuImage& image, uint32_t x, uint32_t y) {
  const std::byte* p = image.pixel(x, y);
  return {uint8_t(p[0]), uint8_t(p[1]), uint8_t(p[2]), uint8_t(p[3])};
}

// Pixels off by more than `tolerance` in a channel (blending may round either way), the first few reported.
int count_mismatches(const CpuImage& image, Canvas& expected, int tolerance = 1) {
  EXPECT_EQ(image.width, expected.width);
  EXPECT_EQ(image.height, expected.height);
  int mismatches = 0;
  for (uint32_t y = 0; y < image.height; ++y)
    for (uint32_t x = 0; x < image.width; ++x) {
      Rgba got = at(image, x, y), want = expected.at(x, y);
      bool same = true;
      for (size_t c = 0; c < 4; ++c) same = same && std::abs(int(got[c]) - int(want[c])) <= tolerance;
      if (!same && ++mismatches <= 5)
        ADD_FAILURE() << "pixel (" << x << ", " << y << "): got " << int(got[0]) << "," << int(got[1]) << ","
                      << int(got[2]) << "," << int(got[3]) << " expected " << int(want[0]) << "," << int(want[1]) << ","
                      << int(want[2]) << "," << int(want[3]);
    }
  return mismatches;
}

int count_pixels(const CpuImage& image, const std::function<bool(uint32_t, uint32_t, Rgba)>& pred) {
  int n = 0;
  for (uint32_t y = 0; y < image.height; ++y)
    for (uint32_t x = 0; x < image.width; ++x) n += pred(x, y, at(image, x, y));
  return n;
}

constexpr Rgba kClear{200, 120, 40, 255};
constexpr Rgba kWhite{255, 255, 255, 255};

class OverlayTest : public GpuTest {
 protected:
  CpuImage render(uint32_t width, uint32_t height, const std::vector<TextLine>& lines, Rgba clear = kClear,
                  VkFormat format = VK_FORMAT_R8G8B8A8_UNORM) {
    overlay::TextOverlay text(device(), format);
    gpu::OffscreenTarget target(device(), {.width = width, .height = height, .color_format = format});
    gpu::ClearValue clear_value{{clear[0] / 255.0f, clear[1] / 255.0f, clear[2] / 255.0f, clear[3] / 255.0f}};
    target.render([&](VkCommandBuffer cmd, const gpu::FrameTarget& frame) {
      gpu::begin_rendering(cmd, frame, clear_value);
      text.draw(cmd, frame, lines);
      gpu::end_rendering(cmd);
    });
    return target.read_color();
  }
};

TEST_F(OverlayTest, TextPixelsAppearOnlyInsideTheGlyphBox) {
  const TextLine line{.text = "0123456789 ms", .x = 10, .y = 5, .scale = 2, .background = false};
  CpuImage image = render(200, 40, {line});
  // Glyphs start one font pixel inside the line box and span 13 cells of 6, 8 rows tall.
  const uint32_t x0 = 12, x1 = x0 + 2 * (12 * 6 + 5), y0 = 7, y1 = y0 + 2 * 8;
  int outside = count_pixels(
      image, [&](uint32_t x, uint32_t y, Rgba p) { return p != kClear && !(x >= x0 && x < x1 && y >= y0 && y < y1); });
  EXPECT_EQ(outside, 0);
  int lit = count_pixels(image, [](uint32_t, uint32_t, Rgba p) { return p == kWhite; });
  int expected_lit = 0;
  for (char c : line.text) expected_lit += 4 * glyph_pixels(c);
  EXPECT_EQ(lit, expected_lit);
  EXPECT_GT(lit, 0);
  Canvas expected = reference(200, 40, kClear, {line});
  EXPECT_EQ(count_mismatches(image, expected, 0), 0);
}

TEST_F(OverlayTest, DigitLitPixelCountsScaleWithTheSquareOfScale) {
  for (char digit : {'1', '8'}) {
    SCOPED_TRACE(std::string("digit ") + digit);
    const int expected = digit == '1' ? 10 : 17;  // the drawings in FontData
    for (uint32_t scale : {1u, 2u}) {
      CpuImage image =
          render(32, 32, {{.text = std::string(1, digit), .x = 3, .y = 4, .scale = scale, .background = false}});
      int lit = count_pixels(image, [](uint32_t, uint32_t, Rgba p) { return p == kWhite; });
      int other = count_pixels(image, [](uint32_t, uint32_t, Rgba p) { return p != kWhite && p != kClear; });
      EXPECT_EQ(lit, expected * int(scale * scale)) << "scale " << scale;
      EXPECT_EQ(other, 0) << "scale " << scale;
    }
  }
}

TEST_F(OverlayTest, BackgroundBoxDarkensTheClearColourByItsAlpha) {
  const TextLine line{.text = "0123456789 ms", .x = 6, .y = 3, .scale = 2, .color = {1, 1, 0, 1}};
  CpuImage image = render(200, 40, {line});
  const uint32_t w = overlay::line_width(line.text, 2), h = overlay::line_height(2);
  ASSERT_EQ(w, 2u * (1 + 13 * 6));
  ASSERT_EQ(h, 20u);
  const float keep = 1.0f - gpu::kTextBackgroundAlpha;  // 0.375
  const Rgba dark{to_byte(200 / 255.0f * keep), to_byte(120 / 255.0f * keep), to_byte(40 / 255.0f * keep), 255};
  ASSERT_EQ(dark, (Rgba{75, 45, 15, 255}));
  const Rgba yellow{255, 255, 0, 255};
  int box = 0, text = 0, wrong = 0;
  for (uint32_t y = 0; y < image.height; ++y)
    for (uint32_t x = 0; x < image.width; ++x) {
      Rgba p = at(image, x, y);
      bool in_box = x >= 6 && x < 6 + w && y >= 3 && y < 3 + h;
      if (!in_box) {
        wrong += p != kClear;
      } else if (p == yellow) {
        ++text;
      } else {
        bool near = true;
        for (size_t c = 0; c < 4; ++c) near = near && std::abs(int(p[c]) - int(dark[c])) <= 1;
        near ? ++box : ++wrong;
      }
    }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(box + text, int(w * h));
  EXPECT_GT(text, 0);
  Canvas expected = reference(200, 40, kClear, {line});
  EXPECT_EQ(count_mismatches(image, expected), 0);
}

TEST_F(OverlayTest, LongLineIsSplitAcrossDrawsAndDrawnCompletely) {
  // 250 characters: three runs of at most kTextMaxCharsPerDraw, every printable character several times.
  std::string text;
  for (int i = 0; i < 250; ++i) text += char(gpu::kFontFirstChar + uint32_t(i * 7) % gpu::kFontGlyphCount);
  ASSERT_GT(text.size(), 2 * gpu::kTextMaxCharsPerDraw);
  const TextLine line{.text = text, .x = 2, .y = 2, .scale = 1};
  const uint32_t width = overlay::line_width(text, 1) + 4;
  CpuImage image = render(width, 14, {line});
  Canvas expected = reference(width, 14, kClear, {line});
  EXPECT_EQ(count_mismatches(image, expected), 0);
  // The box's top margin row is one even shade across all runs: no gap or double darkening at a seam.
  std::set<Rgba> margin;
  for (uint32_t x = 2; x < width - 2; ++x) margin.insert(at(image, x, 2));
  EXPECT_EQ(margin.size(), 1u);
  // The last character is lit where it belongs.
  int last_lit = 0;
  const uint32_t last_x = 2 + 1 + 249 * 6;
  for (uint32_t y = 3; y < 11; ++y)
    for (uint32_t x = last_x; x < last_x + 5; ++x) last_lit += at(image, x, y) == kWhite;
  EXPECT_EQ(last_lit, glyph_pixels(text.back()));
  EXPECT_GT(last_lit, 0);
}

TEST_F(OverlayTest, UnprintableCharactersRenderAsQuestionMarks) {
  // Same x, different rows: the "\x01" and "?" lines must look the same, and so must the micro sign.
  std::vector<TextLine> lines = {{.text = "a\x01"
                                          "b",
                                  .x = 0,
                                  .y = 0,
                                  .scale = 2},
                                 {.text = "a?b", .x = 0, .y = 20, .scale = 2},
                                 {.text = "a\xC2\xB5"
                                          "b",
                                  .x = 0,
                                  .y = 40,
                                  .scale = 2}};
  CpuImage image = render(48, 60, lines);
  int differ = 0;
  for (uint32_t y = 0; y < 20; ++y)
    for (uint32_t x = 0; x < image.width; ++x) {
      differ += at(image, x, y) != at(image, x, y + 20);
      differ += at(image, x, y + 40) != at(image, x, y + 20);
    }
  EXPECT_EQ(differ, 0);
  int question_lit = 0;
  for (uint32_t y = 22; y < 38; ++y)
    for (uint32_t x = 14; x < 24; ++x) question_lit += at(image, x, y) == kWhite;
  EXPECT_EQ(question_lit, 4 * glyph_pixels('?'));
}

TEST_F(OverlayTest, SeveralLinesColoursAndClippingMatchTheReference) {
  std::vector<TextLine> lines = {
      {.text = "frame 16.7 ms", .x = 4, .y = 4, .scale = 1, .color = {0, 1, 0, 1}},
      {.text = "lights: 128", .x = 4, .y = 4 + int(overlay::line_height(1)), .scale = 1},
      {.text = "[H] help  [Q] quit", .x = -7, .y = 30, .scale = 2, .color = {1, 0, 1, 1}},  // clipped left
      {.text = "bottom right", .x = 60, .y = 52, .scale = 3, .background = false},          // clipped right, bottom
      {.text = "", .x = 0, .y = 0},                                                         // nothing at all
  };
  CpuImage image = render(100, 64, lines);
  Canvas expected = reference(100, 64, kClear, lines);
  EXPECT_EQ(count_mismatches(image, expected), 0);
}

// The colour is sRGB-encoded: an _SRGB target must store the same bytes as a UNORM one.
TEST_F(OverlayTest, SrgbTargetStoresTheSameTextBytesAsUnorm) {
  const TextLine line{.text = "8", .x = 0, .y = 0, .scale = 2, .color = {0.5f, 0.25f, 0.75f, 1}, .background = false};
  const Rgba black{0, 0, 0, 255}, want{128, 64, 191, 255};
  for (VkFormat format : {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R8G8B8A8_SRGB}) {
    SCOPED_TRACE(format == VK_FORMAT_R8G8B8A8_SRGB ? "srgb" : "unorm");
    CpuImage image = render(16, 20, {line}, black, format);
    int text = 0, wrong = 0;
    for (uint32_t y = 0; y < image.height; ++y)
      for (uint32_t x = 0; x < image.width; ++x) {
        Rgba p = at(image, x, y);
        if (p == black) continue;
        bool near = true;
        for (size_t c = 0; c < 4; ++c) near = near && std::abs(int(p[c]) - int(want[c])) <= 1;
        near ? ++text : ++wrong;
      }
    EXPECT_EQ(text, 4 * glyph_pixels('8'));
    EXPECT_EQ(wrong, 0);
  }
}

TEST_F(OverlayTest, WrongTargetFormatAndZeroScaleAreRefusedBeforeRecording) {
  overlay::TextOverlay text(device(), VK_FORMAT_R8G8B8A8_UNORM);
  gpu::FrameTarget srgb{.color_format = VK_FORMAT_B8G8R8A8_SRGB, .extent = {8, 8}};
  std::vector<TextLine> one = {{.text = "x"}};
  EXPECT_THROW(text.draw(VK_NULL_HANDLE, srgb, one), gpu::VulkanError);
  gpu::FrameTarget unorm{.color_format = VK_FORMAT_R8G8B8A8_UNORM, .extent = {8, 8}};
  std::vector<TextLine> zero = {{.text = "x", .scale = 0}};
  EXPECT_THROW(text.draw(VK_NULL_HANDLE, unorm, zero), std::invalid_argument);
}

}  // namespace
}  // namespace relume::test
