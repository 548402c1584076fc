// The one figure back end of the project: a small 2-D plot described as data (plot::Figure) and
// rendered to SVG (written here, text kept as text, no library needed) or PNG (Cairo, when this
// build has it). A figure is a data window with axes, ticks and labels, polylines, circled
// markers, filled boxes, labelled vertical marks, text labels, a legend strip, a title, and zoomed insets that
// repeat the content of a sub-window in a box of the plot; several figures can share one file
// as the panels of a grid. Polylines are simplified in device space (Douglas-Peucker, a fraction
// of a pixel) so that files stay small. A figure may also hold polylines that move (an SVG
// animation, SMIL; a PNG shows their first frame).
#pragma once
#include <optional>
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

// A polyline that moves through its frames (every frame with the same number of points), in
// `Figure::motion_seconds`, looping: SVG animates it (SMIL <animate>, played by browsers), PNG
// draws its first frame. A fill closes it.
struct Motion {
  std::string legend;
  Rgb color;
  double width = 1.3;
  bool dashed = false;
  std::optional<Rgb> fill;
  double fill_opacity = 1;
  std::vector<Polyline> frames;
};

struct Markers {
  std::string legend;
  Rgb color;
  double radius = 7;      // device pixels
  double width = 1.6;
  std::optional<Rgb> fill;  // none: only the ring
  std::vector<std::pair<double, double>> points;
};

// Vertical lines across the plot at given x, each with its label written upwards above the
// frame; crowded labels are pushed apart and joined to their line by a short leader.
struct VerticalMarks {
  Rgb color;
  double width = 0.8;
  bool dashed = true;
  std::vector<std::pair<double, std::string>> at;
};

// Filled rectangles in data coordinates, drawn under everything else of the plot, in order; each
// at least min_px device pixels wide and high (grown about its centre), so that a window much
// narrower than a pixel stays visible. In the legend as a filled swatch.
struct Boxes {
  std::string legend;  // empty: not in the legend
  Rgb fill;
  double min_px = 0;
  std::vector<View> at;  // each box: x0 <= x1, y0 <= y1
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
  bool integer = false;   // integer ticks only (counts)
  // When not empty: exactly these ticks (data coordinate, label), e.g. on a warped axis.
  std::vector<std::pair<double, std::string>> fixed_ticks = {};
};

struct Inset {
  View view;                        // the zoomed data window
  double fx0 = 0.6, fy0 = 0.6, fx1 = 0.98, fy1 = 0.98;  // its box, as fractions of the plot area (y up)
  std::string caption;
};

struct Figure {
  std::string title, subtitle;
  int width = 800, height = 800;
  double font = 0;    // base font size in pixels; 0: from the figure's size
  View view;
  Axis x, y;
  bool grid = false;  // light lines at the ticks
  std::vector<Boxes> boxes;     // drawn first
  std::vector<Series> series;
  std::vector<Motion> motions;  // drawn over the series
  double motion_seconds = 4;
  std::vector<Markers> markers;
  std::vector<VerticalMarks> vertical;
  std::vector<Text> labels;
  std::vector<Inset> insets;
  bool equal_aspect = false;
};

// Renders to `path` as "svg" or "png". False with *error set when it cannot (PNG without Cairo
// in this build, an unwritable path, ...).
bool render(const Figure& f, const std::string& path, const std::string& format, std::string* error);

// The figures as panels of one image, `columns` per row in reading order, under a bold title;
// every cell has the size of the largest panel.
bool render_grid(const std::vector<Figure>& panels, int columns, const std::string& title, const std::string& path,
                 const std::string& format, std::string* error);

// "svg" or "png" from the file name's extension (any case), "" for anything else.
std::string format_of(const std::string& path);

// Whether this build has Cairo (PNG output; SVG is always available).
bool available();

// Douglas-Peucker: the indices, in order, of the points of p kept at tolerance tol: the first and
// the last, and recursively the farthest point from the chord of a stretch (the first of equals)
// when it lies farther than tol.
std::vector<size_t> douglas_peucker(const Polyline& p, double tol);

// The one tick rule: 1, 2, 2.5 or 5 times a power of ten (integer: 1, 2 or 5 times, at least
// 1), about `target` ticks covering [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target, bool integer = false);

}  // namespace plot
}  // namespace cuspidal
