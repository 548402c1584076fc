// The sweep's figures: the count chart and a grid of slice figures.
#pragma once
#include <string>
#include <vector>

#include "apps/edges/plot/plot.hpp"
#include "apps/analyses/sweep/sweep.hpp"

namespace cuspidal {

// Count against L1, transitions marked, as a figure.
plot::Figure count_chart(const SweepResult& r, const std::string& title);
// The count chart written to `path`: SVG always; PNG when built with Cairo. False with *why
// when the format is not available or the file cannot be written.
bool plot_sweep(const SweepResult& r, const std::string& title, const std::string& path, std::string* why);

struct Classification;
// The count chart of a classification over L1 on a warped axis (every window visible), to `path`.
plot::Figure classification_chart(const Classification& c, const std::string& title);
bool plot_classification(const Classification& c, const std::string& title, const std::string& path,
                         std::string* why);

// A grid of slice figures (joint space, like the paper's Fig. 4), one per L1, made by the curves
// code; SVG or PNG by extension (PNG needs Cairo). False with *why when it cannot.
bool sweep_grid_figure(const Geometry& g, const std::string& geometry_spec, const std::vector<mpq_class>& L1,
                       const std::string& path, std::string* why);

}  // namespace cuspidal
