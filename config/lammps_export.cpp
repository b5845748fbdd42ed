#include "config/lammps_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "config/run_config_json.hpp"
#include "engine/discharge.hpp"
#include "engine/fill.hpp"
#include "engine/material.hpp"

namespace clogmap::config {
namespace {

// Shortest text that reads back to the same double (LAMMPS parses with strtod).
std::string num(double v) {
  char buf[32];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

// Converging walls start this far below the orifice, so that at the convex orifice corner the
// throat wall's corner lies strictly inside the converging wall's solid and the `intersect`
// region keeps one contact there, as clogmap does (its throat segment owns the vertex). With
// the corners exactly shared LAMMPS drops both contacts and disks leak through the corner.
constexpr double kCornerOverlap_m = 1e-8;

struct WallSolids {
  std::string regions;  // region commands, one solid per wall segment
  std::vector<std::string> names;
};

// Each clogmap wall segment becomes a solid slab (side out) whose face is the segment; the
// hopper interior is their `intersect`. (A `union ... side out` would be the obvious choice,
// but in LAMMPS 29Sep2021 it leaves the contact curvature radius unset and gives NaN forces.)
WallSolids wall_solids(const engine::Hopper& h) {
  const double w = 0.5 * h.top_width_m, d = 0.5 * h.orifice_m;
  const double thick = 0.1 * h.top_width_m;       // far side never reached by a disk
  const double z_lo = -thick, z_hi = thick;       // 2D: z faces far beyond any contact
  const double slope = (w - d) / (h.y_cone_top_m - h.y_orifice_m);  // dx/dy of the converging wall
  const double cone_lo = h.y_orifice_m - kCornerOverlap_m;
  const double throat_hi = h.y_orifice_m - 0.5 * kCornerOverlap_m;
  WallSolids s;
  std::ostringstream out;
  auto block = [&](const std::string& name, double xlo, double xhi, double ylo, double yhi) {
    out << "region " << name << " block " << num(xlo) << ' ' << num(xhi) << ' ' << num(ylo) << ' ' << num(yhi) << ' '
        << num(z_lo) << ' ' << num(z_hi) << " side out units box\n";
    s.names.push_back(name);
  };
  // Right side: reservoir, converging (a parallelogram: region prism with xy tilt), throat.
  block("wall_right_reservoir", w, w + thick, h.y_cone_top_m, h.y_top_m);
  {
    const double xlo = d - slope * kCornerOverlap_m;
    const double tilt = w - xlo;
    out << "region wall_right_cone prism " << num(xlo) << ' ' << num(xlo + thick) << ' ' << num(cone_lo) << ' '
        << num(h.y_cone_top_m) << ' ' << num(z_lo) << ' ' << num(z_hi) << ' ' << num(tilt) << " 0 0 side out units box\n";
    s.names.push_back("wall_right_cone");
  }
  block("wall_right_throat", d, d + thick, h.y_exit_m, throat_hi);
  // Left side, mirrored: the prism's right face is the wall.
  block("wall_left_reservoir", -w - thick, -w, h.y_cone_top_m, h.y_top_m);
  {
    const double xhi = -d + slope * kCornerOverlap_m;
    const double tilt = -w - xhi;
    out << "region wall_left_cone prism " << num(xhi - thick) << ' ' << num(xhi) << ' ' << num(cone_lo) << ' '
        << num(h.y_cone_top_m) << ' ' << num(z_lo) << ' ' << num(z_hi) << ' ' << num(tilt) << " 0 0 side out units box\n";
    s.names.push_back("wall_left_cone");
  }
  block("wall_left_throat", -d - thick, -d, h.y_exit_m, throat_hi);
  s.regions = out.str();
  return s;
}

}  // namespace

LammpsPairStyle parse_lammps_pair_style(const std::string& text) {
  if (text == "auto") return LammpsPairStyle::automatic;
  if (text == "gran/hertz/history") return LammpsPairStyle::hertz_history;
  if (text == "granular") return LammpsPairStyle::granular;
  throw InputError("--pair-style", "must be auto, gran/hertz/history or granular, not '" + text + "'");
}

LammpsWalls parse_lammps_walls(const std::string& text) {
  if (text == "intersect") return LammpsWalls::intersect;
  if (text == "per-segment") return LammpsWalls::per_segment;
  throw InputError("--walls", "must be intersect or per-segment, not '" + text + "'");
}

double lammps_tsuji_alpha(double e) {
  // LAMMPS pair granular `damping tsuji` (pair_granular.cpp, 29Sep2021), verbatim.
  return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * e * e * e + 27.467 * std::pow(e, 4) -
         18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
}

double lammps_tsuji_coefficient_for_alpha(double alpha) {
  // The polynomial falls monotonically from 1.2728 at 0 to ~0 at 1: bisect.
  double lo = 0.0, hi = 1.0;
  if (alpha >= lammps_tsuji_alpha(lo)) return lo;
  if (alpha <= lammps_tsuji_alpha(hi)) return hi;
  for (int k = 0; k < 200 && hi - lo > 1e-16; ++k) {
    const double mid = 0.5 * (lo + hi);
    (lammps_tsuji_alpha(mid) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

LammpsExport export_lammps(const engine::RunConfig& config, const engine::Hopper& hopper,
                           const engine::Particles& p, const LammpsExportOptions& options) {
  const engine::SimulationSetup setup = engine::hopper_simulation_setup(config, hopper);
  const engine::DerivedMaterial& mat = setup.material;
  const engine::MaterialParams& m = config.material;
  const bool cohesive = mat.cohesion_N_per_m > 0 || mat.wall_cohesion_N_per_m > 0;
  const bool hertz_mode = config.damping.mode == engine::DampingMode::lammps_hertz_history;
  const bool total_cap = m.friction_cap == engine::FrictionCap::total_normal;

  LammpsPairStyle style = options.pair_style;
  if (style == LammpsPairStyle::automatic)
    style = hertz_mode && !cohesive ? LammpsPairStyle::hertz_history : LammpsPairStyle::granular;
  if (style == LammpsPairStyle::hertz_history) {
    if (!hertz_mode)
      throw InputError("damping.mode", "gran/hertz/history has only the m_eff gamma_n a damping: set "
                                       "damping.mode=lammps_hertz_history or use --pair-style granular");
    if (mat.cohesion_N_per_m > 0)
      throw InputError("material.cohesion_N_per_m", "gran/hertz/history has no cohesion: use --pair-style granular");
    if (m.cohesion_model == engine::CohesionModel::jkr)
      throw InputError("material.cohesion_model", "gran/hertz/history has no JKR: use --pair-style granular");
    if (m.rolling_resistance != engine::RollingModel::none)
      throw InputError("material.rolling_resistance",
                       "gran/hertz/history has no rolling resistance: use --pair-style granular");
    if (mat.wall_cohesion_N_per_m > 0)
      throw InputError("material.wall_cohesion_N_per_m",
                       "gran/hertz/history has no cohesion: use --pair-style granular");
  }

  LammpsExport ex;
  ex.pair_style = style == LammpsPairStyle::hertz_history ? "gran/hertz/history" : "granular";
  ex.dt_s = setup.dt_s;
  const double g = config.gravity_G * engine::kStandardGravity;
  const std::size_t n = p.size();
  // engine::run's cap after plug removal, from the disks present.
  const double max_time =
      n > 0 ? engine::estimate_drain(p, hopper, config.hopper.orifice_m, g, config.max_time_s).max_time_s : 0.0;
  ex.steps = options.steps > 0 ? options.steps : std::max<std::int64_t>(1, std::llround(max_time / ex.dt_s));
  const std::int64_t thermo =
      options.thermo_every > 0 ? options.thermo_every : std::max<std::int64_t>(1, ex.steps / 100);

  // ---- data file ----
  const double w = 0.5 * hopper.top_width_m, margin = 0.1 * hopper.top_width_m;
  const double x_lo = -w - 2 * margin, x_hi = w + 2 * margin;
  const double y_lo = hopper.y_removal_m, y_hi = hopper.y_top_m + margin;
  const double z_half = 0.5 * hopper.top_width_m;
  {
    std::ostringstream d;
    d << "LAMMPS data file: clogmap hopper state (atom_style sphere, 2D, SI units)"
      << (options.provenance.empty() ? "" : "; " + options.provenance) << "\n\n"
      << n << " atoms\n1 atom types\n\n"
      << num(x_lo) << ' ' << num(x_hi) << " xlo xhi\n"
      << num(y_lo) << ' ' << num(y_hi) << " ylo yhi\n"
      << num(-z_half) << ' ' << num(z_half) << " zlo zhi\n\n"
      << "Atoms # sphere\n\n";
    for (std::size_t i = 0; i < n; ++i)
      d << p.id[i] + 1 << " 1 " << num(2.0 * p.radius[i]) << ' ' << num(config.particles.density_kg_m3) << ' '
        << num(p.x[i]) << ' ' << num(p.y[i]) << " 0\n";
    d << "\nVelocities\n\n";
    for (std::size_t i = 0; i < n; ++i)
      d << p.id[i] + 1 << ' ' << num(p.vx[i]) << ' ' << num(p.vy[i]) << " 0 0 0 " << num(p.omega[i]) << '\n';
    ex.data_file = d.str();
  }

  // ---- contact law ----
  const double kn = mat.law.normal_stiffness_Pa, kt = mat.law.tangential_stiffness_Pa, mu = m.friction;
  const double nu = m.poisson_ratio, youngs = m.youngs_modulus_Pa;
  std::string pair_lines, wall_law;
  std::vector<std::string>& approx = ex.approximations;
  if (style == LammpsPairStyle::hertz_history) {
    const double gn = mat.gamma_n_per_m_s, gt = 0.5 * gn;
    const std::string args = num(kn) + ' ' + num(kt) + ' ' + num(gn) + ' ' + num(gt) + ' ' + num(mu) + " 1";
    pair_lines = "pair_style gran/hertz/history " + args + "\npair_coeff * *\n";
    wall_law = "hertz/history " + args;
    if (!total_cap)
      approx.push_back("Coulomb cap: gran/hertz/history caps |F_t| at mu |F_n| with the damping included; clogmap's "
                       "friction_cap=elastic_plus_cohesive caps at mu K_n a delta (same when damping is zero; "
                       "set material.friction_cap=total_normal for the exact law, or use --pair-style granular)");
    approx.push_back("Rotation in the contact: gran/hertz/history uses R_i (not R_i - delta/2) for the torque arm "
                     "and the rolling velocity, a relative difference delta/(2R) ~ 1e-4..1e-3");
    approx.push_back("Tangential spring: gran/hertz/history projects it onto the new tangent plane each step "
                     "(length shrinks by O(dtheta^2)); clogmap rotates it, keeping its length");
  } else {
    // Normal: dmt gives the Coulomb cap mu (K_n a delta + F_c) of clogmap's default cap exactly
    // (also at phi = 0); hertz/material gives mu |F_n total| = friction_cap total_normal.
    const bool jkr = m.cohesion_model == engine::CohesionModel::jkr;
    const bool use_hertz_material = total_cap && !cohesive && !jkr;
    if (total_cap && cohesive)
      approx.push_back("Coulomb cap: friction_cap=total_normal (mu |F_n|) has no pair granular equivalent with "
                       "cohesion; dmt caps at mu (K_n a delta + F_c)");
    // Damping: viscoelastic = eta_0 m_eff a (gran/hertz/history's); tsuji = alpha(eta_0) sqrt(m_eff k_n).
    std::string damping, eta;
    if (hertz_mode) {
      damping = "viscoelastic";
      eta = num(mat.gamma_n_per_m_s);
    } else {
      damping = "tsuji";
      const double coefficient = lammps_tsuji_coefficient_for_alpha(mat.tsuji_alpha);
      eta = num(coefficient);
      if (std::fabs(lammps_tsuji_alpha(coefficient) - mat.tsuji_alpha) > 1e-9 * mat.tsuji_alpha)
        approx.push_back("Tsuji damping: clogmap's alpha(e) = " + num(mat.tsuji_alpha) +
                         " is outside the range of LAMMPS's alpha polynomial; clamped to alpha = " +
                         num(lammps_tsuji_alpha(coefficient)));
    }
    // 4/3 E/(2(1-nu^2)) = K_n and 8 G_eff = K_t for like particles (pair granular's mixing).
    const auto normal = [&](double e_mod, double phi) {
      return use_hertz_material ? "hertz/material " + num(e_mod) + ' ' + eta + ' ' + num(nu)
                                : (jkr ? "jkr " : "dmt ") + num(e_mod) + ' ' + eta + ' ' + num(nu) + ' ' + num(0.5 * phi);
    };
    // rolling sds k_roll gamma_roll mu_roll: the same law (contact.hpp).
    const std::string rolling = m.rolling_resistance == engine::RollingModel::sds
                                    ? " rolling sds " + num(m.rolling_stiffness_N_per_m) + ' ' +
                                          num(m.rolling_damping_N_s_per_m) + ' ' + num(m.rolling_friction)
                                    : "";
    const std::string tangential =
        " tangential mindlin " + num(kt) + " 0.5 " + num(mu) + " damping " + damping + rolling;
    pair_lines = "pair_style granular\npair_coeff * * " + normal(youngs, mat.cohesion_N_per_m) + tangential + "\n";
    // fix wall/gran granular (29Sep2021) mixes a wall's modulus as E/(2(1-nu)), not E/(2(1-nu^2)):
    // measured, a 1+nu stiffer wall. E/(1+nu) restores K_n = clogmap's wall stiffness exactly.
    wall_law = "granular " + normal(youngs / (1.0 + nu), mat.wall_cohesion_N_per_m) + tangential;
    approx.push_back("Rolling velocity in the contact: pair granular uses R_i omega_i (clogmap (R_i - delta/2) "
                     "omega_i), a relative difference delta/(2R) ~ 1e-4..1e-3 in the tangential slip");
    approx.push_back("LAMMPS 29Sep2021 pair granular with tangential mindlin is not deterministic here: the same "
                     "oblique impact run twice gave two outcomes, one matching clogmap to 1e-3, the other not "
                     "(bench/lammps_contact_check.py part 4); gran/hertz/history is deterministic");
  }
  approx.push_back("Tangential springs at plug removal are not exported (a data file has no contact history): "
                   "LAMMPS starts every spring at zero");
  approx.push_back("Exits: clogmap removes disks below y = " + num(hopper.y_removal_m) +
                   " m every ~1 us; LAMMPS loses them at that box face at the next reneighbouring");
  if (options.walls == LammpsWalls::intersect)
    approx.push_back("Orifice corners: the converging walls extend 10 nm below the orifice so that LAMMPS's "
                     "intersect region keeps one corner contact, as clogmap");
  else
    approx.push_back("Orifice corners: one wall fix per segment, so a disk at the orifice corner can feel the "
                     "converging and the throat wall at once (clogmap: one contact there)");
  approx.push_back("Force summation order differs, so trajectories decorrelate after a while (granular flow is "
                   "chaotic): compare flow statistics, not particle paths");

  // ---- input script ----
  const WallSolids solids = wall_solids(hopper);
  std::ostringstream s;
  s << "# in.clogmap: a clogmap hopper state run in LAMMPS (written by clogmap export-lammps)\n";
  if (!options.provenance.empty()) s << "# " << options.provenance << "\n";
  s << "#\n"
       "# Run:  lmp -in in.clogmap [-var nsteps N]   (serial; OMP_NUM_THREADS=1 for one core)\n"
       "# State: " << n << " disks of the filled hopper at plug removal, atom_style sphere (3D sphere mass\n"
       "#   4/3 pi R^3 rho and inertia 2/5 m R^2, as clogmap), z = 0, fix enforce2d. The plug is not\n"
       "#   exported: it is removed at t = 0.\n"
       "#\n"
       "# Matches clogmap exactly (docs/model.md; checked with bench/lammps_contact_check.py):\n"
       "#   walls: the line segments of engine::make_hopper (reservoir, converging, throat), as solid\n"
       "#     slabs whose faces are the segments; particle-wall contacts use R_eff = R_i, m_eff = m_i\n"
       "#   dt = " << num(ex.dt_s) << " s, gravity " << num(g) << " m/s^2 along -y, velocity Verlet (fix nve/sphere)\n";
  if (style == LammpsPairStyle::hertz_history) {
    s << "#   normal force K_n a delta - m_eff gamma_n a v_n (gran/hertz/history: Kn, Kt are the moduli\n"
         "#     K_n = " << num(kn) << " Pa, K_t = " << num(kt) << " Pa; gamma_n = " << num(mat.gamma_n_per_m_s)
      << " 1/(m s), gamma_t = gamma_n/2)\n"
         "#   tangential spring K_t a s with history, dashpot eta_n/2, Coulomb mu = " << num(mu) << ", cap rescale rule\n";
  } else {
    s << "#   normal force K_n a delta (K_n = " << num(kn) << " Pa = 4/3 E/(2(1-nu^2)) from E, nu)\n"
      << (hertz_mode ? "#   damping m_eff gamma_n a v_n (damping viscoelastic, gamma_n = " + num(mat.gamma_n_per_m_s) + ")\n"
                     : "#   damping alpha(e) sqrt(m_eff K_n a) v_n with clogmap's exact alpha(e) = " + num(mat.tsuji_alpha) +
                           " (damping tsuji: its\n#     coefficient is chosen so that LAMMPS's alpha polynomial gives this "
                           "alpha, not e itself)\n")
      << (m.cohesion_model == engine::CohesionModel::jkr
              ? "#   JKR cohesion held to the pull-off distance, F_c = 1.5 pi phi R_eff = 3 pi gamma R_eff with gamma = phi/2 (phi = "
              : "#   DMT cohesion F_c = 2 pi phi R_eff = 4 pi gamma R_eff with gamma = phi/2 (phi = ")
      << num(mat.cohesion_N_per_m) << " N/m, walls " << num(mat.wall_cohesion_N_per_m) << " N/m)\n"
         "#   tangential mindlin: K_t a s (K_t = " << num(kt) << " Pa) with history kept at full length,\n"
         "#     dashpot eta_n/2, Coulomb mu = " << num(mu) << " with the cap and spring rescale of clogmap\n"
         "#   walls: fix wall/gran/region granular is given E/(1+nu) because it mixes a wall's modulus as\n"
         "#     E/(2(1-nu)) (measured in LAMMPS 29Sep2021); this gives the wall stiffness K_n of clogmap\n";
  }
  s << "#\n# Approximate:\n";
  for (const auto& a : approx) s << "#   - " << a << "\n";
  s << "#\n"
       "units si\n"
       "dimension 2\n"
       "atom_style sphere\n"
       "boundary f f p\n"
       "newton off\n"
       "comm_modify vel yes\n"
       "read_data " << options.data_file_name << "\n\n"
    << pair_lines
    << "neighbor " << num(setup.skin_m) << " bin\n"
       "neigh_modify delay 0 every 1 check yes\n"
       "timestep " << num(ex.dt_s) << "\n\n"
       "# Hopper walls: one solid per segment, the open hopper is the region outside all of them.\n"
    << solids.regions;
  if (options.walls == LammpsWalls::intersect) {
    s << "region hopper_walls intersect " << solids.names.size();
    for (const auto& name : solids.names) s << ' ' << name;
    s << "\nfix walls all wall/gran/region " << wall_law << " region hopper_walls\n\n";
  } else {
    // One fix per solid the pile can reach: the reservoir's only when a disk is above the cone top.
    double pile_top = hopper.y_exit_m;
    for (std::size_t i = 0; i < n; ++i) pile_top = std::max(pile_top, p.y[i] + p.radius[i]);
    s << "# One wall fix per segment the pile can touch (as a LAMMPS user would write it).\n";
    for (const auto& name : solids.names)
      if (name.find("reservoir") == std::string::npos || pile_top > hopper.y_cone_top_m)
        s << "fix " << name << " all wall/gran/region " << wall_law << " region " << name << "\n";
    s << "\n";
  }
  s << "fix gravity all gravity " << num(g) << " vector 0 -1 0\n"
       "fix integrate all nve/sphere\n"
       "fix twod all enforce2d\n\n"
       "# Disks leaving through the bottom face (y = " << num(hopper.y_removal_m) << " m) are lost, as clogmap removes them.\n"
       "thermo_style custom step time atoms ke\n"
       "thermo_modify lost ignore norm no flush yes\n"
       "thermo " << thermo << "\n"
       "# dump snap all custom " << thermo << " dump.lammpstrj id type radius x y z vx vy vz\n"
       "variable nsteps index " << ex.steps << "\n"
       "run ${nsteps}\n";
  ex.input_script = s.str();
  return ex;
}

}  // namespace clogmap::config
