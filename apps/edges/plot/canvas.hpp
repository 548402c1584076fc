// The drawing surface under plot::render: a few device-space primitives (pixels, y down) with
// two implementations, an SVG writer (svg_canvas.cpp) and Cairo's PNG (cairo_canvas.cpp), so
// that the layout code (render.cpp) is written once for both formats.
#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "apps/edges/plot/plot.hpp"

namespace cuspidal {
namespace plot {

struct Stroke {
  Rgb color;
  double width = 1;
  bool dashed = false;  // 5 on, 4 off (pixels)
};

struct Font {
  double size = 12;
  bool bold = false;
};

class Canvas {
 public:
  virtual ~Canvas() = default;
  virtual void polyline(const std::vector<std::pair<double, double>>& points, const Stroke& s) = 0;
  // fill and stroke are optional (nullptr: not drawn).
  virtual void circle(double x, double y, double r, const Rgb* fill, const Stroke* stroke) = 0;
  virtual void rect(double x, double y, double w, double h, const Rgb* fill, const Stroke* stroke) = 0;
  // A polyline through `frames` in turn (every frame the same number of points), looping over
  // `seconds`; a fill (with its opacity) closes it. A still picture draws the first frame.
  virtual void moving_polyline(const std::vector<std::vector<std::pair<double, double>>>& frames, const Stroke& s,
                               const Rgb* fill, double fill_opacity, double seconds) = 0;
  // (ax, ay) is the anchor's place in the text's box: 0 left/top, 0.5 centre, 1 right/bottom.
  // upright = false: written upwards (rotated a quarter turn counter-clockwise about the anchor).
  virtual void text(double x, double y, const std::string& s, const Font& f, const Rgb& c, double ax, double ay,
                    bool upright = true) = 0;
  virtual double text_width(const std::string& s, const Font& f) = 0;
  // Nested scopes: drawing clipped to a rectangle, or moved by (dx, dy).
  virtual void push_clip(double x, double y, double w, double h) = 0;
  virtual void push_offset(double dx, double dy) = 0;
  virtual void pop() = 0;
  // The finished picture's bytes (SVG text or PNG); false with *error when it cannot be made.
  virtual bool encode(std::string* bytes, std::string* error) = 0;
};

std::unique_ptr<Canvas> svg_canvas(int width, int height);
// nullptr when this build has no Cairo.
std::unique_ptr<Canvas> png_canvas(int width, int height);

// A line from (x0, y0) to (x1, y1).
inline void segment(Canvas& c, double x0, double y0, double x1, double y1, const Stroke& s) {
  c.polyline({{x0, y0}, {x1, y1}}, s);
}

}  // namespace plot
}  // namespace cuspidal
