// plot's PNG canvas on Cairo, the only code of the project that calls Cairo.
#include "apps/edges/plot/canvas.hpp"

#include "algebra/stop.hpp"

#ifdef CUSPIDAL_HAVE_CAIRO
#include <cairo.h>
#include <dlfcn.h>
#endif

namespace cuspidal {
namespace plot {

#ifdef CUSPIDAL_HAVE_CAIRO
namespace {

// Cairo is loaded when the first PNG is drawn (dlopen), not when the process starts: with it
// come 19 libraries (X11, xcb, fontconfig, freetype, pixman, png, ...) whose loading cost every
// command about 4 ms (docs/benchmarks.md), and most commands never draw a PNG.
#define CUSPIDAL_CAIRO_FUNCTIONS(X) \
  X(cairo_arc) \
  X(cairo_clip) \
  X(cairo_close_path) \
  X(cairo_create) \
  X(cairo_destroy) \
  X(cairo_fill_preserve) \
  X(cairo_image_surface_create) \
  X(cairo_line_to) \
  X(cairo_move_to) \
  X(cairo_new_path) \
  X(cairo_new_sub_path) \
  X(cairo_rectangle) \
  X(cairo_restore) \
  X(cairo_rotate) \
  X(cairo_save) \
  X(cairo_select_font_face) \
  X(cairo_set_dash) \
  X(cairo_set_font_size) \
  X(cairo_set_line_cap) \
  X(cairo_set_line_join) \
  X(cairo_set_line_width) \
  X(cairo_set_source_rgb) \
  X(cairo_set_source_rgba) \
  X(cairo_show_text) \
  X(cairo_status_to_string) \
  X(cairo_stroke) \
  X(cairo_surface_destroy) \
  X(cairo_surface_flush) \
  X(cairo_surface_write_to_png_stream) \
  X(cairo_text_extents) \
  X(cairo_translate)

struct CairoApi {
#define CUSPIDAL_CAIRO_POINTER(name) decltype(&::name) name = nullptr;
  CUSPIDAL_CAIRO_FUNCTIONS(CUSPIDAL_CAIRO_POINTER)
#undef CUSPIDAL_CAIRO_POINTER
};

// The library's functions, or nullptr when libcairo.so.2 cannot be loaded (then no PNG).
const CairoApi* cairo_api() {
  static const CairoApi* const api = []() -> const CairoApi* {
    void* lib = ::dlopen("libcairo.so.2", RTLD_NOW | RTLD_LOCAL);
    if (!lib) return nullptr;
    static CairoApi loaded;
    bool complete = true;
#define CUSPIDAL_CAIRO_RESOLVE(name) \
  loaded.name = reinterpret_cast<decltype(&::name)>(::dlsym(lib, #name)); \
  complete = complete && loaded.name != nullptr;
    CUSPIDAL_CAIRO_FUNCTIONS(CUSPIDAL_CAIRO_RESOLVE)
#undef CUSPIDAL_CAIRO_RESOLVE
    return complete ? &loaded : nullptr;
  }();
  return api;
}

constexpr double kPi = 3.14159265358979323846;
const char* kFamily = "DejaVu Sans";

class CairoCanvas : public Canvas {
 public:
  CairoCanvas(const CairoApi& api, int w, int h)
      : api_(api), surface_(api.cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h)), cr_(api.cairo_create(surface_)) {
    api_.cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
    api_.cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
  }
  ~CairoCanvas() override {
    api_.cairo_destroy(cr_);
    api_.cairo_surface_destroy(surface_);
  }
  CairoCanvas(const CairoCanvas&) = delete;
  CairoCanvas& operator=(const CairoCanvas&) = delete;

  void polyline(const std::vector<std::pair<double, double>>& p, const Stroke& s) override {
    if (p.empty()) return;
    api_.cairo_move_to(cr_, p[0].first, p[0].second);
    for (size_t i = 1; i < p.size(); ++i) api_.cairo_line_to(cr_, p[i].first, p[i].second);
    stroke(s);
  }
  void moving_polyline(const std::vector<std::vector<std::pair<double, double>>>& frames, const Stroke& s,
                       const Rgb* fill, double fill_opacity, double) override {
    if (frames.empty() || frames[0].empty()) return;  // a still picture: the first frame
    const auto& p = frames[0];
    api_.cairo_move_to(cr_, p[0].first, p[0].second);
    for (size_t i = 1; i < p.size(); ++i) api_.cairo_line_to(cr_, p[i].first, p[i].second);
    if (fill) {
      api_.cairo_close_path(cr_);
      api_.cairo_set_source_rgba(cr_, fill->r, fill->g, fill->b, fill_opacity);
      api_.cairo_fill_preserve(cr_);
    }
    stroke(s);
  }
  void circle(double x, double y, double r, const Rgb* fill, const Stroke* s) override {
    api_.cairo_new_sub_path(cr_);
    api_.cairo_arc(cr_, x, y, r, 0, 2 * kPi);
    paint(fill, s);
  }
  void rect(double x, double y, double w, double h, const Rgb* fill, const Stroke* s) override {
    api_.cairo_rectangle(cr_, x, y, w, h);
    paint(fill, s);
  }
  void text(double x, double y, const std::string& s, const Font& f, const Rgb& c, double ax, double ay,
            bool upright) override {
    select(f);
    cairo_text_extents_t e;
    api_.cairo_text_extents(cr_, s.c_str(), &e);
    api_.cairo_save(cr_);
    api_.cairo_translate(cr_, x, y);
    if (!upright) api_.cairo_rotate(cr_, -kPi / 2);
    api_.cairo_move_to(cr_, -ax * e.x_advance, -e.y_bearing - ay * e.height);
    color(c);
    api_.cairo_show_text(cr_, s.c_str());
    api_.cairo_restore(cr_);
  }
  double text_width(const std::string& s, const Font& f) override {
    select(f);
    cairo_text_extents_t e;
    api_.cairo_text_extents(cr_, s.c_str(), &e);
    return e.x_advance;
  }
  void push_clip(double x, double y, double w, double h) override {
    api_.cairo_save(cr_);
    api_.cairo_rectangle(cr_, x, y, w, h);
    api_.cairo_clip(cr_);
  }
  void push_offset(double dx, double dy) override {
    api_.cairo_save(cr_);
    api_.cairo_translate(cr_, dx, dy);
  }
  void pop() override { api_.cairo_restore(cr_); }
  bool encode(std::string* bytes, std::string* error) override {
    api_.cairo_surface_flush(surface_);
    bytes->clear();
    // A stop request (algebra/stop.hpp) ends the encoding (most of a large PNG's time) at its
    // next chunk: the callback refuses it, and the caller gets Stopped, not an error.
    const auto append = [](void* closure, const unsigned char* data, unsigned int length) {
      if (stop_requested()) return CAIRO_STATUS_WRITE_ERROR;
      static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
      return CAIRO_STATUS_SUCCESS;
    };
    const cairo_status_t st = api_.cairo_surface_write_to_png_stream(surface_, append, bytes);
    if (st == CAIRO_STATUS_SUCCESS) return true;
    stop_point();
    *error = std::string("cannot encode the PNG: ") + api_.cairo_status_to_string(st);
    return false;
  }

 private:
  void color(const Rgb& c) { api_.cairo_set_source_rgb(cr_, c.r, c.g, c.b); }
  void select(const Font& f) {
    api_.cairo_select_font_face(cr_, kFamily, CAIRO_FONT_SLANT_NORMAL, f.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    api_.cairo_set_font_size(cr_, f.size);
  }
  void stroke(const Stroke& s) {
    color(s.color);
    api_.cairo_set_line_width(cr_, s.width);
    const double dash[] = {5, 4};
    api_.cairo_set_dash(cr_, dash, s.dashed ? 2 : 0, 0);
    api_.cairo_stroke(cr_);
  }
  void paint(const Rgb* fill, const Stroke* s) {
    if (fill) {
      color(*fill);
      api_.cairo_fill_preserve(cr_);
    }
    if (s) stroke(*s);
    api_.cairo_new_path(cr_);
  }

  const CairoApi& api_;
  cairo_surface_t* surface_;
  cairo_t* cr_;
};

}  // namespace

bool available() { return cairo_api() != nullptr; }

std::unique_ptr<Canvas> png_canvas(int width, int height) {
  const CairoApi* api = cairo_api();
  return api ? std::make_unique<CairoCanvas>(*api, width, height) : nullptr;
}

#else
bool available() { return false; }
std::unique_ptr<Canvas> png_canvas(int, int) { return nullptr; }
#endif

}  // namespace plot
}  // namespace cuspidal
