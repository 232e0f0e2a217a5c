#include "bench/chart.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "relume/font.h"

namespace relume::bench {

namespace {

using Rgb = std::array<uint8_t, 3>;

// Tableau-like colours that stay apart on white; series beyond them reuse them.
constexpr Rgb kPalette[] = {{31, 119, 180}, {255, 127, 14},  {44, 160, 44},   {214, 39, 40},  {148, 103, 189},
                            {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207},
                            {0, 0, 128},    {128, 0, 0},     {0, 100, 0},     {255, 0, 255},  {0, 0, 0}};
constexpr Rgb kBlack{0, 0, 0}, kGrey{200, 200, 200}, kDarkGrey{110, 110, 110};

Rgb colour_of(uint32_t series) { return kPalette[series % std::size(kPalette)]; }

struct Canvas {
  CpuImage image;
  void set(int x, int y, Rgb c) {
    if (x < 0 || y < 0 || x >= int(image.width) || y >= int(image.height)) return;
    std::byte* p = image.pixel(uint32_t(x), uint32_t(y));
    for (int i = 0; i < 3; ++i) p[i] = std::byte(c[size_t(i)]);
    p[3] = std::byte(255);
  }
  void fill(int x0, int y0, int x1, int y1, Rgb c) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) set(x, y, c);
  }
  void hline(int x0, int x1, int y, Rgb c, int dash = 0) {
    for (int x = x0; x <= x1; ++x)
      if (!dash || (x / dash) % 2 == 0) set(x, y, c);
  }
  void vline(int x, int y0, int y1, Rgb c, int dash = 0) {
    for (int y = y0; y <= y1; ++y)
      if (!dash || (y / dash) % 2 == 0) set(x, y, c);
  }
  void square(int cx, int cy, int r, Rgb c) {
    fill(cx - r - 1, cy - r - 1, cx + r + 2, cy + r + 2, kBlack);  // outline: overlapping points stay apart
    fill(cx - r, cy - r, cx + r + 1, cy + r + 1, c);
  }
  void disc(int cx, int cy, int r, Rgb c) {
    for (int y = -r - 1; y <= r + 1; ++y)
      for (int x = -r - 1; x <= r + 1; ++x) {
        const int d2 = x * x + y * y;
        if (d2 <= r * r)
          set(cx + x, cy + y, c);
        else if (d2 <= (r + 1) * (r + 1))
          set(cx + x, cy + y, kBlack);  // outline: overlapping points stay apart
      }
  }
  // The overlay font's glyphs, `scale` px per font pixel; vertical text reads bottom to top from (x, y).
  void text(int x, int y, const std::string& s, int scale, Rgb c, bool vertical = false) {
    int pen = 0;
    for (unsigned char ch : s) {
      uint32_t g = ch >= gpu::kFontFirstChar && ch <= gpu::kFontLastChar ? ch : gpu::kFontReplacementChar;
      g -= gpu::kFontFirstChar;
      for (uint32_t row = 0; row < gpu::kFontGlyphHeight; ++row) {
        const uint32_t word = gpu::kFontGlyphs[g * gpu::kFontWordsPerGlyph + row / 4];
        const uint32_t bits = (word >> ((row % 4) * 8)) & 0xFF;
        for (uint32_t col = 0; col < gpu::kFontGlyphWidth; ++col) {
          if (!((bits >> (gpu::kFontGlyphWidth - 1 - col)) & 1)) continue;
          const int u = pen + int(col) * scale, v = int(row) * scale;
          if (vertical)
            fill(x + v, y - u - scale, x + v + scale, y - u, c);
          else
            fill(x + u, y + v, x + u + scale, y + v + scale, c);
        }
      }
      pen += int(gpu::kFontAdvance) * scale;
    }
  }
};

int text_width(const std::string& s, int scale) { return int(s.size() * gpu::kFontAdvance) * scale; }

// A tick step of 1, 2 or 5 times a power of ten giving about `count` ticks over [0, top].
double tick_step(double top, int count) {
  const double raw = top / count, p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

std::string tick_label(double v, double step) {
  char buf[32];
  std::snprintf(buf, sizeof buf, step >= 1.0 ? "%.0f" : step >= 0.1 ? "%.1f" : "%.2f", v);
  return buf;
}

// Ticks of the logarithmic x axis: 0, then 1-2-5 steps from 0.1 up to `top`.
std::vector<double> log_ticks(double top) {
  std::vector<double> ticks{0.0};
  for (double p = 0.1; p <= top; p *= 10.0)
    for (double m : {1.0, 2.0, 5.0})
      if (m * p <= top) ticks.push_back(m * p);
  if (ticks.size() > 9) {  // a wide range: powers of ten only
    std::vector<double> fewer{0.0};
    for (double p = 1.0; p <= top; p *= 10.0) fewer.push_back(p);
    ticks = fewer;
  }
  return ticks;
}

constexpr int kPanelW = 440, kPanelH = 320;
constexpr int kLeft = 70, kRight = 16, kTop = 34, kBottom = 52;  // plot area inside a panel
constexpr int kTitleH = 44, kLegendEntryW = 250, kLegendRowH = 26;

void draw_panel(Canvas& c, int ox, int oy, const ChartPanel& panel, const ChartDesc& chart) {
  const int x0 = ox + kLeft, x1 = ox + kPanelW - kRight, y0 = oy + kTop, y1 = oy + kPanelH - kBottom;
  double max_x = std::max(chart.x_mark, 0.0), max_y = 0.0;
  for (const ChartPoint& p : panel.points) max_x = std::max(max_x, p.x), max_y = std::max(max_y, p.y);
  const double top_x = std::max(max_x, 1.0) * 1.3, top_y = std::max(max_y, 1e-3) * 1.15;
  const double step_y = tick_step(top_y, 5);
  auto px = [&](double x) { return x0 + int(std::lround(std::log1p(x) / std::log1p(top_x) * (x1 - x0))); };
  auto py = [&](double y) { return y1 - int(std::lround((y / top_y) * (y1 - y0))); };

  c.text(ox + (kPanelW - text_width(panel.title, 2)) / 2, oy + 8, panel.title, 2, kBlack);
  for (double v : log_ticks(top_x)) {
    c.vline(px(v), y0, y1, kGrey);
    const std::string l = tick_label(v, v >= 1.0 || v == 0.0 ? 1.0 : 0.1);
    c.text(px(v) - text_width(l, 1) / 2, y1 + 6, l, 1, kBlack);
  }
  for (double v = 0.0; v <= top_y + 1e-9; v += step_y) {
    c.hline(x0, x1, py(v), kGrey);
    const std::string l = tick_label(v, step_y);
    c.text(x0 - 6 - text_width(l, 1), py(v) - 4, l, 1, kBlack);
  }
  if (chart.x_mark >= 0.0) c.vline(px(chart.x_mark), y0, y1, kDarkGrey, 4);
  c.hline(x0, x1, y1, kBlack), c.vline(x0, y0, y1, kBlack);
  c.text((x0 + x1 - text_width(chart.x_label, 1)) / 2, y1 + 22, chart.x_label, 1, kBlack);
  c.text(ox + 8, (y0 + y1 + text_width(chart.y_label, 1)) / 2, chart.y_label, 1, kBlack, true);
  for (const ChartPoint& p : panel.points) {
    if (p.series < chart.series.size() && chart.series[p.series].square)
      c.square(px(p.x), py(p.y), 4, colour_of(p.series));
    else
      c.disc(px(p.x), py(p.y), 4, colour_of(p.series));
  }
}

}  // namespace

CpuImage draw_chart(const ChartDesc& chart) {
  const int n = std::max<int>(1, int(chart.panels.size()));
  const int cols = std::min(4, n), rows = (n + cols - 1) / cols;
  const int width = std::max(cols * kPanelW, text_width(chart.title, 2) + 32);
  const int per_row = std::max(1, width / kLegendEntryW);
  const int legend_rows = (int(chart.series.size()) + per_row - 1) / per_row;
  const int height = kTitleH + rows * kPanelH + legend_rows * kLegendRowH + 16;
  Canvas c{CpuImage::make(uint32_t(width), uint32_t(height), 4, PixelType::u8)};
  c.fill(0, 0, width, height, {255, 255, 255});
  c.text((width - text_width(chart.title, 2)) / 2, 14, chart.title, 2, kBlack);
  for (int i = 0; i < int(chart.panels.size()); ++i)
    draw_panel(c, (i % cols) * kPanelW, kTitleH + (i / cols) * kPanelH, chart.panels[size_t(i)], chart);
  for (int i = 0; i < int(chart.series.size()); ++i) {
    const int x = (i % per_row) * kLegendEntryW + 16, y = kTitleH + rows * kPanelH + (i / per_row) * kLegendRowH + 8;
    if (chart.series[size_t(i)].square)
      c.square(x + 6, y + 7, 5, colour_of(uint32_t(i)));
    else
      c.disc(x + 6, y + 7, 5, colour_of(uint32_t(i)));
    c.text(x + 18, y, chart.series[size_t(i)].name, 2, kBlack);
  }
  return std::move(c.image);
}

}  // namespace relume::bench
