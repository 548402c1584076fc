#include "apps/edges/plot/ticks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cuspidal {
namespace plot {

std::vector<double> nice_ticks(double lo, double hi, int target, bool integer) {
  std::vector<double> t;
  if (!(hi > lo) || target < 1) return t;
  // A count axis must not get ticks between integers.
  const double raw = integer ? std::max(1.0, (hi - lo) / target) : (hi - lo) / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * p;
  for (double m : {1.0, 2.0, 2.5, 5.0})
    if (m * p >= raw && !(integer && m * p != std::floor(m * p))) {
      step = m * p;
      break;
    }
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) t.push_back(std::fabs(v) < 1e-12 * step ? 0 : v);
  return t;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// As many decimals as the step needs, and a true minus sign.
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

}  // namespace

std::vector<Tick> axis_ticks(const Axis& a, double lo, double hi, int target) {
  std::vector<Tick> t;
  if (!a.fixed_ticks.empty()) {
    for (const auto& f : a.fixed_ticks)
      if (f.first >= lo - 1e-12 && f.first <= hi + 1e-12) t.push_back({f.first, f.second});
    return t;
  }
  if (a.pi_ticks) {
    for (int k = int(std::ceil(lo / (kPi / 2) - 1e-9)); k * kPi / 2 <= hi + 1e-9; ++k) t.push_back({k * kPi / 2, pi_label(k)});
    return t;
  }
  const auto v = nice_ticks(lo, hi, target, a.integer);
  const double step = v.size() > 1 ? v[1] - v[0] : 1;
  for (double x : v) t.push_back({x, tick_label(x, step)});
  return t;
}

}  // namespace plot
}  // namespace cuspidal
