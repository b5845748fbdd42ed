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

inline WallProximity wall_proximity(const Segment& s, double px, double py) noexcept {
  const double ex = s.bx - s.ax, ey = s.by - s.ay;
  const double length_sq = ex * ex + ey * ey;
  double t = ((px - s.ax) * ex + (py - s.ay) * ey) / length_sq;
  bool valid = true;
  if (t <= 0.0) {
    t = 0.0;
    valid = s.owns_a;
  } else if (t >= 1.0) {
    t = 1.0;
    valid = s.owns_b;
  }
  const double dx = px - (s.ax + t * ex), dy = py - (s.ay + t * ey);
  const double d = std::sqrt(dx * dx + dy * dy);
  const double inv = d > 0 ? 1.0 / d : 0.0;
  return {valid, d, dx * inv, dy * inv};
}

}  // namespace clogmap::engine
