// The outputs of `path`: JSON, the figure (the joint loop over the singular curves of the slice,
// the platform's motion in the plane) and the animated SVG of the motion, both drawn by the plot
// back end (apps/edges/plot).
#pragma once
#include <string>

#include "apps/edges/io/json.hpp"
#include "apps/analyses/path/path_planner.hpp"

namespace cuspidal {

// A certified lower bound as text: rounded down to 4 significant digits, in scientific notation
// below 1e-4 ("2.359e-7"), exact (a decimal that is <= x); "0" only for 0.
std::string format_lower_bound(double x);

void write_path_json(json::Writer& w, const Geometry& g, const PathRequest& req, const PathResult& r);

// FILE.svg or FILE.png (plot::format_of); false with *error when it cannot be written.
bool write_path_figure(const Geometry& g, const PathRequest& req, const PathResult& r, const std::string& path,
                       std::string* error);
// FILE.svg animated (a FILE.png holds its first frame).
bool write_path_animation(const Geometry& g, const PathRequest& req, const PathResult& r, const std::string& path,
                          std::string* error);

}  // namespace cuspidal
