#include "config/lammps_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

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

LammpsStop parse_lammps_stop(const std::string& text) {
  if (text == "steps") return LammpsStop::steps;
  if (text == "clog-rules") return LammpsStop::clog_rules;
  throw InputError("--stop", "must be steps or clog-rules, not '" + text + "'");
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

namespace {

// What every section of the export reads: the inputs and what follows from them.
struct ExportContext {
  const engine::RunConfig& config;
  const engine::Hopper& hopper;
  const engine::Particles& p;
  const LammpsExportOptions& options;
  engine::SimulationSetup setup;
  LammpsPairStyle style = LammpsPairStyle::granular;  // as chosen (never `automatic`)
  bool hertz_mode = false, clog_rules = false, pour = false;
  double g = 0;
  engine::DrainEstimate drain{};  // engine::run's drain estimate and cap after plug removal
  std::int64_t thermo = 0;
  const engine::DerivedMaterial& mat() const { return setup.material; }
  const engine::MaterialParams& m() const { return config.material; }
};

// The pair style `options` ask for, `automatic` resolved; throws InputError naming the key a
// requested gran/hertz/history cannot express.
LammpsPairStyle chosen_pair_style(const engine::RunConfig& config, const engine::DerivedMaterial& mat,
                                  LammpsPairStyle style) {
  const engine::MaterialParams& m = config.material;
  const bool cohesive = mat.cohesion_N_per_m > 0 || mat.wall_cohesion_N_per_m > 0;
  const bool hertz_mode = config.damping.mode == engine::DampingMode::lammps_hertz_history;
  if (style == LammpsPairStyle::automatic)
    style = hertz_mode && !cohesive ? LammpsPairStyle::hertz_history : LammpsPairStyle::granular;
  if (style != LammpsPairStyle::hertz_history) return style;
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
    throw InputError("material.wall_cohesion_N_per_m", "gran/hertz/history has no cohesion: use --pair-style granular");
  return style;
}

// The data file (the state, or with a fill record the empty hopper) and the batch files.
void write_data_files(const ExportContext& c, LammpsExport& ex) {
  const engine::Hopper& hopper = c.hopper;
  const engine::Particles& p = c.p;
  const double w = 0.5 * hopper.top_width_m, margin = 0.1 * hopper.top_width_m;
  const double x_lo = -w - 2 * margin, x_hi = w + 2 * margin;
  double y_hi = hopper.y_top_m + margin;
  const double y_lo = hopper.y_removal_m;
  if (c.pour) {
    // Batches go in where clogmap placed them, raised when LAMMPS's pile stands higher: room above.
    for (const engine::FillBatch& b : c.options.fill_record->batches)
      for (std::size_t k = 0; k < b.y.size(); ++k) y_hi = std::max(y_hi, b.y[k] + b.radius[k] + margin);
    y_hi += 0.25 * (hopper.y_top_m - hopper.y_exit_m);
  }
  const double z_half = 0.5 * hopper.top_width_m;
  const double density = c.config.particles.density_kg_m3;
  const auto data_header = [&](std::size_t atoms, const std::string& what) {
    std::ostringstream d;
    d << "LAMMPS data file: " << what << " (atom_style sphere, 2D, SI units)"
      << (c.options.provenance.empty() ? "" : "; " + c.options.provenance) << "\n\n"
      << atoms << " atoms\n1 atom types\n\n"
      << num(x_lo) << ' ' << num(x_hi) << " xlo xhi\n"
      << num(y_lo) << ' ' << num(y_hi) << " ylo yhi\n"
      << num(-z_half) << ' ' << num(z_half) << " zlo zhi\n\n";
    return d.str();
  };
  if (c.pour) {
    ex.data_file = data_header(0, "the empty hopper; the batch_NN.data files hold clogmap's fill batches");
    for (std::size_t b = 0; b < c.options.fill_record->batches.size(); ++b) {
      const engine::FillBatch& batch = c.options.fill_record->batches[b];
      std::ostringstream d;
      d << data_header(batch.x.size(), "clogmap fill batch " + std::to_string(b + 1) + ", at rest where it went in")
        << "Atoms # sphere\n\n";
      for (std::size_t k = 0; k < batch.x.size(); ++k)
        d << batch.id[k] + 1 << " 1 " << num(2.0 * batch.radius[k]) << ' ' << num(density) << ' ' << num(batch.x[k])
          << ' ' << num(batch.y[k]) << " 0\n";
      ex.batch_files.push_back(d.str());
    }
    return;
  }
  std::ostringstream d;
  d << data_header(p.size(), "clogmap hopper state") << "Atoms # sphere\n\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    d << p.id[i] + 1 << " 1 " << num(2.0 * p.radius[i]) << ' ' << num(density) << ' ' << num(p.x[i]) << ' '
      << num(p.y[i]) << " 0\n";
  d << "\nVelocities\n\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    d << p.id[i] + 1 << ' ' << num(p.vx[i]) << ' ' << num(p.vy[i]) << " 0 0 0 " << num(p.omega[i]) << '\n';
  ex.data_file = d.str();
}

// The contact law as LAMMPS commands: the pair style and coeff lines, and the wall fixes' law.
struct ContactLines {
  std::string pair_lines, wall_law;
};

ContactLines hertz_history_law(const ExportContext& c, std::vector<std::string>& approx) {
  const engine::DerivedMaterial& mat = c.mat();
  const double gn = mat.gamma_n_per_m_s, gt = 0.5 * gn;
  const std::string args = num(mat.law.normal_stiffness_Pa) + ' ' + num(mat.law.tangential_stiffness_Pa) + ' ' +
                           num(gn) + ' ' + num(gt) + ' ' + num(c.m().friction) + " 1";
  if (c.m().friction_cap != engine::FrictionCap::total_normal)
    approx.push_back("Coulomb cap: gran/hertz/history caps |F_t| at mu |F_n| with the damping included; clogmap's "
                     "friction_cap=elastic_plus_cohesive caps at mu K_n a delta (same when damping is zero; "
                     "set material.friction_cap=total_normal for the exact law, or use --pair-style granular)");
  approx.push_back("Rotation in the contact: gran/hertz/history uses R_i (not R_i - delta/2) for the torque arm "
                   "and the rolling velocity, a relative difference delta/(2R) ~ 1e-4..1e-3");
  approx.push_back("Tangential spring: gran/hertz/history projects it onto the new tangent plane each step "
                   "(length shrinks by O(dtheta^2)); clogmap rotates it, keeping its length");
  return {"pair_style gran/hertz/history " + args + "\npair_coeff * *\n", "hertz/history " + args};
}

// pair granular's damping keyword and its coefficient: viscoelastic = eta_0 m_eff a
// (gran/hertz/history's); tsuji = alpha(eta_0) sqrt(m_eff k_n).
std::pair<std::string, std::string> granular_damping(const ExportContext& c, std::vector<std::string>& approx) {
  const engine::DerivedMaterial& mat = c.mat();
  if (c.hertz_mode) return {"viscoelastic", num(mat.gamma_n_per_m_s)};
  const double coefficient = lammps_tsuji_coefficient_for_alpha(mat.tsuji_alpha);
  if (std::fabs(lammps_tsuji_alpha(coefficient) - mat.tsuji_alpha) > 1e-9 * mat.tsuji_alpha)
    approx.push_back("Tsuji damping: clogmap's alpha(e) = " + num(mat.tsuji_alpha) +
                     " is outside the range of LAMMPS's alpha polynomial; clamped to alpha = " +
                     num(lammps_tsuji_alpha(coefficient)));
  return {"tsuji", num(coefficient)};
}

ContactLines granular_law(const ExportContext& c, std::vector<std::string>& approx) {
  const engine::DerivedMaterial& mat = c.mat();
  const engine::MaterialParams& m = c.m();
  const double nu = m.poisson_ratio;
  // Normal: dmt gives the Coulomb cap mu (K_n a delta + F_c) of clogmap's default cap exactly
  // (also at phi = 0); hertz/material gives mu |F_n total| = friction_cap total_normal.
  const bool cohesive = mat.cohesion_N_per_m > 0 || mat.wall_cohesion_N_per_m > 0;
  const bool total_cap = m.friction_cap == engine::FrictionCap::total_normal;
  const bool jkr = m.cohesion_model == engine::CohesionModel::jkr;
  const bool use_hertz_material = total_cap && !cohesive && !jkr;
  if (total_cap && cohesive)
    approx.push_back("Coulomb cap: friction_cap=total_normal (mu |F_n|) has no pair granular equivalent with "
                     "cohesion; dmt caps at mu (K_n a delta + F_c)");
  const auto [damping, eta] = granular_damping(c, approx);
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
  const std::string tangential = " tangential mindlin " + num(mat.law.tangential_stiffness_Pa) + " 0.5 " +
                                 num(m.friction) + " damping " + damping + rolling;
  ContactLines lines;
  lines.pair_lines = "pair_style granular\npair_coeff * * " + normal(m.youngs_modulus_Pa, mat.cohesion_N_per_m) +
                     tangential + "\n";
  // fix wall/gran granular (29Sep2021) mixes a wall's modulus as E/(2(1-nu)), not E/(2(1-nu^2)):
  // measured, a 1+nu stiffer wall. E/(1+nu) restores K_n = clogmap's wall stiffness exactly.
  lines.wall_law = "granular " + normal(m.youngs_modulus_Pa / (1.0 + nu), mat.wall_cohesion_N_per_m) + tangential;
  approx.push_back("Rolling velocity in the contact: pair granular uses R_i omega_i (clogmap (R_i - delta/2) "
                   "omega_i), a relative difference delta/(2R) ~ 1e-4..1e-3 in the tangential slip");
  approx.push_back("LAMMPS 29Sep2021 pair granular with tangential mindlin is not deterministic here: the same "
                   "oblique impact run twice gave two outcomes, one matching clogmap to 1e-3, the other not "
                   "(bench/lammps_contact_check.py part 4); gran/hertz/history is deterministic");
  return lines;
}

// What does not match exactly besides the contact law: the start, the exits, the corners, the order.
void protocol_approximations(const ExportContext& c, std::vector<std::string>& approx) {
  if (c.pour)
    approx.push_back("The fill: LAMMPS pours clogmap's batches (its sizes and places, each batch raised by as much "
                     "as LAMMPS's pile stands higher than clogmap's did) by clogmap's batch and settle rules, "
                     "tested every 0.01 sqrt(<d>/g) instead of every 50 steps; the settled piles differ "
                     "as two samples of the same pour");
  else
    approx.push_back("Tangential springs at plug removal are not exported (a data file has no contact history): "
                     "LAMMPS starts every spring at zero");
  approx.push_back("Exits: clogmap removes disks below y = " + num(c.hopper.y_removal_m) +
                   " m every ~1 us; LAMMPS loses them at that box face at the next reneighbouring");
  if (c.options.walls == LammpsWalls::intersect)
    approx.push_back("Orifice corners: the converging walls extend 10 nm below the orifice so that LAMMPS's "
                     "intersect region keeps one corner contact, as clogmap");
  else
    approx.push_back("Orifice corners: one wall fix per segment, so a disk at the orifice corner can feel the "
                     "converging and the throat wall at once (clogmap: one contact there)");
  approx.push_back("Force summation order differs, so trajectories decorrelate after a while (granular flow is "
                   "chaotic): compare flow statistics, not particle paths");
}

// The script's header comment: how to run it, the state, what matches exactly and what not.
void script_header(std::ostream& s, const ExportContext& c, const LammpsExport& ex) {
  const engine::DerivedMaterial& mat = c.mat();
  const engine::MaterialParams& m = c.m();
  const double kn = mat.law.normal_stiffness_Pa, kt = mat.law.tangential_stiffness_Pa, mu = m.friction;
  s << "# in.clogmap: a clogmap hopper state run in LAMMPS (written by clogmap export-lammps)\n";
  if (!c.options.provenance.empty()) s << "# " << c.options.provenance << "\n";
  s << "#\n"
    << (c.clog_rules ? "# Run:  lmp -in in.clogmap   (serial; OMP_NUM_THREADS=1 for one core; -in, not <: the\n"
                       "#   stop rules loop with jump SELF)\n"
                     : "# Run:  lmp -in in.clogmap [-var nsteps N]   (serial; OMP_NUM_THREADS=1 for one core)\n")
    << (c.pour ? "# State: the empty hopper, plug in; LAMMPS pours clogmap's " +
                     std::to_string(c.options.fill_record->batches.size()) +
                     " fill batches (batch_NN.data) by clogmap's\n#   fill rules, removes the plug once the pile has "
                     "settled (or at the fill's time cap) and discharges it.\n"
               : "# State: " + std::to_string(c.p.size()) +
                     " disks of the filled hopper at plug removal. The plug is not exported: "
                     "it is\n#   removed at t = 0.\n")
    << "# Disks: atom_style sphere (3D sphere mass 4/3 pi R^3 rho and inertia 2/5 m R^2, as clogmap), z = 0,\n"
       "#   fix enforce2d.\n"
       "#\n"
       "# Matches clogmap exactly (docs/model.md; checked with bench/lammps_contact_check.py):\n"
       "#   walls: the line segments of engine::make_hopper (reservoir, converging, throat), as solid\n"
       "#     slabs whose faces are the segments; particle-wall contacts use R_eff = R_i, m_eff = m_i\n"
       "#   dt = " << num(ex.dt_s) << " s, gravity " << num(c.g) << " m/s^2 along -y, velocity Verlet (fix nve/sphere)\n";
  if (c.style == LammpsPairStyle::hertz_history) {
    s << "#   normal force K_n a delta - m_eff gamma_n a v_n (gran/hertz/history: Kn, Kt are the moduli\n"
         "#     K_n = " << num(kn) << " Pa, K_t = " << num(kt) << " Pa; gamma_n = " << num(mat.gamma_n_per_m_s)
      << " 1/(m s), gamma_t = gamma_n/2)\n"
         "#   tangential spring K_t a s with history, dashpot eta_n/2, Coulomb mu = " << num(mu) << ", cap rescale rule\n";
  } else {
    s << "#   normal force K_n a delta (K_n = " << num(kn) << " Pa = 4/3 E/(2(1-nu^2)) from E, nu)\n"
      << (c.hertz_mode ? "#   damping m_eff gamma_n a v_n (damping viscoelastic, gamma_n = " + num(mat.gamma_n_per_m_s) + ")\n"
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
  for (const auto& a : ex.approximations) s << "#   - " << a << "\n";
  s << "#\n";
}

// Units, the data file, the pair style, the neighbour list and the timestep.
void script_setup(std::ostream& s, const ExportContext& c, const LammpsExport& ex, const ContactLines& law) {
  s << "units si\n"
       "dimension 2\n"
       "atom_style sphere\n"
       "boundary f f p\n"
       "newton off\n"
       "comm_modify vel yes\n"
       "read_data " << c.options.data_file_name << "\n\n"
    << law.pair_lines
    << "neighbor " << num(c.setup.skin_m) << " bin\n"
       "neigh_modify delay 0 every 1 check yes\n"
       "timestep " << num(ex.dt_s) << "\n\n";
}

// The hopper's wall solids and their fixes (one on their intersection, or one per solid the
// pile can reach).
void wall_fixes(std::ostream& s, const ExportContext& c, const std::string& wall_law) {
  const WallSolids solids = wall_solids(c.hopper);
  s << "# Hopper walls: one solid per segment, the open hopper is the region outside all of them.\n" << solids.regions;
  if (c.options.walls == LammpsWalls::intersect) {
    s << "region hopper_walls intersect " << solids.names.size();
    for (const auto& name : solids.names) s << ' ' << name;
    s << "\nfix walls all wall/gran/region " << wall_law << " region hopper_walls\n\n";
    return;
  }
  // One fix per solid the pile can reach: the reservoir's only when a disk is above the cone top
  // (always while LAMMPS pours: the batches go in high).
  double pile_top = c.pour ? c.hopper.y_top_m : c.hopper.y_exit_m;
  for (std::size_t i = 0; i < c.p.size(); ++i) pile_top = std::max(pile_top, c.p.y[i] + c.p.radius[i]);
  s << "# One wall fix per segment the pile can touch (as a LAMMPS user would write it).\n";
  for (const auto& name : solids.names)
    if (name.find("reservoir") == std::string::npos || pile_top > c.hopper.y_cone_top_m)
      s << "fix " << name << " all wall/gran/region " << wall_law << " region " << name << "\n";
  s << "\n";
}

// Gravity, the integrator and the 2D constraint.
void motion_fixes(std::ostream& s, const ExportContext& c) {
  s << "fix gravity all gravity " << num(c.g) << " vector 0 -1 0\n"
       "fix integrate all nve/sphere\n"
       "fix twod all enforce2d\n\n"
       "# Disks leaving through the bottom face (y = " << num(c.hopper.y_removal_m) << " m) are lost, as clogmap removes them.\n"
       "#   (thermo_modify after thermo_style: a thermo_style resets it)\n";
}

// LammpsStop::steps: a fixed number of steps.
void fixed_steps_run(std::ostream& s, const ExportContext& c, const LammpsExport& ex) {
  s << "thermo_style custom step time atoms ke\n"
       "thermo_modify lost ignore norm no flush yes\n"
       "thermo " << c.thermo << "\n"
       "# dump snap all custom " << c.thermo << " dump.lammpstrj id type radius x y z vx vy vz\n"
       "variable nsteps index " << ex.steps << "\n"
       "run ${nsteps}\n";
}

// The fill's tests and settle criterion, and the plug.
void pour_setup(std::ostream& s, const ExportContext& c, std::int64_t fill_chunk, const std::string& wall_law) {
  const engine::FillRecord& f = *c.options.fill_record;
  const double thick = 0.1 * c.hopper.top_width_m;
  s << "\n# The fill (docs/model.md §4), poured by LAMMPS: clogmap's batches, each at rest where clogmap put it\n"
       "# (raised by as much as LAMMPS's pile stands higher than clogmap's did then), the next one in once\n"
       "# the last has left its band, or landed (mean speed below 0.5 sqrt(g <d>) once it has had the time to\n"
       "# fall through its band), or T_fall after it went in; settled when all are in, the last has had that\n"
       "# time, and the mean speed of all is below the settle speed; the fill's time cap ends it regardless.\n"
       "# Tested every " << fill_chunk << " steps.\n"
       "region plug_solid block " << num(-0.5 * c.config.hopper.orifice_m) << ' ' << num(0.5 * c.config.hopper.orifice_m)
    << ' ' << num(c.hopper.y_exit_m - thick) << ' ' << num(c.hopper.y_exit_m) << ' ' << num(-thick) << ' ' << num(thick)
    << " side out units box\n"
       "fix plug all wall/gran/region " << wall_law << " region plug_solid\n"
       "# (atom-style variables have no radius in LAMMPS 29Sep2021: compute property/atom gives it)\n"
       "compute radius all property/atom radius\n"
       "variable r_top atom y+c_radius\n"
       "variable speed atom sqrt(vx*vx+vy*vy)\n"
       "compute pile_top all reduce max v_r_top\n"
       "compute speed_all all reduce ave v_speed\n"
       "variable fall_time equal " << num(f.fall_time_s) << "\n"
       "variable landed_speed equal " << num(f.landed_speed_m_s) << "\n"
       "variable settle_speed equal " << num(f.settle_speed_m_s) << "\n"
       "variable fill_cap equal " << num(f.time_cap_s) << "\n"
       "variable past_fill_cap equal time>v_fill_cap\n"
       "variable fill_end string time_cap\n"
       "# The loops' commands are not echoed: the log keeps each run's thermo lines.\n"
       "echo none\n";
}

// Batch b of the fill read in, then the wait for the next (or, the last, for the pile to settle).
void pour_batch(std::ostream& s, const engine::FillBatch& batch, std::size_t b, bool last, std::int64_t fill_chunk) {
  char tag[24];
  std::snprintf(tag, sizeof tag, "%02zu", b + 1);
  const double two_r_max = 2.0 * *std::max_element(batch.radius.begin(), batch.radius.end());
  s << "# Batch " << tag << ": " << batch.x.size() << " disks, clogmap's band bottom " << num(batch.band_bottom_m)
    << " m (2 r_max above its pile top), put in at t = " << num(batch.time_s) << " s\n";
  if (b == 0)
    s << "variable shift equal 0\n";
  else
    s << "variable shift equal $((c_pile_top+" << num(two_r_max - batch.band_bottom_m) << ">0)*(c_pile_top+"
      << num(two_r_max - batch.band_bottom_m) << "))\n";
  s << "read_data batch_" << tag << ".data add merge shift 0 ${shift} 0 group batch_" << tag << "\n"
       "variable t_in equal $(time)\n"
       "variable bottom equal $(" << num(batch.band_bottom_m) << "+v_shift)\n"
       "compute top_" << tag << " batch_" << tag << " reduce max v_r_top\n"
       "compute speed_" << tag << " batch_" << tag << " reduce ave v_speed\n"
       "thermo_style custom step time atoms c_pile_top c_speed_all c_top_" << tag << " c_speed_" << tag << "\n"
       "thermo_modify lost ignore norm no flush yes\n"
       "thermo 0\n"
       "run " << fill_chunk << "\n";
  if (!last) {
    s << "variable next equal (c_top_" << tag << "<v_bottom)+(time-v_t_in>=" << num(batch.min_flight_s)
      << ")*(c_speed_" << tag << "<v_landed_speed)+(time-v_t_in>v_fall_time)+v_past_fill_cap\n"
         "label wait_" << tag << "\n"
         "if \"${next} == 0\" then \"run " << fill_chunk << " pre no post no\" \"jump SELF wait_" << tag << "\"\n"
         "if \"${past_fill_cap}\" then \"jump SELF plug_removal\"\n";
  } else {
    s << "variable settled equal (time-v_t_in>=" << num(batch.min_flight_s)
      << ")*(c_speed_all<v_settle_speed)\n"
         "label settle\n"
         "if \"${settled}\" then \"variable fill_end string settled\" \"jump SELF plug_removal\"\n"
         "if \"${past_fill_cap}\" then \"jump SELF plug_removal\"\n"
         "run " << fill_chunk << " pre no post no\n"
         "jump SELF settle\n";
  }
}

// The fill poured by LAMMPS (a fill record given): its batches in by clogmap's rules, then the plug out.
void pour_section(std::ostream& s, const ExportContext& c, const LammpsExport& ex, const std::string& wall_law) {
  const std::vector<engine::FillBatch>& batches = c.options.fill_record->batches;
  // The fill's tests at this cadence in the model's own time: 45 us at 1 G with the fast
  // preset, against 0.1 s for a batch to fall through the hopper.
  const std::int64_t fill_chunk =
      std::max<std::int64_t>(1, std::llround(0.01 * std::sqrt(c.drain.mean_diameter_m / c.g) / ex.dt_s));
  pour_setup(s, c, fill_chunk, wall_law);
  for (std::size_t b = 0; b < batches.size(); ++b) pour_batch(s, batches[b], b, b + 1 == batches.size(), fill_chunk);
  s << "label plug_removal\n"
       "unfix plug\n"
       "variable t_plug equal $(time)\n"
       "print \"\"\"fill_end ${fill_end}\nfill_time_s ${t_plug}\natoms $(atoms)\npile_top_m $(c_pile_top)\n"
       "mean_speed_m_s $(c_speed_all)\"\"\" file fill.txt screen no\n"
       "write_dump all custom plug_removal.dump id radius x y vx vy\n";
}

// The discharge's stop rules in LAMMPS's input language: the variables they test.
void stop_rule_variables(std::ostream& s, const ExportContext& c, std::int64_t chunk, double chunk_s) {
  const engine::Hopper& hopper = c.hopper;
  const double mean_d = c.drain.mean_diameter_m;
  const int n_total = c.config.particles.count;
  s << "\n# Stop rules of clogmap's discharge (docs/model.md §4), tested every " << chunk
    << " steps (" << num(chunk_s) << " s):\n"
       "#   drained: at least ceil(0.95 N) disks below the removal line;\n"
       "#   at rest: no exit for tau = max(0.1 T_drain, 20 mean inter-exit intervals) since the last exit\n"
       "#     (or plug removal) and the mean speed of the disks above the exit below 0.01 sqrt(g <d>);\n"
       "#     clogmap then calls it wall_stuck when an open gap >= d_min crosses the orifice, else\n"
       "#     clogged when >= 5 % of N remain above the exit: the reader of final.dump decides;\n"
       "#   timeout: t >= t_max.\n"
       "# An exit counts at the first check that finds the disk below the removal line (LAMMPS loses\n"
       "# it at that box face at a later reneighbouring), so exit times are known to one check.\n"
       "variable n_total equal " << n_total << "\n"
       "variable drained_count equal " << (19 * n_total + 19) / 20 << "\n"
       "variable t_drain equal " << num(c.drain.t_drain_s) << "\n"
    << (c.pour && c.config.max_time_s <= 0
            ? "# The time cap from LAMMPS's own pile top (3 T_drain + the top disk's fall to the removal line).\n"
              "variable t_max equal $(3*v_t_drain+sqrt(2*(c_pile_top-(" + num(hopper.y_removal_m) + "))/" + num(c.g) +
                  "))\n"
            : "variable t_max equal " + num(c.drain.max_time_s) + "\n")
    << "variable tau_min equal 0.1*v_t_drain\n"
       "variable still_speed equal " << num(0.01 * std::sqrt(c.g * mean_d)) << "\n"
       "variable d_min equal " << num(engine::smallest_diameter_m(c.config.particles.diameter)) << "\n"
       "region above_removal block INF INF " << num(hopper.y_removal_m) << " INF INF INF units box\n"
       "region above_exit block INF INF " << num(hopper.y_exit_m) << " INF INF INF units box\n"
       "variable exits equal v_n_total-count(all,above_removal)\n"
       "variable n_above_exit equal count(all,above_exit)\n"
       "variable speed_above_exit atom sqrt(vx*vx+vy*vy)*(y>" << num(hopper.y_exit_m) << ")\n"
       "compute speed_sum all reduce sum v_speed_above_exit\n"
       "variable mean_speed equal c_speed_sum/(v_n_above_exit+(v_n_above_exit==0))\n"
       "# Times from plug removal. Exit history: count at the last check with new exits, first and last exit\n"
       "# times.\n"
       "variable t equal time-v_t_plug\n"
       "variable n_seen equal 0\n"
       "variable t_first equal 0\n"
       "variable t_last equal 0\n"
       "variable tau_flow equal (v_n_seen>=2)*20*(v_t_last-v_t_first)/((v_n_seen-1)*(v_n_seen>=2)+(v_n_seen<2))\n"
       "variable tau equal (v_tau_flow>v_tau_min)*v_tau_flow+(v_tau_flow<=v_tau_min)*v_tau_min\n"
       "variable at_rest equal (v_t-v_t_last>=v_tau)*(v_mean_speed<v_still_speed)\n"
       "variable past_cap equal v_t>=v_t_max\n"
       "variable stop string timeout\n";
}

// The discharge run in short runs, the stop rules tested after each, and the outcome written.
void stop_rule_loop(std::ostream& s, const ExportContext& c, std::int64_t chunk, double chunk_s) {
  s << "# c_speed_sum in the thermo output keeps it current at the end of every run; thermo 0:\n"
       "# only each run's first and last step.\n"
       "thermo_style custom step time atoms v_exits c_speed_sum\n"
       "thermo_modify lost ignore norm no flush yes\n"
       "thermo 0\n"
       "print \"# time_s exits (at each check with new exits)\" file exits.clogmap screen no\n"
       "# One full setup (new computes and thermo; the plug's fix gone), then runs that skip it.\n"
       "run 0 post no\n"
       "# The loop's commands are not echoed: the log keeps each run's thermo lines.\n"
       "echo none\n"
       "label check\n"
       "run " << chunk << " pre no post no\n"
       "if \"${exits} > ${n_seen} && ${n_seen} == 0\" then \"variable t_first equal $(v_t)\"\n"
       "if \"${exits} > ${n_seen}\" then \"variable t_last equal $(v_t)\" "
       "\"variable n_seen equal ${exits}\" \"print '$(v_t) ${exits}' append exits.clogmap screen no\"\n"
       "if \"${exits} >= ${drained_count}\" then \"variable stop string drained\" \"jump SELF done\"\n"
       "if \"${at_rest}\" then \"variable stop string at_rest\" \"jump SELF done\"\n"
       "if \"${past_cap}\" then \"jump SELF done\"\n"
       "jump SELF check\n"
       "label done\n"
       "# One \"key value\" per line (print substitutes no variable inside quotes, so no JSON).\n"
       "print \"\"\"stop ${stop}\n"
       "time_s $(v_t)\nexits ${exits}\nn_total ${n_total}\nn_above_exit ${n_above_exit}\n"
       "t_first_s ${t_first}\nt_last_s ${t_last}\ntau_s ${tau}\nmean_speed_m_s ${mean_speed}\n"
       "still_speed_m_s ${still_speed}\nt_drain_s ${t_drain}\nt_max_s ${t_max}\nd_min_m ${d_min}\n"
       "orifice_m " << num(c.config.hopper.orifice_m) << "\ny_exit_m " << num(c.hopper.y_exit_m) << "\ny_removal_m "
    << num(c.hopper.y_removal_m) << "\ncheck_s " << num(chunk_s)
    << "\"\"\" file outcome.txt screen no\n"
       "write_dump all custom final.dump id radius x y vx vy\n";
}

// LammpsStop::clog_rules: the fill (when LAMMPS pours), then the discharge to its stop rules.
void clog_rules_run(std::ostream& s, const ExportContext& c, const LammpsExport& ex, const std::string& wall_law) {
  s << "variable t_plug equal 0\n";
  if (c.pour) pour_section(s, c, ex, wall_law);
  // Exits are checked at this cadence in the model's own time (docs/model.md §8), 100 of
  // clogmap's exit checks: 90 us at 1 G with the fast preset, against ~200 us between exits in
  // flow and tau >= 0.1 T_drain. Each check ends a LAMMPS `run` (pre no post no) and tests the
  // rules in the input language: at this cadence the runs took 1069.2 of LAMMPS's 1070 s of
  // wall time (1500 disks, 539 checks), so the checks cost nothing that matters.
  const double check_s = 0.02 * std::sqrt(c.drain.mean_diameter_m / c.g);
  const std::int64_t chunk = std::max<std::int64_t>(1, std::llround(check_s / ex.dt_s));
  const double chunk_s = static_cast<double>(chunk) * ex.dt_s;
  stop_rule_variables(s, c, chunk, chunk_s);
  stop_rule_loop(s, c, chunk, chunk_s);
}

}  // namespace

LammpsExport export_lammps(const engine::RunConfig& config, const engine::Hopper& hopper,
                           const engine::Particles& p, const LammpsExportOptions& options) {
  ExportContext c{config, hopper, p, options, engine::hopper_simulation_setup(config, hopper)};
  c.style = chosen_pair_style(config, c.mat(), options.pair_style);
  c.hertz_mode = config.damping.mode == engine::DampingMode::lammps_hertz_history;
  c.clog_rules = options.stop == LammpsStop::clog_rules;
  if (c.clog_rules && config.unclog_taps > 0)
    throw InputError("unclog_taps", "the LAMMPS stop rules end at the first clog: set unclog_taps=0 or use --stop steps");
  if (config.recirculate)
    throw InputError("recirculate", "the exported LAMMPS run does not put leaving disks back: set recirculate=false");
  c.pour = options.fill_record != nullptr;
  if (c.pour && !c.clog_rules) throw std::invalid_argument("export_lammps: a fill record needs LammpsStop::clog_rules");

  LammpsExport ex;
  ex.pair_style = c.style == LammpsPairStyle::hertz_history ? "gran/hertz/history" : "granular";
  ex.dt_s = c.setup.dt_s;
  c.g = engine::gravity_m_per_s2(config);
  c.drain = p.size() > 0 ? engine::estimate_drain(p, hopper, config.hopper.orifice_m, c.g, config.max_time_s)
                         : engine::DrainEstimate{0.0, 0.0, 0.0};
  ex.steps = options.steps > 0 ? options.steps : std::max<std::int64_t>(1, std::llround(c.drain.max_time_s / ex.dt_s));
  c.thermo = options.thermo_every > 0 ? options.thermo_every : std::max<std::int64_t>(1, ex.steps / 100);

  write_data_files(c, ex);
  const ContactLines law = c.style == LammpsPairStyle::hertz_history ? hertz_history_law(c, ex.approximations)
                                                                     : granular_law(c, ex.approximations);
  protocol_approximations(c, ex.approximations);

  std::ostringstream s;
  script_header(s, c, ex);
  script_setup(s, c, ex, law);
  wall_fixes(s, c, law.wall_law);
  motion_fixes(s, c);
  if (c.clog_rules)
    clog_rules_run(s, c, ex, law.wall_law);
  else
    fixed_steps_run(s, c, ex);
  ex.input_script = s.str();
  return ex;
}

}  // namespace clogmap::config
