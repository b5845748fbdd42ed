// Line-segment walls and the disk-segment distance that lists wall contacts (the closest point
// itself is contact.hpp's wall_offset).
#pragma once

#include <cmath>

#include "engine/contact.hpp"

namespace clogmap::engine {

struct Segment {
  double ax, ay, bx, by;  // end points [m]
  // A vertex shared by two segments of a polyline belongs to one of them, so that a disk at
  // a convex corner feels one contact, not two.
  bool owns_a = true, owns_b = true;
};

struct WallProximity {
  bool valid;         // false when the closest point is a vertex this segment does not own
  double distance_m;  // from the disk centre to the closest point
  double nx, ny;      // unit vector from the closest point to the centre
};

inline WallProximity wall_proximity(const Segment& s, double px, double py) noexcept {
  const double ex = s.bx - s.ax, ey = s.by - s.ay;
  const WallOffset o = wall_offset(s.ax, s.ay, ex, ey, ex * ex + ey * ey, s.owns_a, s.owns_b, px, py);
  const double d = std::sqrt(o.dx_m * o.dx_m + o.dy_m * o.dy_m);
  const double inv = d > 0 ? 1.0 / d : 0.0;
  return {o.counted, d, o.dx_m * inv, o.dy_m * inv};
}

}  // namespace clogmap::engine
