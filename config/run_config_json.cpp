#include "config/run_config_json.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>

#include "config/number_text.hpp"
#include "config/inert_keys.hpp"
#include "config/json_path.hpp"
#include "config/size_table.hpp"
#include "engine/hopper.hpp"
#include "engine/material.hpp"
#include "engine/rng.hpp"
#include "engine/sizes.hpp"

namespace clogmap::config {
namespace {

std::string join(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

const char* type_name(const json& v) { return json_type_name(v); }

// The JSON name of each value of an enum: one table both reads the config and writes its defaults.
template <typename Enum, std::size_t N>
using Names = std::array<std::pair<const char*, Enum>, N>;

constexpr Names<engine::SizeDistribution, 5> kDistributions{{{"uniform_diameter", engine::SizeDistribution::uniform_diameter},
                                                             {"uniform_radius", engine::SizeDistribution::uniform_radius},
                                                             {"lognormal", engine::SizeDistribution::lognormal},
                                                             {"monodisperse", engine::SizeDistribution::monodisperse},
                                                             {"table", engine::SizeDistribution::table}}};
constexpr Names<engine::TangentialStiffness, 2> kTangentialStiffness{
    {{"lammps", engine::TangentialStiffness::lammps}, {"paper", engine::TangentialStiffness::paper}}};
constexpr Names<engine::FrictionCap, 2> kFrictionCaps{{{"elastic_plus_cohesive", engine::FrictionCap::elastic_plus_cohesive},
                                                       {"total_normal", engine::FrictionCap::total_normal}}};
constexpr Names<engine::DampingMode, 2> kDampingModes{{{"restitution", engine::DampingMode::restitution},
                                                       {"lammps_hertz_history", engine::DampingMode::lammps_hertz_history}}};
// "auto" is the JSON default: the value when damping.gamma_n_per_m_s is given, else restitution.
enum class GammaFrom { automatic, value, restitution, paper_formula };
constexpr Names<GammaFrom, 4> kGammaFrom{{{"auto", GammaFrom::automatic},
                                          {"value", GammaFrom::value},
                                          {"restitution", GammaFrom::restitution},
                                          {"paper_formula", GammaFrom::paper_formula}}};
constexpr Names<engine::CohesionModel, 2> kCohesionModels{
    {{"dmt", engine::CohesionModel::dmt}, {"jkr", engine::CohesionModel::jkr}}};
constexpr Names<engine::RollingModel, 2> kRollingModels{
    {{"none", engine::RollingModel::none}, {"sds", engine::RollingModel::sds}}};
// The rolling resistance's constants, null unless material.rolling_resistance is "sds".
constexpr std::array<const char*, 3> kRollingKeys{"material.rolling_stiffness_N_per_m",
                                                  "material.rolling_damping_N_s_per_m", "material.rolling_friction"};
constexpr Names<bool, 2> kCohesionInputs{{{"work_of_adhesion", false}, {"lammps_surface_energy", true}}};
constexpr Names<TableBasis, 2> kTableBases{{{"number", TableBasis::number}, {"mass", TableBasis::mass}}};

template <typename Enum, std::size_t N>
const char* name_of(const Names<Enum, N>& names, Enum value) {
  for (const auto& [name, v] : names)
    if (v == value) return name;
  return names.front().first;
}

// Engine fields where 0 means "derive it": "auto" in JSON.
json number_or_auto(double x) { return x > 0 ? json(x) : json("auto"); }

// Typed readers over the resolved tree; each error names the key's full path.
class Reader {
 public:
  explicit Reader(const json& root) : root_(root) {}

  const json& at(const std::string& path) const {
    const json* node = find_path(root_, path);
    if (node == nullptr) throw InputError(path, "missing");
    return *node;
  }

  double number(const std::string& path) const {
    const json& v = at(path);
    if (!v.is_number()) throw InputError(path, std::string("expected a number, got ") + type_name(v));
    const double x = v.get<double>();
    if (!std::isfinite(x)) throw InputError(path, "must be finite");
    return x;
  }
  double positive(const std::string& path) const {
    const double x = number(path);
    if (!(x > 0)) throw InputError(path, "must be > 0, got " + format(x));
    return x;
  }
  double non_negative(const std::string& path) const {
    const double x = number(path);
    if (x < 0) throw InputError(path, "must be >= 0, got " + format(x));
    return x;
  }
  double in_range(const std::string& path, double lo, double hi) const {
    const double x = number(path);
    if (x < lo || x > hi)
      throw InputError(path, "must be in [" + format(lo) + ", " + format(hi) + "], got " + format(x));
    return x;
  }
  // A number, or the string "auto" (returned as 0).
  double positive_or_auto(const std::string& path) const {
    const json& v = at(path);
    if (v.is_string() && v.get<std::string>() == "auto") return 0.0;
    if (!v.is_number()) throw InputError(path, std::string("expected a number or \"auto\", got ") + type_name(v));
    return positive(path);
  }
  long long integer(const std::string& path, long long lo, long long hi) const {
    const json& v = at(path);
    if (!v.is_number_integer() && !(v.is_number_float() && std::floor(v.get<double>()) == v.get<double>()))
      throw InputError(path, std::string("expected an integer, got ") + type_name(v));
    if (v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi))
      throw InputError(path, "must be <= " + std::to_string(hi));
    const long long x = v.get<long long>();
    if (x < lo || x > hi)
      throw InputError(path, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(x));
    return x;
  }
  bool boolean(const std::string& path) const {
    const json& v = at(path);
    if (!v.is_boolean()) throw InputError(path, std::string("expected true or false, got ") + type_name(v));
    return v.get<bool>();
  }
  template <typename Enum, std::size_t N>
  Enum choice(const std::string& path, const Names<Enum, N>& names) const {
    const json& v = at(path);
    std::string allowed;
    for (const auto& [name, value] : names) allowed += std::string(allowed.empty() ? "" : "|") + name;
    if (!v.is_string()) throw InputError(path, "expected one of " + allowed + ", got " + type_name(v));
    const std::string s = v.get<std::string>();
    for (const auto& [name, value] : names)
      if (s == name) return value;
    throw InputError(path, "expected one of " + allowed + ", got \"" + s + "\"");
  }

  static std::string format(double x) {
    std::ostringstream out;
    out.precision(std::numeric_limits<double>::max_digits10 - 2);
    out << x;
    return out.str();
  }

 private:
  const json& root_;
};

json preset_overrides(const std::string& preset, const std::string& path) {
  if (preset == "fast") return json::object();
  if (preset == "paper")
    return {{"particles", {{"diameter", {{"min_m", 0.005e-3}, {"max_m", 0.5e-3}, {"median_m", 0.1e-3}}}}}};
  throw InputError(path, "unknown preset \"" + preset + "\" (expected paper|fast)");
}

json parse_value_text(const std::string& text) {
  json value = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) return json(text);  // a bare word is a string
  return value;
}

}  // namespace

json default_run_json() {
  // The defaults live in engine/config.hpp; this is their JSON form.
  const engine::RunConfig d{};
  const engine::SizeParams& size = d.particles.diameter;
  const engine::MaterialParams& m = d.material;
  json table = json::array();
  for (const auto& [diameter, fraction] : size.table) table.push_back({diameter, fraction});
  return {
      {"preset", d.preset},
      {"particles",
       {{"count", d.particles.count},
        {"diameter",
         {{"distribution", name_of(kDistributions, size.distribution)},
          {"min_m", size.min_m},
          {"max_m", size.max_m},
          {"median_m", size.median_m},
          {"sigma", size.sigma},
          {"table", table},
          // How the table is read (config/size_table.hpp): no default basis, since number and
          // mass fractions both look like fractions; a table without one is refused.
          {"table_basis", nullptr},
          {"table_cumulative", false}}},
        {"density_kg_m3", d.particles.density_kg_m3}}},
      {"material",
       {{"youngs_modulus_Pa", m.youngs_modulus_Pa},
        {"poisson_ratio", m.poisson_ratio},
        {"friction", m.friction},
        {"restitution", m.restitution},
        {"cohesion_N_per_m", m.cohesion_N_per_m},
        {"wall_cohesion_N_per_m", m.wall_cohesion_N_per_m < 0 ? json(nullptr) : json(m.wall_cohesion_N_per_m)},
        {"cohesion_input", name_of(kCohesionInputs, false)},
        {"tangential_stiffness", name_of(kTangentialStiffness, m.tangential_stiffness)},
        {"friction_cap", name_of(kFrictionCaps, m.friction_cap)},
        {"cohesion_model", name_of(kCohesionModels, m.cohesion_model)},
        {"rolling_resistance", name_of(kRollingModels, m.rolling_resistance)},
        {"rolling_stiffness_N_per_m", nullptr},
        {"rolling_damping_N_s_per_m", nullptr},
        {"rolling_friction", nullptr}}},
      {"damping",
       {{"mode", name_of(kDampingModes, d.damping.mode)},
        {"gamma_n_from", name_of(kGammaFrom, GammaFrom::automatic)},
        {"gamma_n_per_m_s", nullptr},
        {"reference_radius_m", d.damping.reference_radius_m},
        {"reference_speed_m_per_s", d.damping.reference_speed_m_per_s}}},
      {"hopper",
       {{"included_angle_deg", d.hopper.included_angle_deg},
        {"top_width_m", d.hopper.top_width_m},
        {"height_m", d.hopper.height_m},
        {"orifice_m", d.hopper.orifice_m},
        {"throat_length_m", d.hopper.throat_length_m}}},
      {"fill",
       {{"batch_fraction", d.fill.batch_fraction},
        {"settle_speed_factor", d.fill.settle_speed_factor},
        {"max_time_s", number_or_auto(d.fill.max_time_s)}}},
      {"gravity_G", d.gravity_G},
      {"dt_s", number_or_auto(d.dt_s)},
      {"force_dt", d.force_dt},
      {"max_overlap_ratio", d.max_overlap_ratio},
      {"max_time_s", number_or_auto(d.max_time_s)},
      {"unclog_taps", d.unclog_taps},
      {"recirculate", d.recirculate},
      {"recirculate_grains", nullptr},
      {"seed", d.seed},
  };
}

json preset_defaults(const std::string& preset) {
  json tree = default_run_json();
  merge_checked(tree, preset_overrides(preset, "preset"));
  tree["preset"] = preset;
  return tree;
}

void merge_checked(json& base, const json& overrides, const std::string& path_prefix) {
  if (!overrides.is_object())
    throw InputError(path_prefix, std::string("expected an object, got ") + type_name(overrides));
  for (const auto& [key, value] : overrides.items()) {
    const std::string path = join(path_prefix, key);
    if (!base.contains(key)) throw InputError(path, "unknown key");
    json& target = base[key];
    if (target.is_object()) {
      merge_checked(target, value, path);
    } else {
      if (value.is_object()) throw InputError(path, "expected a value, got an object");
      target = value;
    }
  }
}

void apply_set(json& tree, const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set", "expected path=value, got \"" + assignment + "\"");
  const std::string path = assignment.substr(0, eq);
  json* node = find_path(tree, path);
  if (node == nullptr) throw InputError(path, "unknown key");
  json value = parse_value_text(assignment.substr(eq + 1));
  if (node->is_object()) {
    merge_checked(*node, value, path);
  } else {
    if (value.is_object()) throw InputError(path, "expected a value, got an object");
    *node = std::move(value);
  }
}

json resolve_run_json(const json& user, const std::vector<std::string>& sets, InertKeys inert,
                      const std::vector<std::string>& set_per_task) {
  if (!user.is_object()) throw InputError("", std::string("expected an object, got ") + type_name(user));
  std::string preset = default_run_json()["preset"];
  if (user.contains("preset")) {
    if (!user["preset"].is_string()) throw InputError("preset", "expected a string (paper|fast)");
    preset = user["preset"].get<std::string>();
  }
  for (const std::string& s : sets) {
    if (s.rfind("preset=", 0) == 0) {
      const json v = parse_value_text(s.substr(7));
      if (!v.is_string()) throw InputError("preset", "expected a string (paper|fast)");
      preset = v.get<std::string>();
    }
  }
  json tree = preset_defaults(preset);
  merge_checked(tree, user);
  tree["preset"] = preset;
  for (const std::string& s : sets) apply_set(tree, s);
  tree["preset"] = preset;
  // Validate now so every caller gets the error at resolution time.
  const engine::RunConfig typed = to_run_config(tree);
  if (inert == InertKeys::refuse) refuse_inert_keys(typed, tree, preset_defaults(preset), set_per_task);
  // The keys that say how a size table is read came after results were pinned (result JSONs,
  // task ids, checkpoints): without a table they have no effect, and at their defaults they stay
  // out of the resolved config, so that every config from before them resolves to the same text.
  if (typed.particles.diameter.distribution != engine::SizeDistribution::table) {
    json& sizes = tree["particles"]["diameter"];
    if (sizes["table_basis"].is_null()) sizes.erase("table_basis");
    if (sizes["table_cumulative"] == false) sizes.erase("table_cumulative");
  }
  // Likewise the contact law's later choices: DMT cohesion and no rolling resistance are the law
  // every earlier result ran, and at those defaults the keys stay out of the resolved config.
  // And recirculation: off is what every earlier result ran.
  if (!typed.recirculate && tree["recirculate_grains"].is_null()) {
    tree.erase("recirculate");
    tree.erase("recirculate_grains");
  }
  json& material = tree["material"];
  if (typed.material.cohesion_model == engine::CohesionModel::dmt) material.erase("cohesion_model");
  if (typed.material.rolling_resistance == engine::RollingModel::none) {
    bool constants_unset = true;
    for (const char* key : kRollingKeys) constants_unset = constants_unset && find_path(tree, key)->is_null();
    if (constants_unset) {
      material.erase("rolling_resistance");
      for (const char* key : kRollingKeys) material.erase(std::string(key).substr(9));
    }
  }
  return tree;
}

namespace {

// 2D random close packing of disks: a pile denser than this cannot be poured.
constexpr double kRandomClosePacking = 0.84;

// A hopper the fill could not fill is refused before a step: a disk as wide as the orifice (it
// could never leave; sizes in mm typed as metres land here) and more disk area than the hopper
// holds at random close packing. The sizes' mean area is taken from 4096 draws of the
// distribution, the same numbers every time.
void check_fillable(const engine::RunConfig& c) {
  const double d_max = engine::largest_diameter_m(c.particles.diameter);
  if (d_max >= c.hopper.orifice_m)
    throw InputError("particles.diameter", "the largest disk (" + significant_text(d_max, 3) +
                                               " m) is not narrower than hopper.orifice_m (" +
                                               significant_text(c.hopper.orifice_m, 3) +
                                               " m): it could never leave (sizes are in metres)");
  engine::Rng rng(1);
  constexpr int kDraws = 4096;
  double area = 0;
  for (int k = 0; k < kDraws; ++k) {
    const double d = engine::sample_diameter(c.particles.diameter, rng);
    area += 0.25 * std::numbers::pi * d * d / kDraws;
  }
  const engine::Hopper hopper = engine::make_hopper(c.hopper);
  const double room = kRandomClosePacking * hopper.area_below(hopper.y_top_m);
  const double capacity = room / area;
  if (c.particles.count > capacity)
    throw InputError("particles.count", std::to_string(c.particles.count) + " disks need " +
                                            significant_text(c.particles.count * area, 3) + " m^2 of disk area; the hopper holds " +
                                            significant_text(room, 3) + " m^2 at random close packing (about " +
                                            std::to_string(static_cast<long long>(capacity)) + " disks of these sizes)");
}

}  // namespace

engine::RunConfig to_run_config(const json& resolved) {
  using namespace engine;
  if (!resolved.is_object()) throw InputError("", "expected an object");
  // Structure first: unknown keys anywhere are errors.
  json shape = default_run_json();
  merge_checked(shape, resolved);

  const Reader r(resolved);
  RunConfig c;
  c.preset = r.at("preset").get<std::string>();
  preset_overrides(c.preset, "preset");

  c.particles.count = static_cast<int>(r.integer("particles.count", 1, 10'000'000));
  SizeParams& d = c.particles.diameter;
  d.distribution = r.choice("particles.diameter.distribution", kDistributions);
  d.min_m = r.positive("particles.diameter.min_m");
  d.max_m = r.positive("particles.diameter.max_m");
  if (d.max_m < d.min_m)
    throw InputError("particles.diameter.max_m", "must be >= particles.diameter.min_m");
  d.median_m = r.positive("particles.diameter.median_m");
  d.sigma = r.in_range("particles.diameter.sigma", 0.0, 3.0);
  const json& table = r.at("particles.diameter.table");
  if (!table.is_array()) throw InputError("particles.diameter.table", "expected an array of [diameter_m, fraction]");
  double total_fraction = 0.0;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const std::string p = "particles.diameter.table[" + std::to_string(i) + "]";
    const json& row = table[i];
    if (!row.is_array() || row.size() != 2 || !row[0].is_number() || !row[1].is_number())
      throw InputError(p, "expected [diameter_m, fraction]");
    const double dm = row[0].get<double>(), f = row[1].get<double>();
    if (!(dm > 0)) throw InputError(p, "diameter must be > 0");
    if (!(f >= 0)) throw InputError(p, "fraction must be >= 0");
    total_fraction += f;
    d.table.emplace_back(dm, f);
  }
  // Absent from a resolved config without a table (resolve_run_json): then at their defaults.
  const json* basis_key = find_path(resolved, "particles.diameter.table_basis");
  const bool basis_given = basis_key != nullptr && !basis_key->is_null();
  const TableBasis basis = basis_given ? r.choice("particles.diameter.table_basis", kTableBases) : TableBasis::number;
  const bool cumulative = find_path(resolved, "particles.diameter.table_cumulative") != nullptr &&
                          r.boolean("particles.diameter.table_cumulative");
  if (d.distribution == SizeDistribution::table) {
    if (!basis_given)
      throw InputError("particles.diameter.table_basis",
                       "required with distribution=table: \"number\" (each row's fraction of the disks) or \"mass\" "
                       "(of their mass, as sieve data usually are)");
    if (!(total_fraction > 0)) throw InputError("particles.diameter.table", "needs at least one row with fraction > 0");
    if (!cumulative && looks_cumulative(d.table)) {
      std::pair<double, double> largest{0.0, 0.0};  // the row of the largest diameter
      for (const auto& row : d.table)
        if (row.first >= largest.first) largest = row;
      const double last = largest.second;
      throw InputError("particles.diameter.table",
                       "looks cumulative (sorted by diameter the fractions never fall, reach " + Reader::format(last) +
                           " and sum to " + Reader::format(total_fraction) +
                           "): set particles.diameter.table_cumulative=true to difference it, or give per-size "
                           "fractions normalised to sum to 1");
    }
    // The one place a table becomes number fractions: the engine draws from these.
    d.table = number_fractions(d.table, basis, cumulative);
  }
  c.particles.density_kg_m3 = r.positive("particles.density_kg_m3");

  MaterialParams& m = c.material;
  m.youngs_modulus_Pa = r.positive("material.youngs_modulus_Pa");
  m.poisson_ratio = r.in_range("material.poisson_ratio", -0.99, 0.49);
  m.friction = r.in_range("material.friction", 0.0, 10.0);
  m.restitution = r.in_range("material.restitution", 0.01, 1.0);
  const bool lammps_gamma = r.choice("material.cohesion_input", kCohesionInputs);
  const double cohesion_scale = lammps_gamma ? 2.0 : 1.0;  // phi = 2 gamma (docs/model.md §2)
  m.cohesion_N_per_m = cohesion_scale * r.non_negative("material.cohesion_N_per_m");
  m.wall_cohesion_N_per_m = r.at("material.wall_cohesion_N_per_m").is_null()
                                ? m.cohesion_N_per_m
                                : cohesion_scale * r.non_negative("material.wall_cohesion_N_per_m");
  m.tangential_stiffness = r.choice("material.tangential_stiffness", kTangentialStiffness);
  m.friction_cap = r.choice("material.friction_cap", kFrictionCaps);
  // Absent (a resolved config leaves them out at their defaults): DMT, no rolling resistance.
  if (find_path(resolved, "material.cohesion_model") != nullptr)
    m.cohesion_model = r.choice("material.cohesion_model", kCohesionModels);
  if (find_path(resolved, "material.rolling_resistance") != nullptr)
    m.rolling_resistance = r.choice("material.rolling_resistance", kRollingModels);
  // Under rolling "none" the constants are inert, which refuse_inert_keys reports.
  if (m.rolling_resistance == engine::RollingModel::sds) {
    for (const char* key : kRollingKeys)
      if (find_path(resolved, key) == nullptr || r.at(key).is_null())
        throw InputError(key, "required when material.rolling_resistance is \"sds\"");
    m.rolling_stiffness_N_per_m = r.positive(kRollingKeys[0]);
    m.rolling_damping_N_s_per_m = r.non_negative(kRollingKeys[1]);
    m.rolling_friction = r.in_range(kRollingKeys[2], 0.0, 10.0);
  }

  DampingParams& dp = c.damping;
  dp.mode = r.choice("damping.mode", kDampingModes);
  const bool gamma_given = !r.at("damping.gamma_n_per_m_s").is_null();
  const GammaFrom from = r.choice("damping.gamma_n_from", kGammaFrom);
  // Under restitution damping these keys are inert, which refuse_inert_keys reports below.
  if (dp.mode == DampingMode::lammps_hertz_history) {
    if (from == GammaFrom::value && !gamma_given)
      throw InputError("damping.gamma_n_per_m_s", "required when damping.gamma_n_from is \"value\"");
    if (gamma_given && (from == GammaFrom::restitution || from == GammaFrom::paper_formula))
      throw InputError("damping.gamma_n_per_m_s", "given, but damping.gamma_n_from derives it; drop one");
  }
  dp.gamma_n_from = gamma_given                        ? GammaSource::value
                    : from == GammaFrom::paper_formula ? GammaSource::paper_formula
                                                       : GammaSource::restitution;
  if (gamma_given) dp.gamma_n_per_m_s = r.non_negative("damping.gamma_n_per_m_s");
  dp.reference_radius_m = r.positive("damping.reference_radius_m");
  dp.reference_speed_m_per_s = r.positive("damping.reference_speed_m_per_s");

  HopperParams& h = c.hopper;
  h.included_angle_deg = r.in_range("hopper.included_angle_deg", 1.0, 179.0);
  h.top_width_m = r.positive("hopper.top_width_m");
  h.height_m = r.positive("hopper.height_m");
  h.orifice_m = r.positive("hopper.orifice_m");
  h.throat_length_m = r.positive("hopper.throat_length_m");
  if (h.orifice_m >= h.top_width_m)
    throw InputError("hopper.orifice_m", "orifice (" + Reader::format(h.orifice_m) +
                                             " m) must be narrower than hopper.top_width_m (" +
                                             Reader::format(h.top_width_m) + " m)");
  const double cone_height = 0.5 * (h.top_width_m - h.orifice_m) /
                             std::tan(0.5 * h.included_angle_deg * 3.14159265358979323846 / 180.0);
  if (h.height_m <= cone_height)
    throw InputError("hopper.height_m", "must exceed the converging section's height " +
                                            Reader::format(cone_height) + " m");
  check_fillable(c);

  c.fill.batch_fraction = r.in_range("fill.batch_fraction", 1e-4, 1.0);
  c.fill.settle_speed_factor = r.positive("fill.settle_speed_factor");
  c.fill.max_time_s = r.positive_or_auto("fill.max_time_s");

  c.gravity_G = r.positive("gravity_G");
  if (c.gravity_G > 100) throw InputError("gravity_G", "must be <= 100 G");
  c.dt_s = r.positive_or_auto("dt_s");
  c.force_dt = r.boolean("force_dt");
  c.max_overlap_ratio = r.in_range("max_overlap_ratio", 1e-6, 1.0);
  c.max_time_s = r.positive_or_auto("max_time_s");
  c.unclog_taps = static_cast<int>(r.integer("unclog_taps", 0, 100000));
  // Absent (a resolved config leaves them out without recirculation): off, no grain count.
  if (find_path(resolved, "recirculate") != nullptr) c.recirculate = r.boolean("recirculate");
  if (const json* grains = find_path(resolved, "recirculate_grains"); grains != nullptr && !grains->is_null())
    c.recirculate_grains = r.integer("recirculate_grains", 1, 1'000'000'000'000LL);
  c.seed = static_cast<std::uint64_t>(r.integer("seed", 0, std::numeric_limits<long long>::max()));

  if (const std::string refusal = engine::dt_refusal(c); !refusal.empty()) throw InputError("dt_s", refusal);
  return c;
}

json with_values_used(json resolved, const engine::RunResult& result) {
  resolved["dt_s"] = result.dt_s;
  resolved["max_time_s"] = result.max_time_s;
  return resolved;
}

const char* json_type_name(const json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  return "an object";
}

json resolve_run_file(const std::string& path, const std::vector<std::string>& sets) {
  return resolve_run_json(path.empty() ? json::object() : read_json_file(path), sets);
}

json read_json_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a directory, not a JSON file");
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  // A key given twice in one object would silently keep the last value: refused, with its path.
  struct Level {
    std::set<std::string> keys;
    std::string path;
  };
  std::vector<Level> levels;
  std::string last_key;
  const json::parser_callback_t refuse_duplicates = [&](int, json::parse_event_t event, json& parsed) {
    using E = json::parse_event_t;
    if (event == E::object_start || event == E::array_start) {
      // The new level's path: the key it is the value of, or "[]" for an element of an array.
      std::string at = levels.empty() ? "" : levels.back().path;
      if (!levels.empty()) at += last_key.empty() ? "[]" : (at.empty() ? "" : ".") + last_key;
      levels.push_back({{}, at});
      last_key.clear();
    } else if (event == E::object_end || event == E::array_end) {
      levels.pop_back();
      last_key.clear();
    } else if (event == E::key) {
      const std::string key = parsed.get<std::string>();
      if (!levels.back().keys.insert(key).second)
        throw InputError(path, "duplicate key \"" + (levels.back().path.empty() ? key : levels.back().path + "." + key) +
                                   "\" (a JSON object may give each key once)");
      last_key = key;
    } else if (event == E::value) {
      last_key.clear();
    }
    return true;
  };
  try {
    return json::parse(buffer.str(), refuse_duplicates);
  } catch (const json::parse_error& e) {
    const std::string what = e.what();
    throw InputError(path, "invalid JSON (" + what.substr(what.find(']') + 2) + ")");
  }
}

}  // namespace clogmap::config
