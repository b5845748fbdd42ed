#include "engine/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace clogmap::engine {

SimulationSetup default_simulation_setup(const RunConfig& config) {
  const double d_min = smallest_diameter_m(config.particles.diameter);
  const double d_mean = mean_diameter_m(config.particles.diameter);
  // A skin of a tenth of the mean diameter keeps rebuilds rare (a disk at 1 m/s crosses it in
  // ~100 steps of the fast preset) while adding few pairs.
  const double skin = std::max(0.1 * d_mean, 0.5 * d_min);
  return {.material = derive_material(config),
          .dt_s = config.dt_s > 0 ? config.dt_s : auto_time_step(config),
          .gravity_m_per_s2 = gravity_m_per_s2(config),
          .walls = {},
          .skin_m = skin,
          .cell_size_m = d_mean + skin,
          .capacity = 0,
          .max_overlap_ratio = config.max_overlap_ratio,
          .instruction_set = instruction_set_from_environment()};
}

SimulationSetup few_disks_setup(const RunConfig& config, double radius_m, std::size_t capacity) {
  SimulationSetup s = default_simulation_setup(config);
  s.gravity_m_per_s2 = 0.0;
  s.skin_m = 0.5 * radius_m;
  s.cell_size_m = 4 * radius_m;
  s.capacity = capacity;
  return s;
}

void Particles::reserve(std::size_t n) {
  for (auto* v : {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &radius, &mass, &inv_mass, &inv_inertia}) v->reserve(n);
  id.reserve(n);
}

Simulation::Simulation(SimulationSetup setup)
    : setup_(std::move(setup)),
      wall_active_(setup_.walls.size(), true),
      skin_m_(setup_.skin_m) {
  pair_state_.stored = stored_fields(setup_.material.law);
  wall_state_.stored = stored_fields(setup_.material.wall_law);
  const std::size_t n = setup_.capacity;
  p_.reserve(n);
  removed_.reserve(n);
  // ~3 neighbours per disk in a dense 2D packing, plus the skin's: reserve generously.
  for (auto* v : {&pair_i_, &pair_j_}) v->reserve(8 * n);
  for (auto* v : {&pair_radius_sum_, &pair_radius_i_, &pair_radius_j_}) v->reserve(8 * n);
  pair_const_.reserve(8 * n);
  pair_state_.reserve(8 * n);
  found_.reserve(8 * n);
  for (auto* v : {&wall_i_, &wall_w_}) v->reserve(n);
  wall_const_.reserve(n);
  wall_state_.reserve(n);
  for (auto* v : {&wall_ax_, &wall_ay_, &wall_ex_, &wall_ey_, &wall_length_sq_}) v->reserve(n);
  wall_owns_.reserve(n);
  remap_.reserve(n);
  order_.reserve(n);
  scratch_.reserve(n);
  id_scratch_.reserve(n);
  carry_.reserve(8 * n);
}

void Simulation::add_particle(double x, double y, double radius, double vx, double vy, double omega) {
  const double mass = sphere_mass(radius, setup_.material.density_kg_m3);
  p_.x.push_back(x);
  p_.y.push_back(y);
  p_.vx.push_back(vx);
  p_.vy.push_back(vy);
  p_.omega.push_back(omega);
  p_.fx.push_back(0);
  p_.fy.push_back(0);
  p_.torque.push_back(0);
  p_.radius.push_back(radius);
  p_.mass.push_back(mass);
  p_.inv_mass.push_back(1.0 / mass);
  p_.inv_inertia.push_back(1.0 / (0.4 * mass * radius * radius));  // sphere: I = 2/5 m R^2
  p_.id.push_back(next_id_++);
  removed_.push_back(0);
  needs_rebuild_ = true;
  forces_valid_ = false;
}

void Simulation::remove_particle(std::size_t index) {
  removed_[index] = 1;
  needs_rebuild_ = true;
}

void Simulation::set_wall_active(std::size_t wall, bool active) {
  wall_active_[wall] = active;
  needs_rebuild_ = true;
  forces_valid_ = false;
}

std::string Simulation::overlap_limit_text() const {
  std::ostringstream out;
  out << 100.0 * setup_.max_overlap_ratio << "% (max_overlap_ratio)";
  return out.str();
}

void Simulation::flag_instability(const std::string& what, std::size_t particle, double value) {
  if (!instability_.empty()) return;
  std::ostringstream out;
  out << what << " at step " << steps_ << " (t = " << time_ << " s), particle id "
      << (particle < p_.id.size() ? p_.id[particle] : 0) << ", value " << value;
  instability_ = out.str();
}

void Simulation::adapt_skin() {
  // Fast disks (free fall below the throat) set the rebuild rate through the drift bound; a
  // wider skin then costs fewer extra pairs than the rebuilds it saves, up to 4x the base.
  // A slow pile (the fill) rebuilds rarely: a narrower skin, down to a quarter of the base,
  // lists fewer open pairs for the same cost in rebuilds.
  const std::int64_t interval = steps_ - steps_at_rebuild_;
  if (interval < kFewestStepsPerRebuild) {
    skin_m_ = std::min(skin_m_ * 1.25, 4.0 * setup_.skin_m);
  } else if (interval > 8 * kFewestStepsPerRebuild) {
    skin_m_ = std::max(skin_m_ / 1.25, 0.25 * setup_.skin_m);
  }
}

void Simulation::reorder(bool by_cell) {
  const std::size_t n_old = p_.size();
  order_.clear();
  if (by_cell) {
    // Cells in rows across the shorter side of the box, rows along the longer: a disk's
    // partners then lie within about one row of it in memory, the fewest disks any such
    // order allows. That window is what the pair loop's gathers keep in cache: a wide pile
    // sorted across its width would put a whole width of disks between vertical neighbours.
    double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
    for (std::size_t i = 0; i < n_old; ++i) {
      xmin = std::min(xmin, p_.x[i]);
      xmax = std::max(xmax, p_.x[i]);
      ymin = std::min(ymin, p_.y[i]);
      ymax = std::max(ymax, p_.y[i]);
    }
    const double inv_cell = 1.0 / setup_.cell_size_m;
    const bool rows_across_x = ymax - ymin >= xmax - xmin;
    const auto row_cells = static_cast<std::uint64_t>((rows_across_x ? xmax - xmin : ymax - ymin) * inv_cell) + 1;
    for (std::size_t i = 0; i < n_old; ++i) {
      if (removed_[i]) continue;
      const auto cx = static_cast<std::uint64_t>((p_.x[i] - xmin) * inv_cell);
      const auto cy = static_cast<std::uint64_t>((p_.y[i] - ymin) * inv_cell);
      const std::uint64_t cell = rows_across_x ? cy * row_cells + cx : cx * row_cells + cy;
      order_.push_back(cell << 24 | i);  // cell, then old index
    }
    std::sort(order_.begin(), order_.end());
    for (auto& entry : order_) entry &= (1u << 24) - 1;
  } else {
    for (std::size_t i = 0; i < n_old; ++i)
      if (!removed_[i]) order_.push_back(i);
  }
  const std::size_t n = order_.size();
  remap_.assign(n_old, -1);
  for (std::size_t k = 0; k < n; ++k) remap_[order_[k]] = static_cast<std::int64_t>(k);
  for (auto* v : {&p_.x, &p_.y, &p_.vx, &p_.vy, &p_.omega, &p_.fx, &p_.fy, &p_.torque, &p_.radius, &p_.mass,
                  &p_.inv_mass, &p_.inv_inertia}) {
    scratch_.resize(n);
    for (std::size_t k = 0; k < n; ++k) scratch_[k] = (*v)[order_[k]];
    std::swap(*v, scratch_);
  }
  id_scratch_.resize(n);
  for (std::size_t k = 0; k < n; ++k) id_scratch_[k] = p_.id[order_[k]];
  std::swap(p_.id, id_scratch_);
  removed_.assign(n, 0);
}

void Simulation::bin_walls() {
  // A disk can only touch a segment whose x-range, widened by the largest radius plus the
  // skin, covers its centre: bin the active segments by those ranges (each bin lists them in
  // ascending order, as the wall list wants), so that the rebuild tests a disk against the
  // few walls near it, not against every wall.
  double r_max = 0;
  for (const double r : p_.radius) r_max = std::max(r_max, r);
  const double reach = contact_reach_m(setup_.material.wall_law, r_max, r_max) + skin_m_;
  double lo = 1e300, hi = -1e300;
  std::size_t active = 0;
  for (std::size_t w = 0; w < setup_.walls.size(); ++w) {
    if (!wall_active_[w]) continue;
    const Segment& s = setup_.walls[w];
    lo = std::min(lo, std::min(s.ax, s.bx) - reach);
    hi = std::max(hi, std::max(s.ax, s.bx) + reach);
    ++active;
  }
  const std::size_t bins = active == 0 ? 0 : std::min<std::size_t>(4 * active, 4096);
  wall_bin_start_.assign(bins + 1, 0);
  if (bins == 0) return;
  wall_bins_x0_m_ = lo;
  wall_bins_inv_width_ = static_cast<double>(bins) / (hi - lo);
  auto bin_range = [&](const Segment& s) {
    const auto bin = [&](double x) {
      return std::min(bins - 1, static_cast<std::size_t>(std::max(0.0, (x - lo) * wall_bins_inv_width_)));
    };
    return std::pair{bin(std::min(s.ax, s.bx) - reach), bin(std::max(s.ax, s.bx) + reach)};
  };
  for (std::size_t w = 0; w < setup_.walls.size(); ++w) {
    if (!wall_active_[w]) continue;
    const auto [b0, b1] = bin_range(setup_.walls[w]);
    for (std::size_t b = b0; b <= b1; ++b) ++wall_bin_start_[b + 1];
  }
  for (std::size_t b = 0; b < bins; ++b) wall_bin_start_[b + 1] += wall_bin_start_[b];
  wall_bin_items_.resize(wall_bin_start_[bins]);
  wall_bin_fill_.assign(wall_bin_start_.begin(), wall_bin_start_.end() - 1);
  for (std::uint32_t w = 0; w < setup_.walls.size(); ++w) {
    if (!wall_active_[w]) continue;
    const auto [b0, b1] = bin_range(setup_.walls[w]);
    for (std::size_t b = b0; b <= b1; ++b) wall_bin_items_[wall_bin_fill_[b]++] = w;
  }
}

void Simulation::rebuild() {
  ++rebuilds_;
  const std::size_t n_old = p_.size();
  for (std::size_t i = 0; i < n_old; ++i)
    if (!std::isfinite(p_.x[i]) || !std::isfinite(p_.y[i]) || !std::isfinite(p_.vx[i]) || !std::isfinite(p_.vy[i])) {
      flag_instability("non-finite state", i, p_.x[i]);
      return;
    }

  const bool any_removed = std::find(removed_.begin(), removed_.end(), 1) != removed_.end();
  const bool resort = rebuilds_ % kSortEveryRebuilds == 1;
  if (any_removed || resort) reorder(resort);
  const bool reindexed = any_removed || resort;
  auto remap = [&](std::uint32_t i) -> std::int64_t { return reindexed ? remap_[i] : static_cast<std::int64_t>(i); };
  const std::size_t n = p_.size();
  const DerivedMaterial& mat = setup_.material;

  // --- particle pairs ---
  carry_.clear();
  for (std::size_t k = 0; k < pair_i_.size(); ++k) {
    if (pair_state_.zero(k)) continue;  // nothing to carry
    std::int64_t i = remap(pair_i_[k]), j = remap(pair_j_[k]);
    if (i < 0 || j < 0) continue;
    ContactState state = pair_state_.at(k);
    // Swapping i and j reverses n, t and v_i - v_j alike, so the scalar spring along t (and
    // the force it gives on each disk) is the same in either order: it carries over as it is.
    // A field that follows omega_i - omega_j (the rolling spring) changes sign.
    if (i > j) {
      std::swap(i, j);
      for (const StateField& field : kStateFields)
        if (field.odd_under_exchange) state.*field.member = -(state.*field.member);
    }
    carry_.push_back({static_cast<std::uint64_t>(i) << 32 | static_cast<std::uint64_t>(j), state});
  }
  if (resort) std::sort(carry_.begin(), carry_.end(), [](const Carried& a, const Carried& b) { return a.key < b.key; });
  finder_.find_pairs(p_.x.data(), p_.y.data(), p_.radius.data(), n, mat.law, skin_m_, setup_.cell_size_m, found_);
  pair_i_.clear();
  pair_j_.clear();
  for (auto* v : {&pair_radius_sum_, &pair_radius_i_, &pair_radius_j_}) v->clear();
  pair_const_.clear();
  pair_state_.clear();
  std::size_t cursor = 0;
  for (const PairIndex& pair : found_) {
    const std::uint64_t key = static_cast<std::uint64_t>(pair.i) << 32 | pair.j;
    while (cursor < carry_.size() && carry_[cursor].key < key) ++cursor;
    const bool carried = cursor < carry_.size() && carry_[cursor].key == key;
    pair_i_.push_back(pair.i);
    pair_j_.push_back(pair.j);
    const double radius_sum = p_.radius[pair.i] + p_.radius[pair.j];
    pair_radius_sum_.push_back(radius_sum);
    pair_radius_i_.push_back(p_.radius[pair.i]);
    pair_radius_j_.push_back(p_.radius[pair.j]);
    pair_const_.push_back(mat.law,
                          pair_constants(mat, p_.radius[pair.i], p_.radius[pair.j], p_.mass[pair.i], p_.mass[pair.j]),
                          radius_sum);
    pair_state_.push_back(carried ? carry_[cursor].state : ContactState{});
  }

  // --- particle-wall contacts ---
  carry_.clear();
  for (std::size_t k = 0; k < wall_i_.size(); ++k) {
    if (wall_state_.zero(k)) continue;
    const std::int64_t i = remap(wall_i_[k]);
    if (i < 0) continue;
    carry_.push_back({static_cast<std::uint64_t>(i) << 32 | wall_w_[k], wall_state_.at(k)});
  }
  if (resort) std::sort(carry_.begin(), carry_.end(), [](const Carried& a, const Carried& b) { return a.key < b.key; });
  wall_i_.clear();
  wall_w_.clear();
  wall_const_.clear();
  wall_state_.clear();
  for (auto* v : {&wall_ax_, &wall_ay_, &wall_ex_, &wall_ey_, &wall_length_sq_}) v->clear();
  wall_owns_.clear();
  cursor = 0;
  bin_walls();
  for (std::uint32_t i = 0; i < n; ++i) {
    const double bin_position = (p_.x[i] - wall_bins_x0_m_) * wall_bins_inv_width_;
    if (!(bin_position >= 0.0 && bin_position < static_cast<double>(wall_bin_start_.size() - 1))) continue;
    const auto bin = static_cast<std::size_t>(bin_position);
    for (std::uint32_t k = wall_bin_start_[bin]; k < wall_bin_start_[bin + 1]; ++k) {
      const std::uint32_t w = wall_bin_items_[k];
      const WallProximity prox = wall_proximity(setup_.walls[w], p_.x[i], p_.y[i]);
      if (prox.distance_m >= contact_reach_m(mat.wall_law, p_.radius[i], p_.radius[i]) + skin_m_) continue;
      const std::uint64_t key = static_cast<std::uint64_t>(i) << 32 | w;
      while (cursor < carry_.size() && carry_[cursor].key < key) ++cursor;
      const bool carried = cursor < carry_.size() && carry_[cursor].key == key;
      const double r = p_.radius[i];
      wall_i_.push_back(i);
      wall_w_.push_back(w);
      wall_const_.push_back(mat.wall_law, contact_constants(mat, r, p_.mass[i]), r);
      wall_state_.push_back(carried ? carry_[cursor].state : ContactState{});
      const Segment& segment = setup_.walls[w];
      const double ex = segment.bx - segment.ax, ey = segment.by - segment.ay;
      wall_ax_.push_back(segment.ax);
      wall_ay_.push_back(segment.ay);
      wall_ex_.push_back(ex);
      wall_ey_.push_back(ey);
      wall_length_sq_.push_back(ex * ex + ey * ey);  // as wall_offset forms them
      wall_owns_.push_back((segment.owns_a ? 1u : 0u) | (segment.owns_b ? 2u : 0u));
    }
  }
  drift_since_rebuild_m_ = 0;
  steps_at_rebuild_ = steps_;
  needs_rebuild_ = false;
}

std::size_t Simulation::pair_chunks() const {
  return (pair_i_.size() + PairBlock::kCapacity - 1) / PairBlock::kCapacity;
}

void Simulation::pair_chunk(std::size_t chunk, StepFlags& flags) {
  // Three passes over the chunk: find and pack the touching pairs with their constants and
  // state (branch-free compaction), gather their disks' inputs, evaluate the law in vector
  // lanes; then scatter the forces in list order, so the sums are those of a plain loop over
  // the pairs. R_eff and the damping constant come from the rebuild: formed in the lanes
  // they cost three of the nine square roots and divisions there, and the divider is what the
  // lanes wait on.
  PairBlock& b = *block_;
  const std::size_t begin = chunk * PairBlock::kCapacity;
  const std::size_t end = std::min(pair_i_.size(), begin + PairBlock::kCapacity);
  const PairSources sources{p_.x.data(),     p_.y.data(),      p_.vx.data(),   p_.vy.data(),
                            p_.omega.data(), p_.radius.data(), p_.size(),      pair_i_.data(), pair_j_.data(),
                            pair_radius_sum_.data(), pair_radius_i_.data(), pair_radius_j_.data(),
                            pair_const_, pair_state_};
  const ContactLaw& law = setup_.material.law;
  pack_pair_block(setup_.instruction_set, law, sources, begin, end, b);
  evaluate_pair_block(setup_.instruction_set, law, setup_.dt_s, b);
  with_stored_fields(law, [&]<unsigned kStored>() { scatter_pairs<kStored>(flags); });
}

template <unsigned kStored>
void Simulation::scatter_pairs(StepFlags& flags) {
  double* __restrict fx = p_.fx.data();
  double* __restrict fy = p_.fy.data();
  double* __restrict tq = p_.torque.data();
  const StateView state(pair_state_);
  const PairBlock& b = *block_;
  // Below the running maximum no ratio is needed: neither a flag nor a new maximum.
  const double limit = std::min(setup_.max_overlap_ratio, max_overlap_ratio_seen_);
  // The lanes come sorted by i, and j > i: while i stays the same, no lane writes its sums but
  // its own, so they are carried in registers and stored once per disk (the same additions in
  // the same order, without a store-to-load wait per lane).
  if (b.count == 0) return;
  std::uint32_t current = b.disk_i[0];
  double sum_x = fx[current], sum_y = fy[current], sum_torque = tq[current];
  for (std::size_t l = 0; l < b.count; ++l) {
    const std::uint32_t k = b.pair[l], i = b.disk_i[l], j = b.disk_j[l];
    store_lane_state<kStored>(b, l, state, k);
    if (i != current) {
      fx[current] = sum_x;
      fy[current] = sum_y;
      tq[current] = sum_torque;
      current = i;
      sum_x = fx[i];
      sum_y = fy[i];
      sum_torque = tq[i];
    }
    sum_x += b.force_x[l];
    sum_y += b.force_y[l];
    fx[j] -= b.force_x[l];
    fy[j] -= b.force_y[l];
    sum_torque -= b.torque_i[l];
    tq[j] -= b.torque_j[l];
    // The ratio only where it may be the step's flag or a new maximum: a division per pair
    // costs as much as a square root in the lanes.
    if (b.overlap[l] > limit * b.effective_radius[l]) {
      const double ratio = b.overlap[l] / b.effective_radius[l];
      if (ratio > flags.worst_ratio) {
        flags.worst_ratio = ratio;
        flags.worst = i;
      }
    }
  }
  fx[current] = sum_x;
  fy[current] = sum_y;
  tq[current] = sum_torque;
}

void Simulation::wall_contacts(std::size_t begin, std::size_t end, StepFlags& flags) {
  // Entries [begin, end) of the wall list, in the pair loop's scheme (pack_wall_block): a wall
  // contact is a pair with a disk of zero radius, mass and speed at the closest point; the
  // forces are added in list order, so the bits are those of a scalar loop over the entries.
  const WallSources sources{p_.x.data(),      p_.y.data(),      p_.vx.data(),    p_.vy.data(),
                            p_.omega.data(),  p_.radius.data(), wall_i_.data(),  wall_ax_.data(),
                            wall_ay_.data(),  wall_ex_.data(),  wall_ey_.data(), wall_length_sq_.data(),
                            wall_owns_.data(), wall_const_,     wall_state_};
  PairBlock& b = *block_;
  const ContactLaw& law = setup_.material.wall_law;
  for (std::size_t first = begin; first < end; first += PairBlock::kCapacity) {
    pack_wall_block(setup_.instruction_set, law, sources, first, std::min(end, first + PairBlock::kCapacity), b);
    evaluate_pair_block(setup_.instruction_set, law, setup_.dt_s, b);
    with_stored_fields(law, [&]<unsigned kStored>() { scatter_walls<kStored>(flags); });
  }
}

template <unsigned kStored>
void Simulation::scatter_walls(StepFlags& flags) {
  const StateView state(wall_state_);
  const PairBlock& b = *block_;
  const double wall_limit = std::min(setup_.max_overlap_ratio, max_overlap_ratio_seen_);
  for (std::size_t l = 0; l < b.count; ++l) {
    const std::uint32_t entry = b.pair[l], i = b.disk_i[l];
    store_lane_state<kStored>(b, l, state, entry);
    p_.fx[i] += b.force_x[l];
    p_.fy[i] += b.force_y[l];
    p_.torque[i] -= b.torque_i[l];
    if (b.overlap[l] > wall_limit * b.radius_i[l])
      flags.wall_worst_ratio = std::max(flags.wall_worst_ratio, b.overlap[l] / b.radius_i[l]);
    if (b.overlap[l] > setup_.max_overlap_ratio * b.radius_i[l] && !flags.wall_flagged) {
      flags.wall_flagged = true;
      flags.wall_flag_particle = i;
      flags.wall_flag_ratio = b.overlap[l] / b.radius_i[l];
    }
  }
}

void Simulation::flag_step(const StepFlags& flags) {
  max_overlap_ratio_seen_ = std::max({max_overlap_ratio_seen_, flags.worst_ratio, flags.wall_worst_ratio});
  // The worst pair overlap first, then the first wall in the list. The message is built only
  // for the first instability: the bench goes on past overlap flags.
  if (flags.worst_ratio > setup_.max_overlap_ratio && !unstable())
    flag_instability("overlap above " + overlap_limit_text() + " of R_eff", flags.worst, flags.worst_ratio);
  if (flags.wall_flagged && !unstable())
    flag_instability("wall overlap above " + overlap_limit_text() + " of R", flags.wall_flag_particle,
                     flags.wall_flag_ratio);
}

void Simulation::compute_forces() {
  std::fill(p_.fx.begin(), p_.fx.end(), 0.0);
  std::fill(p_.fy.begin(), p_.fy.end(), 0.0);
  std::fill(p_.torque.begin(), p_.torque.end(), 0.0);
  if (needs_rebuild_) rebuild();
  StepFlags flags;
  for (std::size_t c = 0; c < pair_chunks(); ++c) pair_chunk(c, flags);
  wall_contacts(0, wall_i_.size(), flags);
  flag_step(flags);
  forces_valid_ = true;
}

namespace {

struct KickArrays {
  double *x, *y, *vx, *vy, *omega, *fx, *fy, *torque;
  const double *inv_mass, *inv_inertia;
};

// `kicks` half-kicks of disks [begin, end), then, if `drift`, the drift and the forces zeroed
// for the next step's sum; returns the fastest |v|^2 after the drift (0: none).
template <int kKicks, bool kDrift>
[[gnu::always_inline]] inline double kick_disks(const KickArrays& a, double dt, double g, std::size_t begin,
                                                std::size_t end) {
  const double half = 0.5 * dt;
  double* __restrict x = a.x;
  double* __restrict y = a.y;
  double* __restrict vx = a.vx;
  double* __restrict vy = a.vy;
  double* __restrict w = a.omega;
  double* __restrict fx = a.fx;
  double* __restrict fy = a.fy;
  double* __restrict tq = a.torque;
  const double* __restrict im = a.inv_mass;
  const double* __restrict ii = a.inv_inertia;
  double vmax_sq = 0;
#pragma omp simd reduction(max : vmax_sq)
  for (std::size_t i = begin; i < end; ++i) {
    double u = vx[i], v = vy[i], o = w[i];
    for (int k = 0; k < kKicks; ++k) {
      u += half * fx[i] * im[i];
      v += half * (fy[i] * im[i] - g);
      o += half * tq[i] * ii[i];
    }
    vx[i] = u;
    vy[i] = v;
    w[i] = o;
    if constexpr (kDrift) {
      x[i] += dt * u;
      y[i] += dt * v;
      fx[i] = 0;
      fy[i] = 0;
      tq[i] = 0;
      const double v_sq = u * u + v * v;
      vmax_sq = v_sq > vmax_sq ? v_sq : vmax_sq;
    }
  }
  return vmax_sq;
}

// One instance per instruction set, as the pair block's law: the kicks stream ten arrays, and
// the baseline's two lanes cost 8 % of a step (bench/HISTORY.md).
template <int kKicks, bool kDrift>
[[gnu::target("avx512f")]] double kick_avx512(const KickArrays& a, double dt, double g, std::size_t begin,
                                              std::size_t end) {
  return kick_disks<kKicks, kDrift>(a, dt, g, begin, end);
}
template <int kKicks, bool kDrift>
[[gnu::target("avx2")]] double kick_avx2(const KickArrays& a, double dt, double g, std::size_t begin, std::size_t end) {
  return kick_disks<kKicks, kDrift>(a, dt, g, begin, end);
}
template <int kKicks, bool kDrift>
double kick_baseline(const KickArrays& a, double dt, double g, std::size_t begin, std::size_t end) {
  return kick_disks<kKicks, kDrift>(a, dt, g, begin, end);
}
template <int kKicks, bool kDrift>
double kick_on(InstructionSet set, const KickArrays& a, double dt, double g, std::size_t begin, std::size_t end) {
  switch (set) {
    case InstructionSet::avx512: return kick_avx512<kKicks, kDrift>(a, dt, g, begin, end);
    case InstructionSet::avx2: return kick_avx2<kKicks, kDrift>(a, dt, g, begin, end);
    case InstructionSet::scalar: break;
  }
  return kick_baseline<kKicks, kDrift>(a, dt, g, begin, end);
}

}  // namespace

double Simulation::kick(Kick kind, std::size_t begin, std::size_t end) {
  // open: a step's first half-kick, the drift, and the forces zeroed for the step's sum.
  // close: the step's second half-kick. close_and_open: one step's closing half-kick and the
  // next step's opening one in the same pass, added one after the other as two passes would.
  const KickArrays a{p_.x.data(),  p_.y.data(),      p_.vx.data(),       p_.vy.data(),        p_.omega.data(),
                     p_.fx.data(), p_.fy.data(),     p_.torque.data(),   p_.inv_mass.data(),  p_.inv_inertia.data()};
  const double dt = setup_.dt_s, g = setup_.gravity_m_per_s2;
  const InstructionSet set = setup_.instruction_set;
  switch (kind) {
    case Kick::open: return kick_on<1, true>(set, a, dt, g, begin, end);
    case Kick::close_and_open: return kick_on<2, true>(set, a, dt, g, begin, end);
    case Kick::close: return kick_on<1, false>(set, a, dt, g, begin, end);
  }
  return 0;
}

void Simulation::end_of_drift(double vmax_sq) {
  time_ += setup_.dt_s;
  drift_since_rebuild_m_ += std::sqrt(vmax_sq) * setup_.dt_s;
  if (2.0 * drift_since_rebuild_m_ < skin_m_) return;  // NaN: rebuild, which flags it
  needs_rebuild_ = true;
  adapt_skin();
}

double Simulation::forces_and_kick(Kick kind) {
  // The forces of every listed pair and wall contact, summed in list order; each disk is kicked
  // as soon as its forces are complete, while its data is still in cache. The list is sorted
  // by i (i < j), so after the chunks before chunk c every disk below that chunk's first i is
  // complete: its pairs as i and as j, and (walls are sorted by disk) its wall contacts.
  constexpr std::size_t kChunksPerKick = 8;
  const std::size_t n = p_.size(), chunks = pair_chunks();
  StepFlags flags;
  double vmax_sq = 0;
  std::size_t chunk = 0, kicked = 0, wall = 0;
  while (kicked < n) {
    for (const std::size_t stop = std::min(chunks, chunk + kChunksPerKick); chunk < stop; ++chunk)
      pair_chunk(chunk, flags);
    const std::size_t complete = chunk < chunks ? pair_i_[chunk * PairBlock::kCapacity] : n;
    if (complete <= kicked) continue;
    const std::size_t wall_end = static_cast<std::size_t>(
        std::lower_bound(wall_i_.begin() + static_cast<std::ptrdiff_t>(wall), wall_i_.end(), complete) - wall_i_.begin());
    wall_contacts(wall, wall_end, flags);
    wall = wall_end;
    vmax_sq = std::max(vmax_sq, kick(kind, kicked, complete));
    kicked = complete;
  }
  flag_step(flags);
  return vmax_sq;
}

template <typename Self, typename F>
void Simulation::state_fields(Self& s, F&& field) {
  field(s.setup_.gravity_m_per_s2);
  field(s.wall_active_);
  for (auto* v : {&s.p_.x, &s.p_.y, &s.p_.vx, &s.p_.vy, &s.p_.omega, &s.p_.fx, &s.p_.fy, &s.p_.torque, &s.p_.radius,
                  &s.p_.mass, &s.p_.inv_mass, &s.p_.inv_inertia})
    field(*v);
  field(s.p_.id);
  field(s.removed_);
  field(s.next_id_);
  field(s.needs_rebuild_);
  field(s.forces_valid_);
  field(s.skin_m_);
  field(s.drift_since_rebuild_m_);
  field(s.steps_at_rebuild_);
  field(s.pair_i_);
  field(s.pair_j_);
  for (auto* v : {&s.pair_radius_sum_, &s.pair_const_.effective_radius, &s.pair_const_.damping, &s.pair_const_.reach,
                  &s.wall_const_.effective_radius, &s.wall_const_.damping, &s.wall_const_.reach})
    field(*v);
  for (auto& column : s.pair_state_.field) field(column);
  for (auto& column : s.wall_state_.field) field(column);
  field(s.wall_i_);
  field(s.wall_w_);
  for (auto* v : {&s.wall_ax_, &s.wall_ay_, &s.wall_ex_, &s.wall_ey_, &s.wall_length_sq_}) field(*v);
  field(s.wall_owns_);
  field(s.wall_bin_start_);
  field(s.wall_bin_items_);
  field(s.wall_bin_fill_);
  field(s.wall_bins_x0_m_);
  field(s.wall_bins_inv_width_);
  field(s.time_);
  field(s.steps_);
  field(s.particle_steps_);
  field(s.rebuilds_);
  field(s.instability_);
  field(s.max_overlap_ratio_seen_);
}

void Simulation::save_state(StateWriter& out) const {
  state_fields(*this, [&](const auto& value) { out.put(value); });
}

void Simulation::load_state(StateReader& in) {
  state_fields(*this, [&](auto& value) { in.get(value); });
  if (wall_active_.size() != setup_.walls.size()) throw std::runtime_error("run state: another hopper's walls");
  // The list's radii are the disks' own, so a checkpoint need not carry them (and its format
  // stays that of the runs that wrote checkpoints before the columns existed).
  for (auto* v : {&pair_radius_i_, &pair_radius_j_}) v->clear();
  for (std::size_t k = 0; k < pair_i_.size(); ++k) {
    pair_radius_i_.push_back(p_.radius[pair_i_[k]]);
    pair_radius_j_.push_back(p_.radius[pair_j_[k]]);
  }
}

void Simulation::step(int count) {
  // Velocity Verlet (LAMMPS fix nve/sphere): half-kick and drift on the forces at hand, new
  // forces, second half-kick. One step's closing half-kick and the next one's opening half-kick
  // and drift go in one pass over the disks, added one after the other as two passes would.
  // A list marked for a rebuild (removals, the drift bound) is rebuilt after a drift.
  if (count <= 0) return;
  if (!forces_valid_) compute_forces();
  end_of_drift(kick(Kick::open, 0, p_.size()));
  for (int s = 0; s < count; ++s) {
    if (needs_rebuild_) rebuild();  // may remove disks: sizes are taken afresh
    const bool last = s + 1 == count;
    const double vmax_sq = forces_and_kick(last ? Kick::close : Kick::close_and_open);
    ++steps_;
    particle_steps_ += p_.size();
    if (!last) end_of_drift(vmax_sq);
  }
  forces_valid_ = true;
}

}  // namespace clogmap::engine
