// A scatter chart drawn on the CPU into an RGBA image (relume-bench's chart.png): one panel per
// configuration, one coloured point per series, labelled axes, a legend. Text uses the overlay's bitmap
// font (shaders/glsl/relume/font.h), so no font library is needed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/image/cpu_image.h"

namespace relume::bench {

struct ChartPoint {
  double x = 0.0, y = 0.0;
  uint32_t series = 0;  // index into ChartDesc::series (its colour and legend entry)
};

struct ChartPanel {
  std::string title;
  std::vector<ChartPoint> points;
};

struct ChartSeries {
  std::string name;
  bool square = false;  // marker: square, else a disc (e.g. one shape per family of paths)
};

// The x axis is logarithmic in 1 + x (0 stays at the origin), so errors of 0.5 and of 200 both show; y is
// linear from 0.
struct ChartDesc {
  std::string title;
  std::string x_label, y_label;
  double x_mark = -1.0;  // a dashed vertical line at this x (e.g. the error target); < 0: none
  std::vector<ChartSeries> series;
  std::vector<ChartPanel> panels;
};

CpuImage draw_chart(const ChartDesc& chart);

}  // namespace relume::bench
