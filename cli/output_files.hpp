// LAMMPS text dumps of the CLI's snapshots (files are written with sweep::write_file_atomic).
#pragma once

#include <string>

#include "engine/result.hpp"

namespace clogmap::cli {

// LAMMPS text dump (ITEM: ATOMS id type radius x y z vx vy vz, z = 0) that OVITO reads.
std::string lammps_dump(const engine::Snapshot& snapshot, double x_lo, double x_hi, double y_lo, double y_hi);

}  // namespace clogmap::cli
