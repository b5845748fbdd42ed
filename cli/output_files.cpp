#include "cli/output_files.hpp"

#include <sstream>
#include <stdexcept>

#include "config/material_label.hpp"
#include "config/run_config_json.hpp"
#include "engine/material.hpp"

#include "sweep/journal.hpp"

namespace clogmap::cli {

std::string lammps_dump(const engine::Snapshot& s, double time_s, double x_lo, double x_hi, double y_lo,
                        double y_hi) {
  std::ostringstream out;
  out.precision(17);
  out << "ITEM: TIME\n" << time_s << "\nITEM: TIMESTEP\n" << s.step << "\nITEM: NUMBER OF ATOMS\n" << s.particles.size()
      << "\nITEM: BOX BOUNDS ff ff pp\n"
      << x_lo << ' ' << x_hi << '\n' << y_lo << ' ' << y_hi << "\n-0.5 0.5\n"
      << "ITEM: ATOMS id type radius x y z vx vy vz\n";
  for (const auto& p : s.particles)
    out << p.id + 1 << " 1 " << p.radius_m << ' ' << p.x_m << ' ' << p.y_m << " 0 " << p.vx_m_per_s << ' '
        << p.vy_m_per_s << " 0\n";
  return out.str();
}

std::size_t write_snapshots(const std::string& dir, const engine::RunConfig& config, const engine::RunResult& result,
                            const nlohmann::json& resolved) {
  const engine::Hopper hopper = engine::make_hopper(config.hopper);
  const double half = 0.5 * hopper.top_width_m;
  // Plug removal is t = 0, as for every time in the result JSON.
  double t0 = 0;
  for (const auto& s : result.snapshots)
    if (s.label == "plug_removal") t0 = s.time_s;
  config::json walls = config::json::array(), frames = config::json::array();
  for (std::size_t w = 0; w < hopper.walls.size(); ++w)
    if (static_cast<int>(w) != hopper.plug_index) {
      const engine::Segment& s = hopper.walls[w];
      walls.push_back({s.ax, s.ay, s.bx, s.by});
    }
  const engine::Segment& plug = hopper.walls[static_cast<std::size_t>(hopper.plug_index)];
  for (const auto& s : result.snapshots) {
    const std::string file = s.label + ".lammpstrj";
    sweep::write_file_atomic(dir + "/" + file, lammps_dump(s, s.time_s - t0, -half, half, hopper.y_removal_m, hopper.y_top_m));
    frames.push_back({{"file", file}, {"label", s.label}, {"time_s", s.time_s - t0}, {"step", s.step},
                      {"particles", s.particles.size()}, {"plug_in", s.label == "plug_removal"}});
  }
  const config::json sidecar = {
      {"format", "clogmap-snapshots 1"},
      {"about", "walls and physics of the LAMMPS dumps in this folder; times since plug removal"},
      {"gravity_G", config.gravity_G},
      {"gravity_m_per_s2", engine::gravity_m_per_s2(config)},
      {"cohesion_N_per_m", engine::derive_material(config).cohesion_N_per_m},
      {"density_kg_m3", config.particles.density_kg_m3},
      {"orifice_m", config.hopper.orifice_m},
      {"preset", config.preset},
      {"material", config::describe_material(resolved)},
      {"n_particles", config.particles.count},
      {"seed", config.seed},
      {"status", engine::to_string(result.status)},
      {"walls_m", walls},
      {"plug_m", {plug.ax, plug.ay, plug.bx, plug.by}},
      {"y_exit_m", hopper.y_exit_m},
      {"frames", frames},
  };
  sweep::write_file_atomic(dir + "/snapshots.json", sidecar.dump(1) + "\n");
  return result.snapshots.size();
}

}  // namespace clogmap::cli
