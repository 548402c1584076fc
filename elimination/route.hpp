// The two formulations of the cusp condition on a slice (docs/method.md):
//  - Paper: L1 L2 L3 Eq. 6 and Eq. 11 (triple coalescence through adj(J));
//  - Whitney: det dF and grad(det dF) . k of the pose map F = (L2^2, L3^2) (flat platforms).
#pragma once
#include <optional>
#include <string>

namespace cuspidal {

enum class Route { Paper, Whitney };
// What the user asks for: Auto is the paper's route unless the platform is flat.
enum class RouteChoice { Auto, Paper, Whitney };

// The route a choice leads to: a flat platform always takes Whitney's (Eq. 11 is void there),
// for the slice engine and the classification over L1 alike.
inline Route route_for(RouteChoice choice, bool flat_platform) {
  return flat_platform || choice == RouteChoice::Whitney ? Route::Whitney : Route::Paper;
}

// The display name written in reports ("paper-eq6-eq11", "whitney-pose-map").
inline const char* route_name(Route r) { return r == Route::Paper ? "paper-eq6-eq11" : "whitney-pose-map"; }
inline const char* route_choice_name(RouteChoice r) {
  return r == RouteChoice::Auto ? "auto" : r == RouteChoice::Paper ? "paper" : "whitney";
}
// "auto", "paper" or "whitney"; nullopt otherwise.
inline std::optional<RouteChoice> parse_route_choice(const std::string& text) {
  for (RouteChoice r : {RouteChoice::Auto, RouteChoice::Paper, RouteChoice::Whitney})
    if (text == route_choice_name(r)) return r;
  return std::nullopt;
}

}  // namespace cuspidal
