#include "apps/plot/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#ifdef CUSPIDAL_HAVE_CAIRO
#include <cairo-svg.h>
#include <cairo.h>
#endif

namespace cuspidal {
namespace plot {

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> t;
  if (!(hi > lo) || target < 1) return t;
  const double raw = (hi - lo) / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = p;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p >= raw) { step = m * p; break; }
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) t.push_back(std::fabs(v) < 1e-12 * step ? 0 : v);
  return t;
}

#ifdef CUSPIDAL_HAVE_CAIRO
bool available() { return true; }

namespace {

constexpr double kPi = 3.14159265358979323846;
const char* kFont = "DejaVu Sans";

struct Frame {
  double px0, py0, pw, ph;  // device rectangle (top-left, size)
  View v;
  double X(double x) const { return px0 + (x - v.x0) / (v.x1 - v.x0) * pw; }
  double Y(double y) const { return py0 + ph - (y - v.y0) / (v.y1 - v.y0) * ph; }
};

void set(cairo_t* cr, const Rgb& c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

void text_at(cairo_t* cr, double x, double y, const std::string& s, double size, bool bold, double ax, double ay) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - e.x_bearing - ax * e.width, y - e.y_bearing - ay * e.height);
  cairo_show_text(cr, s.c_str());
}

double text_width(cairo_t* cr, const std::string& s, double size) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

// Douglas-Peucker in device space.
std::vector<std::pair<double, double>> simplify(const std::vector<std::pair<double, double>>& p, double tol) {
  const size_t n = p.size();
  if (n <= 2) return p;
  std::vector<char> keep(n, 0);
  keep[0] = keep[n - 1] = 1;
  std::vector<std::pair<size_t, size_t>> stack = {{0, n - 1}};
  while (!stack.empty()) {
    auto [a, b] = stack.back();
    stack.pop_back();
    if (b <= a + 1) continue;
    const double ax = p[a].first, ay = p[a].second, bx = p[b].first, by = p[b].second;
    const double dx = bx - ax, dy = by - ay, len = std::hypot(dx, dy);
    double worst = -1;
    size_t wi = a;
    for (size_t i = a + 1; i < b; ++i) {
      const double d = len > 0 ? std::fabs((p[i].first - ax) * dy - (p[i].second - ay) * dx) / len
                               : std::hypot(p[i].first - ax, p[i].second - ay);
      if (d > worst) { worst = d; wi = i; }
    }
    if (worst > tol) {
      keep[wi] = 1;
      stack.push_back({a, wi});
      stack.push_back({wi, b});
    }
  }
  std::vector<std::pair<double, double>> out;
  for (size_t i = 0; i < n; ++i)
    if (keep[i]) out.push_back(p[i]);
  return out;
}

std::string tick_label(double v, double step) {
  char buf[64];
  int dec = 0;
  if (step < 1) dec = int(std::ceil(-std::log10(step) - 1e-9));
  if (std::fabs(step * std::pow(10, dec) - std::round(step * std::pow(10, dec))) > 1e-6) ++dec;
  std::snprintf(buf, sizeof buf, "%.*f", std::min(dec, 8), v);
  std::string s = buf;
  if (s == "-0" || s.find_first_not_of("-0.") == std::string::npos) s = "0";
  if (s[0] == '-') s = "\u2212" + s.substr(1);
  return s;
}

std::string pi_label(int k) {  // k * pi/2
  switch (k) {
    case 0: return "0";
    case 1: return "\u03c0/2";
    case -1: return "\u2212\u03c0/2";
    case 2: return "\u03c0";
    case -2: return "\u2212\u03c0";
    default: {
      char buf[32];
      if (k % 2 == 0) std::snprintf(buf, sizeof buf, "%d\u03c0", k / 2);
      else std::snprintf(buf, sizeof buf, "%d\u03c0/2", k);
      return buf;
    }
  }
}

struct Tick { double v; std::string label; };

std::vector<Tick> ticks_for(const Axis& a, double lo, double hi, int target) {
  std::vector<Tick> t;
  if (a.pi_ticks) {
    for (int k = int(std::ceil(lo / (kPi / 2) - 1e-9)); k * kPi / 2 <= hi + 1e-9; ++k) t.push_back({k * kPi / 2, pi_label(k)});
    return t;
  }
  auto v = nice_ticks(lo, hi, target);
  const double step = v.size() > 1 ? v[1] - v[0] : 1;
  for (double x : v) t.push_back({x, tick_label(x, step)});
  return t;
}

void draw_content(cairo_t* cr, const Figure& f, const Frame& fr, int layer, double scale) {
  cairo_save(cr);
  cairo_rectangle(cr, fr.px0, fr.py0, fr.pw, fr.ph);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (const auto& s : f.series) {
    set(cr, s.color);
    cairo_set_line_width(cr, s.width * scale);
    if (s.dashed) {
      const double d[] = {5 * scale, 4 * scale};
      cairo_set_dash(cr, d, 2, 0);
    } else {
      cairo_set_dash(cr, nullptr, 0, 0);
    }
    for (const auto& line : s.lines) {
      // Device points of the part near the frame (others clipped anyway), simplified.
      std::vector<std::pair<double, double>> dev;
      dev.reserve(line.size());
      auto flush = [&] {
        if (dev.size() >= 2) {
          auto simp = simplify(dev, 0.12);
          cairo_move_to(cr, simp[0].first, simp[0].second);
          for (size_t i = 1; i < simp.size(); ++i) cairo_line_to(cr, simp[i].first, simp[i].second);
          cairo_stroke(cr);
        }
        dev.clear();
      };
      // Runs of segments whose bounding box meets the (slightly enlarged) frame.
      const double mx = fr.pw * 0.05, my = fr.ph * 0.05;
      const double fx0 = fr.px0 - mx, fx1 = fr.px0 + fr.pw + mx, fy0 = fr.py0 - my, fy1 = fr.py0 + fr.ph + my;
      double pX = 0, pY = 0;
      for (size_t i = 0; i < line.size(); ++i) {
        const double X = fr.X(line[i].first), Y = fr.Y(line[i].second);
        if (i > 0) {
          const bool meets = std::max(X, pX) >= fx0 && std::min(X, pX) <= fx1 && std::max(Y, pY) >= fy0 &&
                             std::min(Y, pY) <= fy1;
          if (meets) {
            if (dev.empty()) dev.push_back({pX, pY});
            dev.push_back({X, Y});
          } else if (!dev.empty()) {
            flush();
          }
        }
        pX = X;
        pY = Y;
      }
      flush();
    }
  }
  cairo_set_dash(cr, nullptr, 0, 0);
  for (const auto& m : f.markers) {
    set(cr, m.color);
    cairo_set_line_width(cr, m.width * scale);
    for (const auto& p : m.points) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, fr.X(p.first), fr.Y(p.second), m.radius * scale, 0, 2 * kPi);
      cairo_stroke(cr);
    }
  }
  for (const auto& t : f.labels) {
    if (t.layer != layer) continue;
    if (!fr.v.contains(t.x, t.y)) continue;
    set(cr, t.color);
    text_at(cr, fr.X(t.x), fr.Y(t.y), t.text, t.size * (layer < 0 ? 1 : 0.85), t.bold, 0.5, 0.5);
  }
  cairo_restore(cr);
}

void draw_axes(cairo_t* cr, const Figure& f, const Frame& fr, double font, int target, bool labels) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, fr.px0, fr.py0, fr.pw, fr.ph);
  cairo_stroke(cr);
  const double tl = font * 0.4;
  for (const auto& t : ticks_for(f.x, fr.v.x0, fr.v.x1, target)) {
    const double X = fr.X(t.v);
    cairo_move_to(cr, X, fr.py0 + fr.ph);
    cairo_line_to(cr, X, fr.py0 + fr.ph - tl);
    cairo_move_to(cr, X, fr.py0);
    cairo_line_to(cr, X, fr.py0 + tl);
    cairo_stroke(cr);
    text_at(cr, X, fr.py0 + fr.ph + 0.35 * font, t.label, font, false, 0.5, 0);
  }
  for (const auto& t : ticks_for(f.y, fr.v.y0, fr.v.y1, target)) {
    const double Y = fr.Y(t.v);
    cairo_move_to(cr, fr.px0, Y);
    cairo_line_to(cr, fr.px0 + tl, Y);
    cairo_move_to(cr, fr.px0 + fr.pw, Y);
    cairo_line_to(cr, fr.px0 + fr.pw - tl, Y);
    cairo_stroke(cr);
    text_at(cr, fr.px0 - 0.35 * font, Y, t.label, font, false, 1, 0.5);
  }
  if (!labels) return;
  text_at(cr, fr.px0 + fr.pw / 2, fr.py0 + fr.ph + 1.9 * font, f.x.label, font * 1.15, false, 0.5, 0);
  cairo_save(cr);
  cairo_translate(cr, fr.px0 - 3.3 * font, fr.py0 + fr.ph / 2);
  cairo_rotate(cr, -kPi / 2);
  text_at(cr, 0, 0, f.y.label, font * 1.15, false, 0.5, 0.5);
  cairo_restore(cr);
}

void draw_figure(cairo_t* cr, const Figure& f) {
  const double W = f.width, H = f.height;
  const double font = std::max(9.0, std::min(W, H) / 60);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  // Title, subtitle, legend strip.
  cairo_set_source_rgb(cr, 0, 0, 0);
  double y = 0.8 * font;
  text_at(cr, W / 2, y, f.title, font * 1.3, true, 0.5, 0);
  y += font * 1.9;
  if (!f.subtitle.empty()) {
    cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
    text_at(cr, W / 2, y, f.subtitle, font * 0.95, false, 0.5, 0);
    y += font * 1.6;
  }
  // Legend entries: series and markers.
  struct Entry { std::string text; const Series* s; const Markers* m; };
  std::vector<Entry> entries;
  for (const auto& s : f.series)
    if (!s.legend.empty()) entries.push_back({s.legend, &s, nullptr});
  for (const auto& m : f.markers)
    if (!m.legend.empty()) entries.push_back({m.legend, nullptr, &m});
  if (!entries.empty()) {
    const double sw = 2.2 * font, gap = 1.4 * font;
    double total = 0;
    for (const auto& e : entries) total += sw + 0.4 * font + text_width(cr, e.text, font * 0.95) + gap;
    total -= gap;
    double x = std::max(font, (W - total) / 2);
    const double cy = y + 0.6 * font;
    for (const auto& e : entries) {
      if (e.s) {
        set(cr, e.s->color);
        cairo_set_line_width(cr, e.s->width + 0.5);
        if (e.s->dashed) { const double d[] = {5, 4}; cairo_set_dash(cr, d, 2, 0); }
        cairo_move_to(cr, x, cy);
        cairo_line_to(cr, x + sw, cy);
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0);
      } else {
        set(cr, e.m->color);
        cairo_set_line_width(cr, e.m->width);
        cairo_new_sub_path(cr);
        cairo_arc(cr, x + sw / 2, cy, std::min(e.m->radius, 0.55 * font), 0, 2 * kPi);
        cairo_stroke(cr);
      }
      cairo_set_source_rgb(cr, 0, 0, 0);
      text_at(cr, x + sw + 0.4 * font, cy, e.text, font * 0.95, false, 0, 0.5);
      x += sw + 0.4 * font + text_width(cr, e.text, font * 0.95) + gap;
    }
    y += font * 1.8;
  }
  const double left = 5.2 * font, right = 1.5 * font, top = y + 0.6 * font, bottom = 3.6 * font;
  Frame fr{left, top, W - left - right, H - top - bottom, f.view};
  if (f.equal_aspect) {
    const double sx = fr.pw / (f.view.x1 - f.view.x0), sy = fr.ph / (f.view.y1 - f.view.y0);
    if (sx > sy) { const double w = fr.pw * sy / sx; fr.px0 += (fr.pw - w) / 2; fr.pw = w; }
    else { const double h = fr.ph * sx / sy; fr.py0 += (fr.ph - h) / 2; fr.ph = h; }
  }
  draw_content(cr, f, fr, -1, 1);
  draw_axes(cr, f, fr, font, 8, true);
  for (size_t i = 0; i < f.insets.size(); ++i) {
    const Inset& in = f.insets[i];
    // The zoom window in the main plot.
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
    cairo_set_line_width(cr, 0.9);
    const double wx0 = fr.X(in.view.x0), wx1 = fr.X(in.view.x1), wy0 = fr.Y(in.view.y1), wy1 = fr.Y(in.view.y0);
    cairo_rectangle(cr, wx0, wy0, wx1 - wx0, wy1 - wy0);
    cairo_stroke(cr);
    Frame ib{fr.px0 + in.fx0 * fr.pw, fr.py0 + (1 - in.fy1) * fr.ph, (in.fx1 - in.fx0) * fr.pw, (in.fy1 - in.fy0) * fr.ph,
             in.view};
    // Guide lines from the window to the inset box.
    const double d[] = {3, 3};
    cairo_set_dash(cr, d, 2, 0);
    cairo_move_to(cr, wx0, wy0);
    cairo_line_to(cr, ib.px0, ib.py0);
    cairo_move_to(cr, wx1, wy1);
    cairo_line_to(cr, ib.px0 + ib.pw, ib.py0 + ib.ph);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    // Box with a margin for its tick labels.
    const double ifont = font * 0.72;
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_rectangle(cr, ib.px0 - 3.6 * ifont, ib.py0 - 1.6 * ifont, ib.pw + 3.9 * ifont, ib.ph + 3.4 * ifont);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
    cairo_set_line_width(cr, 0.8);
    cairo_stroke(cr);
    draw_content(cr, f, ib, int(i), 1);
    Figure axes_only;
    axes_only.x.pi_ticks = f.x.pi_ticks;
    axes_only.y.pi_ticks = f.y.pi_ticks;
    draw_axes(cr, axes_only, ib, ifont, 3, false);
    if (!in.caption.empty()) {
      cairo_set_source_rgb(cr, 0, 0, 0);
      text_at(cr, ib.px0 + 0.4 * ifont, ib.py0 + 0.4 * ifont, in.caption, ifont, false, 0, 0);
    }
  }
}

}  // namespace

bool render(const Figure& f, const std::string& path, const std::string& format, std::string* error) {
  if (format == "svg") {
    cairo_surface_t* surf = cairo_svg_surface_create(path.c_str(), f.width, f.height);
    if (cairo_surface_status(surf) != CAIRO_STATUS_SUCCESS) {
      *error = std::string("cannot create ") + path + ": " + cairo_status_to_string(cairo_surface_status(surf));
      cairo_surface_destroy(surf);
      return false;
    }
    cairo_svg_surface_set_document_unit(surf, CAIRO_SVG_UNIT_PX);
    cairo_t* cr = cairo_create(surf);
    draw_figure(cr, f);
    cairo_destroy(cr);
    cairo_surface_finish(surf);
    const cairo_status_t st = cairo_surface_status(surf);
    cairo_surface_destroy(surf);
    if (st != CAIRO_STATUS_SUCCESS) { *error = path + ": " + cairo_status_to_string(st); return false; }
    return true;
  }
  if (format == "png") {
    cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, f.width, f.height);
    cairo_t* cr = cairo_create(surf);
    draw_figure(cr, f);
    cairo_destroy(cr);
    const cairo_status_t st = cairo_surface_write_to_png(surf, path.c_str());
    cairo_surface_destroy(surf);
    if (st != CAIRO_STATUS_SUCCESS) { *error = "cannot write " + path + ": " + cairo_status_to_string(st); return false; }
    return true;
  }
  *error = "unknown image format '" + format + "'";
  return false;
}

#else
bool available() { return false; }

bool render(const Figure&, const std::string&, const std::string&, std::string* error) {
  *error = "this build has no Cairo (libcairo2-dev was not found at configure time): SVG/PNG output is unavailable";
  return false;
}
#endif

}  // namespace plot
}  // namespace cuspidal
