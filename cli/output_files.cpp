#include "cli/output_files.hpp"

#include <sstream>

namespace clogmap::cli {

std::string lammps_dump(const engine::Snapshot& s, double x_lo, double x_hi, double y_lo, double y_hi) {
  std::ostringstream out;
  out.precision(17);
  out << "ITEM: TIMESTEP\n" << s.step << "\nITEM: NUMBER OF ATOMS\n" << s.particles.size()
      << "\nITEM: BOX BOUNDS ff ff pp\n"
      << x_lo << ' ' << x_hi << '\n' << y_lo << ' ' << y_hi << "\n-0.5 0.5\n"
      << "ITEM: ATOMS id type radius x y z vx vy vz\n";
  for (const auto& p : s.particles)
    out << p.id + 1 << " 1 " << p.radius_m << ' ' << p.x_m << ' ' << p.y_m << " 0 " << p.vx_m_per_s << ' '
        << p.vy_m_per_s << " 0\n";
  return out.str();
}

}  // namespace clogmap::cli
