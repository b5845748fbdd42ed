// `clogmap contact`: one binary collision with the engine's contact law and integrator, the
// calibration DEM users otherwise script by hand (restitution, contact time, capture speed).
#include <iostream>

#include "cli/commands.hpp"
#include "cli/output_files.hpp"
#include "config/run_config_json.hpp"
#include "engine/collision.hpp"
#include "engine/material.hpp"

namespace clogmap::cli {
namespace {

struct ContactArgs {
  double r1 = 0, r2 = 0, speed = 0, angle_deg = 0, dt = 0;
  bool wall = false, capture = false;
  std::string config_path;
  std::vector<std::string> sets;
};

int contact_command(const ContactArgs& a) {
  const config::json resolved = config::resolve_run_file(a.config_path, a.sets);
  const engine::RunConfig run_config = config::to_run_config(resolved);
  if (!(a.r1 > 0)) throw config::InputError("--r1", "must be > 0 (radius in m)");
  if (!a.wall && !(a.r2 > 0)) throw config::InputError("--r2", "must be > 0 (radius in m), or use --wall");
  if (!a.capture && !(a.speed > 0)) throw config::InputError("--speed", "must be > 0 (m/s)");
  if (a.angle_deg < 0 || a.angle_deg >= 90) throw config::InputError("--angle-deg", "must be in [0, 90)");
  engine::CollisionSpec spec{a.r1, a.r2, a.wall, a.speed, a.angle_deg, a.dt};
  const engine::DerivedMaterial material = engine::derive_material(run_config);
  config::json out = {{"r1_m", a.r1},
                      {"r2_m", a.wall ? config::json(nullptr) : config::json(a.r2)},
                      {"wall", a.wall},
                      {"angle_deg", a.angle_deg},
                      {"damping_mode", resolved["damping"]["mode"]},
                      {"tsuji_alpha", material.tsuji_alpha},
                      {"gamma_n_per_m_s", material.gamma_n_per_m_s},
                      {"cohesion_N_per_m", a.wall ? material.wall_cohesion_N_per_m : material.cohesion_N_per_m}};
  if (a.capture) {
    out["capture_speed_m_per_s"] = engine::capture_speed(run_config, spec);
  } else {
    const engine::CollisionResult r = engine::simulate_collision(run_config, spec);
    out.update({{"speed_m_per_s", a.speed},
                {"restitution", r.stuck ? config::json(nullptr) : config::json(r.restitution)},
                {"contact_time_s", r.stuck ? config::json(nullptr) : config::json(r.contact_time_s)},
                {"max_overlap_m", r.max_overlap_m},
                {"stuck", r.stuck},
                {"hertz_contact_time_s", r.hertz_contact_time_s},
                {"hertz_max_overlap_m", r.hertz_max_overlap_m},
                {"dt_s", r.dt_s}});
    if (a.angle_deg > 0)
      out["oblique"] = {{"tangential_velocity_ratio", r.tangential_ratio},
                        {"omega1_rad_per_s", r.omega1_rad_per_s},
                        {"omega2_rad_per_s", a.wall ? config::json(nullptr) : config::json(r.omega2_rad_per_s)}};
  }
  std::cout << out.dump(1) << '\n';
  return 0;
}

}  // namespace

void add_contact_command(CLI::App& app, int& exit_status) {
  auto a = std::make_shared<ContactArgs>();
  CLI::App* cmd = app.add_subcommand("contact", "Simulate one binary collision with the engine's contact law");
  cmd->add_option("--r1", a->r1, "Radius of disk 1 [m]")->required();
  auto* r2 = cmd->add_option("--r2", a->r2, "Radius of disk 2 [m]");
  auto* wall = cmd->add_flag("--wall", a->wall, "Disk 1 hits a flat wall instead of disk 2");
  r2->excludes(wall);
  cmd->add_option("--speed", a->speed, "Relative impact speed [m/s]");
  cmd->add_option("--angle-deg", a->angle_deg, "Impact angle from the normal [deg]");
  cmd->add_option("--dt", a->dt, "Time step [s] (default: Hertz contact time / 200)");
  cmd->add_flag("--capture-speed", a->capture, "Find the impact speed below which the pair sticks");
  cmd->add_option("--config", a->config_path, "Run config JSON for material and damping");
  cmd->add_option("--set", a->sets, "Override a config key by dotted path")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->allow_extra_args(false);
  cmd->callback([a, &exit_status] { exit_status = guarded("contact", [&] { return contact_command(*a); }); });
}

}  // namespace clogmap::cli
