// Tick positions and their labels for an axis of a plot::Figure.
#pragma once
#include <string>
#include <vector>

#include "apps/edges/plot/plot.hpp"

namespace cuspidal {
namespace plot {

struct Tick {
  double v;
  std::string label;
};

// About `target` ticks of the axis over [lo, hi]: plot::nice_ticks, or multiples of pi/2.
std::vector<Tick> axis_ticks(const Axis& a, double lo, double hi, int target);

}  // namespace plot
}  // namespace cuspidal
