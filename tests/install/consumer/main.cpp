// Computes the certified cusps of the paper's slice through the installed engine and prints
// their number and whether they are certified ("6 certified").
#include <iostream>

#include "apps/analyses/engine/cusp_engine.hpp"
#include "apps/edges/io/geometry_input.hpp"

int main() {
  const cuspidal::Geometry g = cuspidal::resolve_geometry("15.91,0,10,17.04,16.54,20.84");
  const cuspidal::CuspReport r = cuspidal::compute_cusps(g, mpq_class(1498, 100), "14.98", cuspidal::CuspOptions{});
  std::cout << r.count() << (r.certified ? " certified" : " uncertified") << "\n";
  return r.certified ? 0 : 1;
}
