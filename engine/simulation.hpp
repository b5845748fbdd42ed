// The state of one simulation and its time step: disks in structure-of-arrays form, a Verlet
// pair list with tangential history, particle-wall contacts, velocity Verlet with rotation
// (as LAMMPS fix nve/sphere, 2D). Knows no hopper protocol: fill and run drive it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/contact.hpp"
#include "engine/huge_pages.hpp"
#include "engine/instruction_set.hpp"
#include "engine/material.hpp"
#include "engine/neighbors.hpp"
#include "engine/pair_block.hpp"
#include "engine/state_io.hpp"
#include "engine/walls.hpp"

namespace clogmap::engine {

struct Particles {
  HugePageVector<double> x, y, vx, vy, omega;   // [m], [m/s], [rad/s]
  HugePageVector<double> fx, fy, torque;        // [N], [N m]
  HugePageVector<double> radius, mass, inv_mass, inv_inertia;
  std::vector<std::uint32_t> id;                // insertion order, stable across removals
  std::size_t size() const { return x.size(); }
  void reserve(std::size_t n);
};

// What a simulation is made of. Start from default_simulation_setup() and set fields by name.
struct SimulationSetup {
  DerivedMaterial material;
  double dt_s;
  double gravity_m_per_s2;  // along -y
  std::vector<Segment> walls;
  double skin_m;       // Verlet skin; grows up to 4x when rebuilds come too often
  double cell_size_m;  // broad-phase cell, ~ mean diameter + skin
  std::size_t capacity;  // particles expected, to reserve every buffer up front
  double max_overlap_ratio;  // overlap / R_eff (wall: / R) flagged as an instability
  InstructionSet instruction_set;  // the hot loops' path (every path gives the same bits)
};

// The setup of `config` (by default the built-in run config): its material, dt (auto unless
// set), gravity and max_overlap_ratio, a skin and cell for its sizes; no walls, no reserve; the
// environment's instruction-set path (instruction_set_from_environment: throws for a bad
// CLOGMAP_ISA). Callers set the rest by name.
SimulationSetup default_simulation_setup(const RunConfig& config = {});

// A setup for a handful of disks of radius about `radius_m` (binary experiments, probes and
// physics tests): default_simulation_setup's, without gravity, with a skin of R/2, cells of
// 4 R and room for `capacity` disks. Callers set dt, gravity and walls by name.
SimulationSetup few_disks_setup(const RunConfig& config, double radius_m, std::size_t capacity);

class Simulation {
 public:
  explicit Simulation(SimulationSetup setup);

  void add_particle(double x, double y, double radius, double vx = 0, double vy = 0, double omega = 0);
  // Marks a particle to leave at the next list rebuild (forced before the next step).
  void remove_particle(std::size_t index);
  void set_wall_active(std::size_t wall, bool active);
  void set_gravity(double gravity_m_per_s2) { setup_.gravity_m_per_s2 = gravity_m_per_s2; }

  // Advances `count` steps of velocity Verlet; the state is synchronised (positions and
  // velocities at the same time) only on return, so callers step in chunks between looks.
  void step(int count = 1);
  InstructionSet instruction_set() const { return setup_.instruction_set; }

  const Particles& particles() const { return p_; }
  Particles& particles_mutable() { return p_; }
  const std::vector<Segment>& walls() const { return setup_.walls; }
  double dt() const { return setup_.dt_s; }
  double gravity() const { return setup_.gravity_m_per_s2; }
  double time() const { return time_; }
  std::int64_t steps() const { return steps_; }
  std::uint64_t particle_steps() const { return particle_steps_; }
  int rebuilds() const { return rebuilds_; }
  // First instability seen (NaN or overlap > max_overlap_ratio R_eff), empty if none.
  const std::string& instability() const { return instability_; }
  bool unstable() const { return !instability_.empty(); }
  // Largest overlap / R_eff (wall: / R) of any completed step.
  double max_overlap_ratio_seen() const { return max_overlap_ratio_seen_; }

  // Pair contacts currently touching by the law's touch test (a closed JKR contact up to its
  // pull-off distance): (i, j, effective radius), for observers.
  template <typename F>
  void for_each_touching_pair(F&& f) const {
    const ContactLaw& law = setup_.material.law;
    const bool holds = holds_beyond_touching(law);
    for (std::size_t k = 0; k < pair_i_.size(); ++k) {
      const std::uint32_t i = pair_i_[k], j = pair_j_[k];
      const double ri = p_.radius[i], rj = p_.radius[j];
      const double dx = p_.x[i] - p_.x[j], dy = p_.y[i] - p_.y[j], rs = ri + rj;
      if (pairs_touch(law, dx * dx + dy * dy, rs, holds ? pair_const_.reach[k] : 0.0,
                      holds ? pair_state_.field[kClosedField][k] : 0.0))
        f(i, j, ri * rj / rs);
    }
  }
  std::size_t pair_count() const { return pair_i_.size(); }
  std::size_t wall_contact_count() const { return wall_i_.size(); }

  // Forces for the current state without moving anything (first step, tests).
  void compute_forces();

  // Everything a later step reads that the step does not rebuild from scratch: a simulation
  // made from the same setup and given this state continues bit for bit (checkpoints).
  void save_state(StateWriter& out) const;
  void load_state(StateReader& in);

 private:
  // What one step's force pass saw, for its end-of-step bookkeeping: the worst pair overlap
  // and the first wall overlap beyond the limit.
  struct StepFlags {
    double worst_ratio = 0, wall_flag_ratio = 0, wall_worst_ratio = 0;
    std::size_t worst = 0, wall_flag_particle = 0;
    bool wall_flagged = false;
  };
  enum class Kick { open, close_and_open, close };

  void rebuild();
  void bin_walls();
  void reorder(bool by_cell);
  void adapt_skin();
  std::size_t pair_chunks() const;
  void pair_chunk(std::size_t chunk, StepFlags& flags);
  template <unsigned kStored>
  void scatter_pairs(StepFlags& flags);
  void wall_contacts(std::size_t begin, std::size_t end, StepFlags& flags);
  template <unsigned kStored>
  void scatter_walls(StepFlags& flags);
  double forces_and_kick(Kick kind);
  // Kicks (and drifts) disks [begin, end); returns the fastest |v|^2 after the drift (0: none).
  double kick(Kick kind, std::size_t begin, std::size_t end);
  void end_of_drift(double vmax_sq);
  void flag_step(const StepFlags& flags);
  void flag_instability(const std::string& what, std::size_t particle, double value);
  std::string overlap_limit_text() const;
  // The members save_state writes, in order: one list for saving and loading.
  template <typename Self, typename F>
  static void state_fields(Self& self, F&& field);

  SimulationSetup setup_;
  std::vector<bool> wall_active_;
  Particles p_;
  std::vector<std::uint8_t> removed_;
  std::uint32_t next_id_ = 0;
  bool needs_rebuild_ = true;
  bool forces_valid_ = false;
  double skin_m_;
  double drift_since_rebuild_m_ = 0;  // bound on any particle's displacement since the rebuild
  std::int64_t steps_at_rebuild_ = 0;
  static constexpr std::int64_t kFewestStepsPerRebuild = 64;

  NeighborFinder finder_;
  std::vector<PairIndex> found_;
  // Pair list (sorted by i, j) with the pairs' constants and contact state.
  HugePageVector<std::uint32_t> pair_i_, pair_j_;
  HugePageVector<double> pair_radius_sum_;  // R_i + R_j, the filter's touching test
  HugePageVector<double> pair_radius_i_, pair_radius_j_;  // R_i, R_j: the lever arms' radii
  ConstantColumns pair_const_;
  StateColumns pair_state_;
  std::unique_ptr<PairBlock> block_ = std::make_unique<PairBlock>();  // scratch of pair_chunk
  // Particle-wall contacts (sorted by particle, wall).
  std::vector<std::uint32_t> wall_i_, wall_w_;
  ConstantColumns wall_const_;
  StateColumns wall_state_;
  // Each entry's segment (WallSources): a, b - a, |b - a|^2, owned end vertices (bit 0 a, bit 1 b).
  std::vector<double> wall_ax_, wall_ay_, wall_ex_, wall_ey_, wall_length_sq_;
  std::vector<std::uint32_t> wall_owns_;
  // Active walls binned by x (bin_walls), rebuilt with the lists.
  std::vector<std::uint32_t> wall_bin_start_, wall_bin_items_, wall_bin_fill_;
  double wall_bins_x0_m_ = 0, wall_bins_inv_width_ = 0;
  // State of the previous lists, keyed (i << 32 | j or wall), carried across a rebuild.
  struct Carried {
    std::uint64_t key;
    ContactState state;
  };
  std::vector<Carried> carry_;
  // Reordering: survivors of removals, every kSortEveryRebuilds-th time sorted by grid cell
  // so that neighbours are neighbours in memory too.
  static constexpr int kSortEveryRebuilds = 20;
  std::vector<std::uint64_t> order_;  // new index -> old index
  std::vector<std::int64_t> remap_;   // old index -> new index, -1: removed
  HugePageVector<double> scratch_;
  std::vector<std::uint32_t> id_scratch_;

  double time_ = 0;
  std::int64_t steps_ = 0;
  std::uint64_t particle_steps_ = 0;
  int rebuilds_ = 0;
  std::string instability_;
  double max_overlap_ratio_seen_ = 0;
};

}  // namespace clogmap::engine
