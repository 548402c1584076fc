// plot::render and plot::render_grid: the layout of a Figure (title, legend, frame, axes,
// content, insets) drawn once on a Canvas, whatever the output format.
#include <algorithm>
#include <cctype>
#include <cmath>

#include "algebra/stop.hpp"
#include "apps/edges/files/files.hpp"
#include "apps/edges/plot/canvas.hpp"
#include "apps/edges/plot/plot.hpp"
#include "apps/edges/plot/ticks.hpp"

namespace cuspidal {
namespace plot {
namespace {

const Rgb kBlack{0, 0, 0}, kWhite{1, 1, 1}, kFrameGrey{0.35, 0.35, 0.35}, kSubtitle{0.25, 0.25, 0.25},
    kGridLine{0.88, 0.88, 0.88};

struct Frame {
  double px0, py0, pw, ph;  // device rectangle (top-left, size)
  View v;
  double X(double x) const { return px0 + (x - v.x0) / (v.x1 - v.x0) * pw; }
  double Y(double y) const { return py0 + ph - (y - v.y0) / (v.y1 - v.y0) * ph; }
};

// Douglas-Peucker in device space.
std::vector<std::pair<double, double>> simplify(const std::vector<std::pair<double, double>>& p, double tol) {
  std::vector<std::pair<double, double>> out;
  for (size_t i : douglas_peucker(p, tol)) out.push_back(p[i]);
  return out;
}

// Only the runs of segments that meet the (slightly enlarged) frame are drawn: the others
// would be clipped anyway, and long curves far outside a zoom would only bloat the file.
void draw_polyline(Canvas& c, const Polyline& line, const Frame& fr, const Stroke& s) {
  const double mx = fr.pw * 0.05, my = fr.ph * 0.05;
  const double fx0 = fr.px0 - mx, fx1 = fr.px0 + fr.pw + mx, fy0 = fr.py0 - my, fy1 = fr.py0 + fr.ph + my;
  std::vector<std::pair<double, double>> dev;
  auto flush = [&] {
    if (dev.size() >= 2) c.polyline(simplify(dev, 0.12), s);
    dev.clear();
  };
  double pX = 0, pY = 0;
  for (size_t i = 0; i < line.size(); ++i) {
    const double X = fr.X(line[i].first), Y = fr.Y(line[i].second);
    if (i > 0) {
      const bool meets = std::max(X, pX) >= fx0 && std::min(X, pX) <= fx1 && std::max(Y, pY) >= fy0 && std::min(Y, pY) <= fy1;
      if (meets) {
        if (dev.empty()) dev.push_back({pX, pY});
        dev.push_back({X, Y});
      } else {
        flush();
      }
    }
    pX = X;
    pY = Y;
  }
  flush();
}

// Each box in device space, grown to min_px about its centre and cut to the (slightly enlarged)
// frame, so that a box reaching far outside it stays a small rectangle in the file.
void draw_boxes(Canvas& c, const Boxes& b, const Frame& fr) {
  const double m = 2;
  for (const View& v : b.at) {
    double X0 = fr.X(v.x0), X1 = fr.X(v.x1), Y0 = fr.Y(v.y1), Y1 = fr.Y(v.y0);
    if (X1 - X0 < b.min_px) {
      const double cx = (X0 + X1) / 2;
      X0 = cx - b.min_px / 2;
      X1 = cx + b.min_px / 2;
    }
    if (Y1 - Y0 < b.min_px) {
      const double cy = (Y0 + Y1) / 2;
      Y0 = cy - b.min_px / 2;
      Y1 = cy + b.min_px / 2;
    }
    X0 = std::max(X0, fr.px0 - m);
    X1 = std::min(X1, fr.px0 + fr.pw + m);
    Y0 = std::max(Y0, fr.py0 - m);
    Y1 = std::min(Y1, fr.py0 + fr.ph + m);
    if (X1 <= X0 || Y1 <= Y0) continue;
    c.rect(X0, Y0, X1 - X0, Y1 - Y0, &b.fill, nullptr);
  }
}

void draw_marker(Canvas& c, double x, double y, double r, const Markers& m) {
  const Stroke ring{m.color, m.width};
  c.circle(x, y, r, m.fill ? &*m.fill : nullptr, &ring);
}

// Series, markers and the text labels of `layer`, clipped to the frame.
void draw_content(Canvas& c, const Figure& f, const Frame& fr, int layer) {
  c.push_clip(fr.px0, fr.py0, fr.pw, fr.ph);
  for (const auto& b : f.boxes) draw_boxes(c, b, fr);
  if (layer < 0)
    for (const auto& vm : f.vertical)
      for (const auto& [x, label] : vm.at) segment(c, fr.X(x), fr.py0, fr.X(x), fr.py0 + fr.ph, {vm.color, vm.width, vm.dashed});
  for (const auto& s : f.series)
    for (const auto& line : s.lines) draw_polyline(c, line, fr, {s.color, s.width, s.dashed});
  for (const auto& m : f.motions) {
    // every frame whole (the frames must keep their number of points), in device space
    std::vector<std::vector<std::pair<double, double>>> dev;
    for (const auto& frame : m.frames) {
      dev.emplace_back();
      for (const auto& [x, y] : frame) dev.back().push_back({fr.X(x), fr.Y(y)});
    }
    c.moving_polyline(dev, {m.color, m.width, m.dashed}, m.fill ? &*m.fill : nullptr, m.fill_opacity, f.motion_seconds);
  }
  for (const auto& m : f.markers)
    for (const auto& p : m.points) draw_marker(c, fr.X(p.first), fr.Y(p.second), m.radius, m);
  for (const auto& t : f.labels) {
    if (t.layer != layer || !fr.v.contains(t.x, t.y)) continue;
    c.text(fr.X(t.x), fr.Y(t.y), t.text, {t.size * (layer < 0 ? 1 : 0.85), t.bold}, t.color, 0.5, 0.5);
  }
  c.pop();
}

void draw_grid_lines(Canvas& c, const Figure& f, const Frame& fr, int target) {
  const Stroke s{kGridLine, 1};
  for (const auto& t : axis_ticks(f.x, fr.v.x0, fr.v.x1, target)) segment(c, fr.X(t.v), fr.py0, fr.X(t.v), fr.py0 + fr.ph, s);
  for (const auto& t : axis_ticks(f.y, fr.v.y0, fr.v.y1, target)) segment(c, fr.px0, fr.Y(t.v), fr.px0 + fr.pw, fr.Y(t.v), s);
}

// The frame, ticks on all four sides, tick labels (left and bottom) and the axis labels.
void draw_axes(Canvas& c, const Axis& ax, const Axis& ay, const Frame& fr, double font, int target, bool labels) {
  const Stroke s{kBlack, 1};
  c.rect(fr.px0, fr.py0, fr.pw, fr.ph, nullptr, &s);
  const double tl = font * 0.4, bottom = fr.py0 + fr.ph, right = fr.px0 + fr.pw;
  for (const auto& t : axis_ticks(ax, fr.v.x0, fr.v.x1, target)) {
    const double X = fr.X(t.v);
    segment(c, X, bottom, X, bottom - tl, s);
    segment(c, X, fr.py0, X, fr.py0 + tl, s);
    c.text(X, bottom + 0.35 * font, t.label, {font}, kBlack, 0.5, 0);
  }
  for (const auto& t : axis_ticks(ay, fr.v.y0, fr.v.y1, target)) {
    const double Y = fr.Y(t.v);
    segment(c, fr.px0, Y, fr.px0 + tl, Y, s);
    segment(c, right, Y, right - tl, Y, s);
    c.text(fr.px0 - 0.35 * font, Y, t.label, {font}, kBlack, 1, 0.5);
  }
  if (!labels) return;
  c.text(fr.px0 + fr.pw / 2, bottom + 1.9 * font, ax.label, {font * 1.15}, kBlack, 0.5, 0);
  c.text(fr.px0 - 3.3 * font, fr.py0 + fr.ph / 2, ay.label, {font * 1.15}, kBlack, 0.5, 0.5, false);
}

// Space above the frame for the labels of the vertical marks.
double vertical_labels_height(Canvas& c, const Figure& f, double font) {
  double h = 0;
  for (const auto& vm : f.vertical)
    for (const auto& [x, label] : vm.at) h = std::max(h, c.text_width(label, {font * 0.85}) + 1.1 * font);
  return h;
}

// Labels above the frame, at least `gap` apart, the marks of every VerticalMarks laid out as one
// crowd (each label in its own set's colour); a crowd pushed off the right edge moves left.
void draw_vertical_labels(Canvas& c, const Figure& f, const Frame& fr, double font, double width) {
  const double gap = 1.1 * font, top = fr.py0;
  struct Mark {
    double x;
    const std::string* label;
    const Rgb* color;
  };
  std::vector<Mark> at;
  for (const auto& vm : f.vertical)
    for (const auto& [x, label] : vm.at) at.push_back({x, &label, &vm.color});
  std::stable_sort(at.begin(), at.end(), [](const Mark& a, const Mark& b) {
    return a.x < b.x || (a.x == b.x && *a.label < *b.label);
  });
  std::vector<double> xs, xl;
  for (const auto& m : at) xs.push_back(fr.X(m.x));
  xl = xs;
  for (size_t i = 1; i < xl.size(); ++i) xl[i] = std::max(xl[i], xl[i - 1] + gap);
  if (!xl.empty() && xl.back() > width - 0.7 * font) {
    xl.back() = width - 0.7 * font;
    for (size_t i = xl.size() - 1; i-- > 0;) xl[i] = std::min(xl[i], xl[i + 1] - gap);
  }
  for (size_t i = 0; i < at.size(); ++i) {
    segment(c, xs[i], top, xl[i], top - 0.8 * font, {*at[i].color, 0.6});
    c.text(xl[i], top - 1.1 * font, *at[i].label, {font * 0.85}, *at[i].color, 0, 0.5, false);
  }
}

// The legend strip (series and markers with a legend), centred, wrapped into rows that fit the
// width; returns the y below it.
double draw_legend(Canvas& c, const Figure& f, double y, double font) {
  struct Entry {
    const std::string* text;
    const Series* s;
    const Markers* m;
    const Motion* mo;
    double w;
    const Boxes* b = nullptr;
  };
  const double sw = 2.2 * font, gap = 1.4 * font;
  const Font tf{font * 0.95};
  std::vector<Entry> entries;
  for (const auto& b : f.boxes)
    if (!b.legend.empty())
      entries.push_back({&b.legend, nullptr, nullptr, nullptr, sw + 0.4 * font + c.text_width(b.legend, tf), &b});
  for (const auto& s : f.series)
    if (!s.legend.empty()) entries.push_back({&s.legend, &s, nullptr, nullptr, sw + 0.4 * font + c.text_width(s.legend, tf)});
  for (const auto& m : f.motions)
    if (!m.legend.empty()) entries.push_back({&m.legend, nullptr, nullptr, &m, sw + 0.4 * font + c.text_width(m.legend, tf)});
  for (const auto& m : f.markers)
    if (!m.legend.empty()) entries.push_back({&m.legend, nullptr, &m, nullptr, sw + 0.4 * font + c.text_width(m.legend, tf)});
  size_t first = 0;
  while (first < entries.size()) {
    size_t last = first + 1;
    double total = entries[first].w;
    while (last < entries.size() && total + gap + entries[last].w <= f.width - 2 * font) total += gap + entries[last++].w;
    double x = std::max(font, (f.width - total) / 2);
    const double cy = y + 0.6 * font;
    for (size_t i = first; i < last; ++i) {
      const Entry& e = entries[i];
      if (e.b) {
        const Stroke edge{kFrameGrey, 0.6};
        c.rect(x, cy - 0.45 * font, sw, 0.9 * font, &e.b->fill, &edge);
      } else if (e.s) segment(c, x, cy, x + sw, cy, {e.s->color, e.s->width + 0.5, e.s->dashed});
      else if (e.mo) segment(c, x, cy, x + sw, cy, {e.mo->color, e.mo->width + 0.5, e.mo->dashed});
      else draw_marker(c, x + sw / 2, cy, std::min(e.m->radius, 0.55 * font), *e.m);
      c.text(x + sw + 0.4 * font, cy, *e.text, tf, kBlack, 0, 0.5);
      x += e.w + gap;
    }
    y += font * 1.8;
    first = last;
  }
  return y;
}

void draw_inset(Canvas& c, const Figure& f, const Frame& fr, size_t i, double font) {
  const Inset& in = f.insets[i];
  // The zoom window in the main plot, and guide lines from it to the inset box.
  const Stroke window{kFrameGrey, 0.9}, guide{kFrameGrey, 0.9, true};
  const double wx0 = fr.X(in.view.x0), wx1 = fr.X(in.view.x1), wy0 = fr.Y(in.view.y1), wy1 = fr.Y(in.view.y0);
  c.rect(wx0, wy0, wx1 - wx0, wy1 - wy0, nullptr, &window);
  Frame ib{fr.px0 + in.fx0 * fr.pw, fr.py0 + (1 - in.fy1) * fr.ph, (in.fx1 - in.fx0) * fr.pw, (in.fy1 - in.fy0) * fr.ph,
           in.view};
  segment(c, wx0, wy0, ib.px0, ib.py0, guide);
  segment(c, wx1, wy1, ib.px0 + ib.pw, ib.py0 + ib.ph, guide);
  // The box, with a margin for its tick labels.
  const double ifont = font * 0.72;
  const Stroke border{kFrameGrey, 0.8};
  c.rect(ib.px0 - 3.6 * ifont, ib.py0 - 1.6 * ifont, ib.pw + 3.9 * ifont, ib.ph + 3.4 * ifont, &kWhite, &border);
  draw_content(c, f, ib, int(i));
  draw_axes(c, Axis{"", f.x.pi_ticks, f.x.integer}, Axis{"", f.y.pi_ticks, f.y.integer}, ib, ifont, 3, false);
  if (!in.caption.empty()) c.text(ib.px0 + 0.4 * ifont, ib.py0 + 0.4 * ifont, in.caption, {ifont}, kBlack, 0, 0);
}

// The plot area left by the title, legend and margins, shrunk to equal scales when asked.
Frame plot_frame(const Figure& f, double top, double font) {
  const double left = 5.2 * font, right = 1.5 * font, bottom = 3.6 * font;
  Frame fr{left, top, f.width - left - right, f.height - top - bottom, f.view};
  if (f.equal_aspect) {
    const double sx = fr.pw / (f.view.x1 - f.view.x0), sy = fr.ph / (f.view.y1 - f.view.y0);
    if (sx > sy) {
      const double w = fr.pw * sy / sx;
      fr.px0 += (fr.pw - w) / 2;
      fr.pw = w;
    } else {
      const double h = fr.ph * sx / sy;
      fr.py0 += (fr.ph - h) / 2;
      fr.ph = h;
    }
  }
  return fr;
}

void draw_figure(Canvas& c, const Figure& f) {
  const double font = f.font > 0 ? f.font : std::max(9.0, std::min(f.width, f.height) / 60.0);
  c.rect(0, 0, f.width, f.height, &kWhite, nullptr);
  double y = 0.8 * font;
  c.text(f.width / 2.0, y, f.title, {font * 1.3, true}, kBlack, 0.5, 0);
  y += font * 1.9;
  if (!f.subtitle.empty()) {
    c.text(f.width / 2.0, y, f.subtitle, {font * 0.95}, kSubtitle, 0.5, 0);
    y += font * 1.6;
  }
  y = draw_legend(c, f, y, font);
  const Frame fr = plot_frame(f, y + 0.6 * font + vertical_labels_height(c, f, font), font);
  if (f.grid) draw_grid_lines(c, f, fr, 8);
  draw_content(c, f, fr, -1);
  draw_axes(c, f.x, f.y, fr, font, 8, true);
  draw_vertical_labels(c, f, fr, font, f.width);
  for (size_t i = 0; i < f.insets.size(); ++i) draw_inset(c, f, fr, i, font);
}

std::unique_ptr<Canvas> canvas(const std::string& format, int width, int height, std::string* error) {
  if (format == "svg") return svg_canvas(width, height);
  if (format == "png") {
    auto c = png_canvas(width, height);
    if (!c) *error = "this build has no Cairo (libcairo2-dev was not found at configure time): PNG output is unavailable";
    return c;
  }
  *error = "unknown image format '" + format + "'";
  return nullptr;
}

}  // namespace

// Through apps/edges/files: a symlink's target written, a regular file replaced all or nothing.
bool write_canvas(Canvas& c, const std::string& path, std::string* error) {
  std::string bytes;
  if (!c.encode(&bytes, error)) return false;
  try {
    files::write_output_file(path, "figure", bytes);
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
  return true;
}

std::string format_of(const std::string& path) {
  std::string ext = path.size() > 4 ? path.substr(path.size() - 4) : "";
  for (auto& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  return ext == ".svg" || ext == ".png" ? ext.substr(1) : "";
}

bool render(const Figure& f, const std::string& path, const std::string& format, std::string* error) {
  auto c = canvas(format, f.width, f.height, error);
  if (!c) return false;
  draw_figure(*c, f);
  stop_point();  // algebra/stop.hpp: between the drawing and the encoding
  return write_canvas(*c, path, error);
}

bool render_grid(const std::vector<Figure>& panels, int columns, const std::string& title, const std::string& path,
                 const std::string& format, std::string* error) {
  constexpr int kHeader = 56;
  int cw = 1, ch = 1;
  for (const auto& p : panels) {
    cw = std::max(cw, p.width);
    ch = std::max(ch, p.height);
  }
  const int n = int(panels.size()), cols = std::clamp(columns, 1, std::max(1, n)), rows = (n + cols - 1) / cols;
  auto c = canvas(format, cols * cw, kHeader + rows * ch, error);
  if (!c) return false;
  c->rect(0, 0, cols * cw, kHeader + rows * ch, &kWhite, nullptr);
  c->text(cols * cw / 2.0, kHeader / 2.0, title, {20, true}, kBlack, 0.5, 0.5);
  for (int i = 0; i < n; ++i) {
    c->push_offset((i % cols) * cw, kHeader + (i / cols) * ch);
    draw_figure(*c, panels[i]);
    c->pop();
    stop_point();
  }
  return write_canvas(*c, path, error);
}

}  // namespace plot
}  // namespace cuspidal
