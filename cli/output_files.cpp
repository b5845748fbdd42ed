#include "cli/output_files.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

#include "config/run_config_json.hpp"

namespace clogmap::cli {

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("write failed: " + tmp);
  }
  const int fd = ::open(tmp.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
  }
}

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

int guarded(const char* command, const std::function<int()>& body) {
  try {
    return body();
  } catch (const config::InputError& e) {
    std::cerr << "clogmap " << command << ": error: " << e.what() << '\n';
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "clogmap " << command << ": error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "clogmap " << command << ": failed: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace clogmap::cli
