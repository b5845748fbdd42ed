// File output of the CLI: atomic writes (temp name + rename) and LAMMPS text dumps.
#pragma once

#include <functional>
#include <string>

#include "engine/result.hpp"

namespace clogmap::cli {

// Writes `text` to `path` through a temporary file and a rename, so readers never see half.
void write_file_atomic(const std::string& path, const std::string& text);

// LAMMPS text dump (ITEM: ATOMS id type radius x y z vx vy vz, z = 0) that OVITO reads.
std::string lammps_dump(const engine::Snapshot& snapshot, double x_lo, double x_hi, double y_lo, double y_hi);

// Standard error handling of a subcommand: runs `body`, maps InputError and
// std::invalid_argument to exit 2, other failures to 1, printing one line each.
int guarded(const char* command, const std::function<int()>& body);

}  // namespace clogmap::cli
