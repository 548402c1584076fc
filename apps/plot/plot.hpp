// A small 2-D line-plot renderer on Cairo (SVG and PNG): a data window with axes, ticks and
// labels, polylines, circled markers, text labels, a legend strip, a title, and zoomed insets
// that repeat the content of a sub-window in a box of the plot. Polylines are simplified in
// device space (Douglas-Peucker, a fraction of a pixel) so that files stay small.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace cuspidal {
namespace plot {

struct Rgb {
  double r = 0, g = 0, b = 0;
};

struct View {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  bool contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

using Polyline = std::vector<std::pair<double, double>>;

struct Series {
  std::string legend;  // empty: not in the legend
  Rgb color;
  double width = 1.3;  // device pixels
  bool dashed = false;
  std::vector<Polyline> lines;
};

struct Markers {
  std::string legend;
  Rgb color;
  double radius = 7;      // device pixels
  double width = 1.6;
  std::vector<std::pair<double, double>> points;
};

struct Text {
  double x = 0, y = 0;    // data coordinates (centre of the text)
  std::string text;
  double size = 14;
  Rgb color;
  bool bold = false;
  int layer = -1;         // -1: main plot only; i >= 0: inset i only
};

struct Axis {
  std::string label;
  bool pi_ticks = false;  // ticks at multiples of pi/2, labelled with pi
};

struct Inset {
  View view;                        // the zoomed data window
  double fx0 = 0.6, fy0 = 0.6, fx1 = 0.98, fy1 = 0.98;  // its box, as fractions of the plot area (y up)
  std::string caption;
};

struct Figure {
  std::string title, subtitle;
  int width = 800, height = 800;
  View view;
  Axis x, y;
  std::vector<Series> series;
  std::vector<Markers> markers;
  std::vector<Text> labels;
  std::vector<Inset> insets;
  bool equal_aspect = false;
};

// Renders to `path` as "svg" or "png". False with *error set when it cannot (no Cairo in this
// build, an unwritable path, ...).
bool render(const Figure& f, const std::string& path, const std::string& format, std::string* error);

// Whether this build has Cairo.
bool available();

// Nice tick positions covering [lo, hi] (about `target` of them).
std::vector<double> nice_ticks(double lo, double hi, int target);

}  // namespace plot
}  // namespace cuspidal
