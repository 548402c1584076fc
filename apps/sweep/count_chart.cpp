// The count-versus-L1 chart of a sweep: one drawing routine over a tiny canvas interface with
// two back-ends, SVG text (always available, deterministic) and Cairo (PNG, when built with it).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "apps/sweep/sweep.hpp"
#include "apps/sweep/sweep_figures.hpp"

#ifdef CUSPIDAL_HAVE_CAIRO
#include <cairo.h>
#endif

namespace cuspidal {
namespace {

struct Color {
  int r, g, b;
};
const Color kBlack{0, 0, 0}, kGrid{225, 225, 225}, kCertified{31, 90, 170}, kSampled{140, 160, 190},
    kTransition{200, 40, 40}, kText{40, 40, 40};

class Canvas {
 public:
  virtual ~Canvas() = default;
  virtual void line(double x1, double y1, double x2, double y2, Color c, double width, bool dashed = false) = 0;
  virtual void circle(double x, double y, double r, Color stroke, bool filled) = 0;
  virtual void rect(double x, double y, double w, double h, Color fill, Color stroke) = 0;
  // anchor: 0 left, 1 middle, 2 right; rotate: degrees (only 0 and -90 used)
  virtual void text(double x, double y, const std::string& s, double size, int anchor, Color c, double rotate = 0,
                    bool bold = false) = 0;
};

std::string rgb(Color c) {
  char b[32];
  std::snprintf(b, sizeof b, "rgb(%d,%d,%d)", c.r, c.g, c.b);
  return b;
}

std::string esc(const std::string& s) {
  std::string o;
  for (char ch : s) {
    if (ch == '&') o += "&amp;";
    else if (ch == '<') o += "&lt;";
    else if (ch == '>') o += "&gt;";
    else if (ch == '"') o += "&quot;";
    else o += ch;
  }
  return o;
}

std::string f2(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", x);
  return b;
}

class SvgCanvas : public Canvas {
 public:
  SvgCanvas(int w, int h) {
    o_ << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w
       << "\" height=\"" << h << "\" viewBox=\"0 0 " << w << " " << h << "\" font-family=\"Helvetica, Arial, sans-serif\">\n"
       << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  }
  void line(double x1, double y1, double x2, double y2, Color c, double width, bool dashed) override {
    o_ << "<line x1=\"" << f2(x1) << "\" y1=\"" << f2(y1) << "\" x2=\"" << f2(x2) << "\" y2=\"" << f2(y2)
       << "\" stroke=\"" << rgb(c) << "\" stroke-width=\"" << f2(width) << "\""
       << (dashed ? " stroke-dasharray=\"5,4\"" : "") << "/>\n";
  }
  void circle(double x, double y, double r, Color stroke, bool filled) override {
    o_ << "<circle cx=\"" << f2(x) << "\" cy=\"" << f2(y) << "\" r=\"" << f2(r) << "\" stroke=\"" << rgb(stroke)
       << "\" stroke-width=\"1.2\" fill=\"" << (filled ? rgb(stroke) : "white") << "\"/>\n";
  }
  void rect(double x, double y, double w, double h, Color fill, Color stroke) override {
    o_ << "<rect x=\"" << f2(x) << "\" y=\"" << f2(y) << "\" width=\"" << f2(w) << "\" height=\"" << f2(h)
       << "\" fill=\"" << rgb(fill) << "\" stroke=\"" << rgb(stroke) << "\" stroke-width=\"0.8\"/>\n";
  }
  void text(double x, double y, const std::string& s, double size, int anchor, Color c, double rotate,
            bool bold) override {
    static const char* anchors[] = {"start", "middle", "end"};
    o_ << "<text x=\"" << f2(x) << "\" y=\"" << f2(y) << "\" font-size=\"" << f2(size) << "\" text-anchor=\""
       << anchors[anchor] << "\" fill=\"" << rgb(c) << "\"" << (bold ? " font-weight=\"bold\"" : "");
    if (rotate != 0) o_ << " transform=\"rotate(" << f2(rotate) << " " << f2(x) << " " << f2(y) << ")\"";
    o_ << ">" << esc(s) << "</text>\n";
  }
  std::string finish() { return o_.str() + "</svg>\n"; }

 private:
  std::ostringstream o_;
};

#ifdef CUSPIDAL_HAVE_CAIRO
class CairoCanvas : public Canvas {
 public:
  CairoCanvas(int w, int h) {
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
    cr_ = cairo_create(surface_);
    cairo_set_source_rgb(cr_, 1, 1, 1);
    cairo_paint(cr_);
  }
  ~CairoCanvas() override {
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
  }
  void set(Color c) { cairo_set_source_rgb(cr_, c.r / 255.0, c.g / 255.0, c.b / 255.0); }
  void line(double x1, double y1, double x2, double y2, Color c, double width, bool dashed) override {
    set(c);
    cairo_set_line_width(cr_, width);
    const double d[] = {5, 4};
    cairo_set_dash(cr_, d, dashed ? 2 : 0, 0);
    cairo_move_to(cr_, x1, y1);
    cairo_line_to(cr_, x2, y2);
    cairo_stroke(cr_);
    cairo_set_dash(cr_, d, 0, 0);
  }
  void circle(double x, double y, double r, Color stroke, bool filled) override {
    cairo_new_sub_path(cr_);
    cairo_arc(cr_, x, y, r, 0, 2 * M_PI);
    if (filled) set(stroke); else cairo_set_source_rgb(cr_, 1, 1, 1);
    cairo_fill_preserve(cr_);
    set(stroke);
    cairo_set_line_width(cr_, 1.2);
    cairo_stroke(cr_);
  }
  void rect(double x, double y, double w, double h, Color fill, Color stroke) override {
    cairo_rectangle(cr_, x, y, w, h);
    set(fill);
    cairo_fill_preserve(cr_);
    set(stroke);
    cairo_set_line_width(cr_, 0.8);
    cairo_stroke(cr_);
  }
  void text(double x, double y, const std::string& s, double size, int anchor, Color c, double rotate,
            bool bold) override {
    cairo_save(cr_);
    cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr_, s.c_str(), &e);
    cairo_translate(cr_, x, y);
    if (rotate != 0) cairo_rotate(cr_, rotate * M_PI / 180);
    const double dx = anchor == 0 ? 0 : anchor == 1 ? -e.x_advance / 2 : -e.x_advance;
    cairo_move_to(cr_, dx, 0);
    set(c);
    cairo_show_text(cr_, s.c_str());
    cairo_restore(cr_);
  }
  bool write_png(const std::string& path) {
    cairo_surface_flush(surface_);
    return cairo_surface_write_to_png(surface_, path.c_str()) == CAIRO_STATUS_SUCCESS;
  }

 private:
  cairo_surface_t* surface_;
  cairo_t* cr_;
};
#endif

// Ticks at 1, 2 or 5 times a power of ten, about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target) {
  const double span = hi - lo;
  if (!(span > 0)) return {lo};
  const double raw = span / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = p;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * p) {
      step = m * p;
      break;
    }
  std::vector<double> t;
  for (double x = std::ceil(lo / step) * step; x <= hi + 1e-9 * span; x += step) t.push_back(std::abs(x) < 1e-12 * span ? 0 : x);
  return t;
}

std::string tick_label(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

void draw(Canvas& c, const SweepResult& r, const std::string& title, int W, int H) {
  const double ml = 70, mr = 30, mt = 118, mb = 70;
  double x0 = 0, x1 = 1;
  int ymax = 1;
  bool any = false;
  for (const auto& s : r.samples) {
    const double v = s.at.get_d();
    if (!any) x0 = x1 = v;
    x0 = std::min(x0, v);
    x1 = std::max(x1, v);
    ymax = std::max(ymax, s.count);
    any = true;
  }
  if (x1 <= x0) x1 = x0 + 1;
  const double pad = (x1 - x0) * 0.02;
  x0 = std::max(0.0, x0 - pad);
  x1 += pad;
  const double y0 = -0.5, y1 = ymax + 1.5;
  auto X = [&](double v) { return ml + (v - x0) / (x1 - x0) * (W - ml - mr); };
  auto Y = [&](double v) { return H - mb - (v - y0) / (y1 - y0) * (H - mt - mb); };

  c.text(W / 2.0, 28, title, 17, 1, kText, 0, true);
  // Grid and ticks.
  for (double t : nice_ticks(x0, x1, 10)) {
    c.line(X(t), Y(y0), X(t), Y(y1), kGrid, 1);
    c.line(X(t), Y(y0), X(t), Y(y0) + 5, kBlack, 1);
    c.text(X(t), Y(y0) + 19, tick_label(t), 12, 1, kText);
  }
  const int ystep = ymax > 12 ? 2 : 1;
  for (int k = 0; k <= ymax + 1; k += ystep) {
    c.line(X(x0), Y(k), X(x1), Y(k), kGrid, 1);
    c.line(X(x0) - 5, Y(k), X(x0), Y(k), kBlack, 1);
    c.text(X(x0) - 9, Y(k) + 4, std::to_string(k), 12, 2, kText);
  }
  c.line(X(x0), Y(y0), X(x1), Y(y0), kBlack, 1.2);
  c.line(X(x0), Y(y0), X(x0), Y(y1), kBlack, 1.2);
  c.line(X(x1), Y(y0), X(x1), Y(y1), kBlack, 1.2);
  c.line(X(x0), Y(y1), X(x1), Y(y1), kBlack, 1.2);
  c.text((X(x0) + X(x1)) / 2, H - 22, "L1 (leg length of leg 1, the slice parameter)", 14, 1, kText);
  c.text(22, (Y(y0) + Y(y1)) / 2, "number of cusp points", 14, 1, kText, -90);

  // Transitions: a vertical line at the bracket, joining the two counts; its L1 above the plot,
  // labels pushed apart (at least 13 px) and joined to their line by a short leader.
  std::vector<double> xs, xl;
  for (const auto& t : r.transitions) xs.push_back(X(mpq_class((t.lo + t.hi) / 2).get_d()));
  xl = xs;
  const double gap = 13;
  for (size_t i = 1; i < xl.size(); ++i) xl[i] = std::max(xl[i], xl[i - 1] + gap);
  if (!xl.empty() && xl.back() > W - 8) {  // pushed off the right edge: shift the crowd left
    xl.back() = W - 8;
    for (size_t i = xl.size() - 1; i-- > 0;) xl[i] = std::min(xl[i], xl[i + 1] - gap);
  }
  const double top = Y(y1);
  for (size_t i = 0; i < r.transitions.size(); ++i) {
    const auto& t = r.transitions[i];
    c.line(xs[i], Y(y0), xs[i], top, kTransition, 0.8, true);
    c.line(xs[i], Y(t.count_below), xs[i], Y(t.count_above), kTransition, 2);
    c.line(xs[i], top, xl[i], top - 10, kTransition, 0.6);
    char b[48];
    std::snprintf(b, sizeof b, "%.6g", mpq_class((t.lo + t.hi) / 2).get_d());
    c.text(xl[i] + 3.5, top - 13, b, 10, 0, kTransition, -90);
  }
  // Intervals of constant count.
  for (const auto& iv : r.intervals)
    for (const auto& p : iv.pieces) {
      const double a = X(p.lo.get_d()), b = X(p.hi.get_d());
      c.line(a, Y(iv.count), std::max(b, a + 0.5), Y(iv.count), p.certified ? kCertified : kSampled,
             p.certified ? 3.5 : 2.5, !p.certified);
    }
  // Requested slices: dots on the count when there are few, a rug of ticks along the L1 axis
  // when there are many (dots would hide whether a stretch is proved or only sampled).
  const bool rug = r.slices.size() > 60;
  for (const auto& s : r.slices) {
    if (!s.done) continue;
    const double x = X(s.point.at.get_d());
    const Color col = s.point.certified ? kCertified : kTransition;
    if (rug)
      c.line(x, Y(y0), x, Y(y0) - 7, col, 0.6);
    else
      c.circle(x, Y(s.point.count), 3.2, col, s.point.certified);
  }
  // Legend, in the lower right corner (the counts there are the stabilised ones, above 0).
  const double lw = 290, lh = 74, lx = X(x1) - lw - 10, ly = Y(y0) - lh - 10;
  c.rect(lx, ly, lw, lh, {255, 255, 255}, {180, 180, 180});
  c.line(lx + 10, ly + 14, lx + 36, ly + 14, kCertified, 3.5);
  c.text(lx + 44, ly + 18, "count proved for every L1 (box solver)", 11, 0, kText);
  c.line(lx + 10, ly + 30, lx + 36, ly + 30, kSampled, 2.5, true);
  c.text(lx + 44, ly + 34, "count certified at the samples only", 11, 0, kText);
  if (rug) {
    c.line(lx + 23, ly + 42, lx + 23, ly + 50, kCertified, 0.8);
    c.text(lx + 44, ly + 50, "a requested slice (ticks on the L1 axis)", 11, 0, kText);
  } else {
    c.circle(lx + 23, ly + 46, 3.2, kCertified, true);
    c.text(lx + 44, ly + 50, "requested slice (certified count)", 11, 0, kText);
  }
  c.line(lx + 23, ly + 56, lx + 23, ly + 68, kTransition, 2);
  c.text(lx + 44, ly + 66, "transition (located bracket), its L1 on top", 11, 0, kText);
}

constexpr int kWidth = 960, kHeight = 580;

}  // namespace

std::string sweep_svg(const SweepResult& r, const std::string& title) {
  SvgCanvas c(kWidth, kHeight);
  draw(c, r, title, kWidth, kHeight);
  return c.finish();
}

bool plot_sweep(const SweepResult& r, const std::string& title, const std::string& path, std::string* why) {
  auto ends_with = [&](const std::string& e) {
    return path.size() >= e.size() && std::equal(e.rbegin(), e.rend(), path.rbegin(),
                                                 [](char a, char b) { return std::tolower(a) == std::tolower(b); });
  };
  if (ends_with(".svg")) {
    std::ofstream f(path);
    f << sweep_svg(r, title);
    if (!f) {
      *why = "cannot write " + path;
      return false;
    }
    return true;
  }
  if (ends_with(".png")) {
#ifdef CUSPIDAL_HAVE_CAIRO
    CairoCanvas c(kWidth, kHeight);
    draw(c, r, title, kWidth, kHeight);
    if (!c.write_png(path)) {
      *why = "cannot write " + path;
      return false;
    }
    return true;
#else
    *why = "PNG output needs Cairo, which this build does not have (use .svg)";
    return false;
#endif
  }
  *why = "unknown plot format (expected a file name ending in .svg or .png): " + path;
  return false;
}

}  // namespace cuspidal
