// plot's PNG canvas on Cairo, the only code of the project that calls Cairo.
#include "apps/plot/canvas.hpp"

#ifdef CUSPIDAL_HAVE_CAIRO
#include <cairo.h>
#endif

namespace cuspidal {
namespace plot {

#ifdef CUSPIDAL_HAVE_CAIRO
bool available() { return true; }

namespace {

constexpr double kPi = 3.14159265358979323846;
const char* kFamily = "DejaVu Sans";

class CairoCanvas : public Canvas {
 public:
  CairoCanvas(int w, int h)
      : surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h)), cr_(cairo_create(surface_)) {
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
  }
  ~CairoCanvas() override {
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
  }
  CairoCanvas(const CairoCanvas&) = delete;
  CairoCanvas& operator=(const CairoCanvas&) = delete;

  void polyline(const std::vector<std::pair<double, double>>& p, const Stroke& s) override {
    if (p.empty()) return;
    cairo_move_to(cr_, p[0].first, p[0].second);
    for (size_t i = 1; i < p.size(); ++i) cairo_line_to(cr_, p[i].first, p[i].second);
    stroke(s);
  }
  void circle(double x, double y, double r, const Rgb* fill, const Stroke* s) override {
    cairo_new_sub_path(cr_);
    cairo_arc(cr_, x, y, r, 0, 2 * kPi);
    paint(fill, s);
  }
  void rect(double x, double y, double w, double h, const Rgb* fill, const Stroke* s) override {
    cairo_rectangle(cr_, x, y, w, h);
    paint(fill, s);
  }
  void text(double x, double y, const std::string& s, const Font& f, const Rgb& c, double ax, double ay,
            bool upright) override {
    select(f);
    cairo_text_extents_t e;
    cairo_text_extents(cr_, s.c_str(), &e);
    cairo_save(cr_);
    cairo_translate(cr_, x, y);
    if (!upright) cairo_rotate(cr_, -kPi / 2);
    cairo_move_to(cr_, -ax * e.x_advance, -e.y_bearing - ay * e.height);
    color(c);
    cairo_show_text(cr_, s.c_str());
    cairo_restore(cr_);
  }
  double text_width(const std::string& s, const Font& f) override {
    select(f);
    cairo_text_extents_t e;
    cairo_text_extents(cr_, s.c_str(), &e);
    return e.x_advance;
  }
  void push_clip(double x, double y, double w, double h) override {
    cairo_save(cr_);
    cairo_rectangle(cr_, x, y, w, h);
    cairo_clip(cr_);
  }
  void push_offset(double dx, double dy) override {
    cairo_save(cr_);
    cairo_translate(cr_, dx, dy);
  }
  void pop() override { cairo_restore(cr_); }
  bool encode(std::string* bytes, std::string* error) override {
    cairo_surface_flush(surface_);
    bytes->clear();
    const auto append = [](void* closure, const unsigned char* data, unsigned int length) {
      static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
      return CAIRO_STATUS_SUCCESS;
    };
    const cairo_status_t st = cairo_surface_write_to_png_stream(surface_, append, bytes);
    if (st == CAIRO_STATUS_SUCCESS) return true;
    *error = std::string("cannot encode the PNG: ") + cairo_status_to_string(st);
    return false;
  }

 private:
  void color(const Rgb& c) { cairo_set_source_rgb(cr_, c.r, c.g, c.b); }
  void select(const Font& f) {
    cairo_select_font_face(cr_, kFamily, CAIRO_FONT_SLANT_NORMAL, f.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, f.size);
  }
  void stroke(const Stroke& s) {
    color(s.color);
    cairo_set_line_width(cr_, s.width);
    const double dash[] = {5, 4};
    cairo_set_dash(cr_, dash, s.dashed ? 2 : 0, 0);
    cairo_stroke(cr_);
  }
  void paint(const Rgb* fill, const Stroke* s) {
    if (fill) {
      color(*fill);
      cairo_fill_preserve(cr_);
    }
    if (s) stroke(*s);
    cairo_new_path(cr_);
  }

  cairo_surface_t* surface_;
  cairo_t* cr_;
};

}  // namespace

std::unique_ptr<Canvas> png_canvas(int width, int height) { return std::make_unique<CairoCanvas>(width, height); }

#else
bool available() { return false; }
std::unique_ptr<Canvas> png_canvas(int, int) { return nullptr; }
#endif

}  // namespace plot
}  // namespace cuspidal
