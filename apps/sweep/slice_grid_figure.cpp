// `sweep --grid FILE --at L1,...`: a grid of slice figures in the manner of the paper's Fig. 4,
// one joint-space figure (L2, L3) per slice with its singular curves, certified cusps and the
// number of assembly modes of each region, made by the curves code (apps/curves/curves_product.hpp)
// and composed here: PNG tiles painted on one Cairo surface, or SVG tiles nested in one SVG
// (their ids prefixed per tile, since Cairo names glyphs and clips the same way in every file).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "apps/curves/curves_product.hpp"
#include "apps/plot/plot.hpp"
#include "apps/sweep/sweep.hpp"
#include "apps/sweep/sweep_figures.hpp"

#ifdef CUSPIDAL_HAVE_CAIRO
#include <cairo.h>
#endif

namespace cuspidal {
namespace {

constexpr int kTile = 560, kHeader = 56;

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  size_t pos = 0;
  while ((pos = s.find(from, pos)) != std::string::npos) {
    s.replace(pos, from.size(), to);
    pos += to.size();
  }
  return s;
}

// The body of one SVG document (between its root tag and </svg>), ids prefixed.
bool svg_body(const std::string& path, const std::string& prefix, std::string* body) {
  std::ifstream f(path);
  if (!f) return false;
  std::stringstream ss;
  ss << f.rdbuf();
  std::string s = ss.str();
  const size_t root = s.find("<svg");
  if (root == std::string::npos) return false;
  const size_t open_end = s.find('>', root);
  const size_t close = s.rfind("</svg>");
  if (open_end == std::string::npos || close == std::string::npos || close < open_end) return false;
  s = s.substr(open_end + 1, close - open_end - 1);
  s = replace_all(s, "id=\"", "id=\"" + prefix);
  s = replace_all(s, "url(#", "url(#" + prefix);
  s = replace_all(s, "href=\"#", "href=\"#" + prefix);
  *body = s;
  return true;
}

std::string esc(const std::string& s) {
  return replace_all(replace_all(replace_all(s, "&", "&amp;"), "<", "&lt;"), ">", "&gt;");
}

}  // namespace

bool sweep_grid_figure(const Geometry& g, const std::string& geometry_spec, const std::vector<mpq_class>& L1,
                       const std::string& path, std::string* why) {
  const bool png = path.size() > 4 && (path.substr(path.size() - 4) == ".png" || path.substr(path.size() - 4) == ".PNG");
  const bool svg = path.size() > 4 && (path.substr(path.size() - 4) == ".svg" || path.substr(path.size() - 4) == ".SVG");
  if (!png && !svg) {
    *why = "expected a file name ending in .svg or .png: " + path;
    return false;
  }
  if (!plot::available()) {
    *why = "the slice figures need Cairo, which this build does not have";
    return false;
  }
  char dir_template[] = "/tmp/cuspidal-grid-XXXXXX";
  const char* dir = mkdtemp(dir_template);
  if (!dir) {
    *why = "cannot create a temporary directory";
    return false;
  }
  const std::string format = png ? "png" : "svg";
  std::vector<std::string> tiles;
  bool ok = true;
  for (size_t i = 0; i < L1.size() && ok; ++i) {
    CurvesRequest req;
    req.geometry_spec = geometry_spec;
    req.L1_text = sweep_number(L1[i]);
    req.pose = false;
    req.joint = true;
    req.width = req.height = kTile;
    req.grid = 300;
    CurvesProduct p;
    try {
      p = make_curves(g, L1[i], req);
    } catch (const std::exception& e) {
      *why = "slice L1 = " + req.L1_text + ": " + e.what();
      ok = false;
      break;
    }
    plot::Figure f = joint_figure(g, req, p);
    f.title = "L1 = " + req.L1_text + ": " + std::to_string(p.cusps.count()) + " cusp" +
              (p.cusps.count() == 1 ? "" : "s") + (p.cusps.certified ? "" : " (uncertified)");
    f.subtitle = "";
    const std::string tile = std::string(dir) + "/tile" + std::to_string(i) + "." + format;
    if (!plot::render(f, tile, format, why)) ok = false;
    tiles.push_back(tile);
  }
  const int n = int(tiles.size());
  const int cols = n <= 4 ? std::max(1, n) : n <= 6 ? 3 : 4;
  const int rows = (n + cols - 1) / cols;
  const int W = cols * kTile, H = kHeader + rows * kTile;
  const auto& t = g.input().text;
  const std::string title = "Singular curves and cusps in slices L1 = const of " + geometry_spec + " (A2 = (" + t[0] +
                            ", 0), A3 = (" + t[1] + ", " + t[2] + "), d = " + t[3] + ", " + t[4] + ", " + t[5] +
                            "); numbers: assembly modes";
  if (ok && svg) {
    std::ostringstream o;
    o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
         "xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\""
      << W << "px\" height=\"" << H << "px\" viewBox=\"0 0 " << W << " " << H << "\" version=\"1.1\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << W / 2 << "\" y=\"34\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"20\" "
         "font-weight=\"bold\" text-anchor=\"middle\">"
      << esc(title) << "</text>\n";
    for (int i = 0; i < n && ok; ++i) {
      std::string body;
      if (!svg_body(tiles[i], "t" + std::to_string(i) + "-", &body)) {
        *why = "cannot read the tile " + tiles[i];
        ok = false;
        break;
      }
      o << "<svg x=\"" << (i % cols) * kTile << "\" y=\"" << kHeader + (i / cols) * kTile << "\" width=\"" << kTile
        << "\" height=\"" << kTile << "\" viewBox=\"0 0 " << kTile << " " << kTile << "\">\n"
        << body << "</svg>\n";
    }
    o << "</svg>\n";
    if (ok) {
      std::ofstream f(path);
      f << o.str();
      if (!f) {
        *why = "cannot write " + path;
        ok = false;
      }
    }
  }
#ifdef CUSPIDAL_HAVE_CAIRO
  if (ok && png) {
    cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
    cairo_t* cr = cairo_create(surf);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
    cairo_set_font_size(cr, 20);
    cairo_text_extents_t e;
    cairo_text_extents(cr, title.c_str(), &e);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, (W - e.x_advance) / 2, 34);
    cairo_show_text(cr, title.c_str());
    for (int i = 0; i < n && ok; ++i) {
      cairo_surface_t* tile = cairo_image_surface_create_from_png(tiles[i].c_str());
      if (cairo_surface_status(tile) != CAIRO_STATUS_SUCCESS) {
        *why = "cannot read the tile " + tiles[i];
        ok = false;
      } else {
        cairo_set_source_surface(cr, tile, (i % cols) * kTile, kHeader + (i / cols) * kTile);
        cairo_paint(cr);
      }
      cairo_surface_destroy(tile);
    }
    cairo_destroy(cr);
    if (ok && cairo_surface_write_to_png(surf, path.c_str()) != CAIRO_STATUS_SUCCESS) {
      *why = "cannot write " + path;
      ok = false;
    }
    cairo_surface_destroy(surf);
  }
#endif
  for (const auto& tile : tiles) std::remove(tile.c_str());
  rmdir(dir);
  return ok;
}

}  // namespace cuspidal
