// Line-segment walls and the disk-segment distance used by wall contacts.
#pragma once

#include <cmath>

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

// The centre (px, py) minus the closest point of the segment from a along e = b - a, |e|^2 =
// length_sq; `valid` false when that point is an end vertex the segment does not own.
struct WallOffset {
  bool valid;
  double dx_m, dy_m;
};
inline WallOffset wall_offset(double ax, double ay, double ex, double ey, double length_sq, bool owns_a, bool owns_b,
                              double px, double py) noexcept {
  const double t_line = ((px - ax) * ex + (py - ay) * ey) / length_sq;
  const bool before = t_line <= 0.0, after = t_line >= 1.0;
  const double t = before ? 0.0 : after ? 1.0 : t_line;
  return {before ? owns_a : after ? owns_b : true, px - (ax + t * ex), py - (ay + t * ey)};
}

inline WallProximity wall_proximity(const Segment& s, double px, double py) noexcept {
  const double ex = s.bx - s.ax, ey = s.by - s.ay;
  const WallOffset o = wall_offset(s.ax, s.ay, ex, ey, ex * ex + ey * ey, s.owns_a, s.owns_b, px, py);
  const double d = std::sqrt(o.dx_m * o.dx_m + o.dy_m * o.dy_m);
  const double inv = d > 0 ? 1.0 / d : 0.0;
  return {o.valid, d, o.dx_m * inv, o.dy_m * inv};
}

}  // namespace clogmap::engine
