#include "engine/hopper.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace clogmap::engine {

Hopper make_hopper(const HopperParams& p) {
  Hopper h{};
  h.orifice_m = p.orifice_m;
  h.top_width_m = p.top_width_m;
  h.half_angle_rad = 0.5 * p.included_angle_deg * std::numbers::pi / 180.0;
  h.y_orifice_m = p.throat_length_m;
  h.y_cone_top_m = h.y_orifice_m + 0.5 * (p.top_width_m - p.orifice_m) / std::tan(h.half_angle_rad);
  h.y_top_m = h.y_orifice_m + p.height_m;
  h.y_removal_m = h.y_exit_m - p.throat_length_m;
  h.y_mid_throat_m = 0.5 * (h.y_exit_m + h.y_orifice_m);
  const double w = 0.5 * p.top_width_m, d = 0.5 * p.orifice_m;
  for (const double side : {-1.0, 1.0}) {
    // Polyline from the top down: reservoir wall, converging wall, throat wall.
    const double xs[4] = {side * w, side * w, side * d, side * d};
    const double ys[4] = {h.y_top_m, h.y_cone_top_m, h.y_orifice_m, h.y_exit_m};
    for (int k = 0; k < 3; ++k) h.walls.push_back({xs[k], ys[k], xs[k + 1], ys[k + 1], true, k == 2});
  }
  h.plug_index = static_cast<int>(h.walls.size());
  h.walls.push_back({-d, h.y_exit_m, d, h.y_exit_m, true, true});
  return h;
}

double Hopper::half_width_at(double y) const {
  if (y <= y_orifice_m) return 0.5 * orifice_m;
  if (y >= y_cone_top_m) return 0.5 * top_width_m;
  return 0.5 * orifice_m + (y - y_orifice_m) * std::tan(half_angle_rad);
}

double Hopper::area_below(double y) const {
  if (y <= y_exit_m) return 0.0;
  const double throat = orifice_m * (std::min(y, y_orifice_m) - y_exit_m);
  if (y <= y_orifice_m) return throat;
  const double yc = std::min(y, y_cone_top_m);
  const double cone = (half_width_at(y_orifice_m) + half_width_at(yc)) * (yc - y_orifice_m);
  const double reservoir = y > y_cone_top_m ? top_width_m * (y - y_cone_top_m) : 0.0;
  return throat + cone + reservoir;
}

}  // namespace clogmap::engine
