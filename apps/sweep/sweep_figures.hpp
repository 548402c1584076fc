// The sweep's figures: the count chart and a grid of slice figures.
#pragma once
#include <string>
#include <vector>

#include "apps/sweep/sweep.hpp"

namespace cuspidal {

// Count against L1, transitions marked. SVG always; PNG when built with Cairo. Returns false
// with *why when the format is not available.
bool plot_sweep(const SweepResult& r, const std::string& title, const std::string& path, std::string* why);
std::string sweep_svg(const SweepResult& r, const std::string& title);

// A grid of slice figures (joint space, like the paper's Fig. 4), one per L1, made by the curves
// code; SVG or PNG by extension. False with *why when it cannot.
bool sweep_grid_figure(const Geometry& g, const std::string& geometry_spec, const std::vector<mpq_class>& L1,
                       const std::string& path, std::string* why);

}  // namespace cuspidal
