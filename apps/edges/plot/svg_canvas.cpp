// plot's SVG writer: plain SVG 1.1 with text kept as <text> (searchable, no font embedded),
// deterministic output, no library needed.
#include <cstdio>
#include <sstream>

#include "apps/edges/plot/canvas.hpp"

namespace cuspidal {
namespace plot {
namespace {

const char* kFamily = "DejaVu Sans, Helvetica, Arial, sans-serif";

// Two decimals, trailing zeros dropped: a hundredth of a pixel is below what any viewer shows.
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  std::string s = b;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string rgb(const Rgb& c) {
  char b[32];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", int(c.r * 255 + 0.5), int(c.g * 255 + 0.5), int(c.b * 255 + 0.5));
  return b;
}

std::string escaped(const std::string& s) {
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

std::string stroke_attrs(const Stroke& s) {
  return " stroke=\"" + rgb(s.color) + "\" stroke-width=\"" + num(s.width) + "\"" +
         (s.dashed ? " stroke-dasharray=\"5,4\"" : "");
}

std::string paint_attrs(const Rgb* fill, const Stroke* stroke) {
  return std::string(" fill=\"") + (fill ? rgb(*fill) : "none") + "\"" + (stroke ? stroke_attrs(*stroke) : "");
}

class SvgCanvas : public Canvas {
 public:
  SvgCanvas(int w, int h) {
    o_ << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w
       << "\" height=\"" << h << "\" viewBox=\"0 0 " << w << " " << h << "\" font-family=\"" << kFamily
       << "\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
  }
  void polyline(const std::vector<std::pair<double, double>>& p, const Stroke& s) override {
    if (p.empty()) return;
    o_ << "<path d=\"M" << num(p[0].first) << " " << num(p[0].second);
    for (size_t i = 1; i < p.size(); ++i) o_ << (i == 1 ? "L" : " ") << num(p[i].first) << " " << num(p[i].second);
    o_ << "\" fill=\"none\"" << stroke_attrs(s) << "/>\n";
  }
  void moving_polyline(const std::vector<std::vector<std::pair<double, double>>>& frames, const Stroke& s,
                       const Rgb* fill, double fill_opacity, double seconds) override {
    if (frames.empty() || frames[0].empty()) return;
    auto d = [&](const std::vector<std::pair<double, double>>& p) {
      std::string o = "M" + num(p[0].first) + " " + num(p[0].second);
      for (size_t i = 1; i < p.size(); ++i) o += (i == 1 ? "L" : " ") + num(p[i].first) + " " + num(p[i].second);
      return fill ? o + "Z" : o;
    };
    o_ << "<path d=\"" << d(frames[0]) << "\"" << paint_attrs(fill, &s);
    if (fill && fill_opacity < 1) o_ << " fill-opacity=\"" << num(fill_opacity) << "\"";
    if (frames.size() < 2) {
      o_ << "/>\n";
      return;
    }
    o_ << "><animate attributeName=\"d\" dur=\"" << num(seconds) << "s\" repeatCount=\"indefinite\" values=\"";
    for (size_t i = 0; i < frames.size(); ++i) o_ << (i ? ";" : "") << d(frames[i]);
    o_ << "\"/></path>\n";
  }
  void circle(double x, double y, double r, const Rgb* fill, const Stroke* stroke) override {
    o_ << "<circle cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"" << num(r) << "\"" << paint_attrs(fill, stroke)
       << "/>\n";
  }
  void rect(double x, double y, double w, double h, const Rgb* fill, const Stroke* stroke) override {
    o_ << "<rect x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\"" << num(w) << "\" height=\"" << num(h)
       << "\"" << paint_attrs(fill, stroke) << "/>\n";
  }
  void text(double x, double y, const std::string& s, const Font& f, const Rgb& c, double ax, double ay,
            bool upright) override {
    // The anchor becomes a baseline point: the ink of digits and capitals is about 0.72 em high.
    const double base = (1 - ay) * 0.72 * f.size;
    const char* anchor = ax < 0.25 ? "start" : ax > 0.75 ? "end" : "middle";
    o_ << "<text";
    if (upright) o_ << " x=\"" << num(x) << "\" y=\"" << num(y + base) << "\"";
    else o_ << " transform=\"translate(" << num(x) << " " << num(y) << ") rotate(-90)\" y=\"" << num(base) << "\"";
    o_ << " font-size=\"" << num(f.size) << "\" text-anchor=\"" << anchor << "\" fill=\"" << rgb(c) << "\""
       << (f.bold ? " font-weight=\"bold\"" : "") << ">" << escaped(s) << "</text>\n";
  }
  double text_width(const std::string& s, const Font& f) override {
    // No font metrics here: an average advance of 0.6 em (0.66 bold) per character, on the wide side.
    size_t chars = 0;
    for (unsigned char ch : s) chars += (ch & 0xc0) != 0x80;  // UTF-8 lead bytes
    return chars * f.size * (f.bold ? 0.66 : 0.6);
  }
  void push_clip(double x, double y, double w, double h) override {
    const std::string id = "clip" + std::to_string(++clips_);
    o_ << "<clipPath id=\"" << id << "\"><rect x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\"" << num(w)
       << "\" height=\"" << num(h) << "\"/></clipPath>\n<g clip-path=\"url(#" << id << ")\">\n";
  }
  void push_offset(double dx, double dy) override {
    o_ << "<g transform=\"translate(" << num(dx) << " " << num(dy) << ")\">\n";
  }
  void pop() override { o_ << "</g>\n"; }
  bool encode(std::string* bytes, std::string*) override {
    *bytes = o_.str() + "</svg>\n";
    return true;
  }

 private:
  std::ostringstream o_;
  int clips_ = 0;
};

}  // namespace

std::unique_ptr<Canvas> svg_canvas(int width, int height) { return std::make_unique<SvgCanvas>(width, height); }

}  // namespace plot
}  // namespace cuspidal
