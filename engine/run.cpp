#include "engine/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <stdexcept>

#include "engine/discharge.hpp"
#include "engine/filled_hopper.hpp"
#include "engine/fill.hpp"
#include "engine/hopper.hpp"
#include "engine/material.hpp"
#include "engine/observe.hpp"
#include "engine/recirculation.hpp"
#include "engine/resumable_run.hpp"
#include "engine/rng.hpp"
#include "engine/simulation.hpp"

namespace clogmap::engine {
namespace {

Snapshot take_snapshot(const Simulation& sim, const char* label) {
  Snapshot s;
  s.label = label;
  s.step = sim.steps();
  s.time_s = sim.time();
  const Particles& p = sim.particles();
  s.particles.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    s.particles.push_back({p.id[i], p.radius[i], p.x[i], p.y[i], p.vx[i], p.vy[i], p.omega[i]});
  return s;
}

// "t_0040.0ms": zero-padded so the files of a movie sort by name in time order.
std::string snapshot_label(double t_s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "t_%06.1fms", t_s * 1e3);
  return buffer;
}

void check_runnable(const RunConfig& config) {
  if (const std::string refusal = dt_refusal(config); !refusal.empty())
    throw std::invalid_argument("dt_s: " + refusal);
}

// The hopper and its simulation, before the fill.
FilledHopper empty_hopper(const RunConfig& config) {
  check_runnable(config);
  FilledHopper state{make_hopper(config.hopper), nullptr, {}};
  state.simulation = std::make_unique<Simulation>(hopper_simulation_setup(config, state.hopper));
  return state;
}

}  // namespace

FilledHopper fill_only(const RunConfig& config, FillRecord* record) {
  FilledHopper filled = empty_hopper(config);
  Rng rng(config.seed);
  filled.fill = fill_hopper(*filled.simulation, config, filled.hopper, rng, record);
  return filled;
}

namespace {

// Bump the number when a state_fields / save_state list changes; the sizes below catch a
// changed struct among those saved whole.
constexpr char kStateMagic[] = "clogmap run state 2";

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// What makes a state this build's and this config's: a state is only valid in the engine that
// wrote it (the same code and compiler give the same bits), for the run it was taken from.
std::string state_fingerprint(const RunConfig& config, double dt_s) {
  std::string f = std::string(kStateMagic) + "\nmodel " + kModelVersion + "\ncompiler " + __VERSION__;
  f += "\nsizes";
  for (const std::size_t size : {sizeof(StopCriteria), sizeof(BondHistogram), sizeof(DrainEstimate), sizeof(ExitEvent),
                                 sizeof(Crossing), sizeof(Rng), sizeof(RunStatus)})
    f.append(1, ' ').append(std::to_string(size));
  f += "\nseed " + std::to_string(config.seed) + " n " + std::to_string(config.particles.count);
  StateWriter dt;
  dt.put(dt_s);
  return f + "\ndt " + dt.bytes();
}

// Why a state's fingerprint is not `expected`: its first line that differs, named, so that a
// user whose checkpoint cannot be used learns whether a rebuild, a model change or another run
// is the cause.
std::string fingerprint_mismatch(const std::string& found, const std::string& expected) {
  if (found.rfind("clogmap run state ", 0) != 0) return "not a clogmap run state";
  static const char* const kLines[] = {"in another state format", "under another model version",
                                       "by another compiler",     "by another build (its saved structs differ)",
                                       "for another run (seed or N)", "for another dt"};
  const std::size_t last = std::size(kLines) - 1;
  std::size_t a = 0, b = 0;
  for (std::size_t i = 0; i <= last; ++i) {
    // The dt line is the rest: its bytes may hold a newline.
    const std::size_t ea = i == last ? std::string::npos : found.find('\n', a);
    const std::size_t eb = i == last ? std::string::npos : expected.find('\n', b);
    const std::string line_found = found.substr(a, ea == std::string::npos ? std::string::npos : ea - a);
    const std::string line_expected = expected.substr(b, eb == std::string::npos ? std::string::npos : eb - b);
    if (line_found != line_expected)
      return std::string("written ") + kLines[i] +
             (i < 3 ? " (\"" + line_found + "\"; this build: \"" + line_expected + "\")" : "");
    if (ea == std::string::npos || eb == std::string::npos) break;
    a = ea + 1;
    b = eb + 1;
  }
  return "written by another build or for another run";
}

}  // namespace

// What a ResumableRun holds: the run's parts, the result as far as it goes, its wall clock.
struct ResumableRun::Impl {
  enum class Phase : std::uint8_t { fill, discharge, done };
  explicit Impl(const RunConfig& config);
  Impl(const RunConfig& config, std::string_view state);
  bool advance();
  const char* phase() const;
  double phase_time_s() const;
  double phase_time_limit_s() const;
  int discharged() const;
  std::string save_state() const;
  RunResult finish();
  void end_fill();
  void make_observer();
  DischargeSetup discharge_setup() const;
  template <typename Self, typename F>
  static void result_fields(Self& self, F&& field);

  RunConfig config_;
  Hopper hopper_;
  std::unique_ptr<Simulation> sim_;
  Rng rng_;
  Phase phase_ = Phase::fill;
  RunResult result_;  // filled as the phases end
  std::unique_ptr<HopperFill> fill_;
  DrainEstimate drain_{};
  std::unique_ptr<DischargeObserver> observer_;
  std::unique_ptr<Discharge> discharge_;
  double wall_s_before_ = 0.0;  // in earlier stretches, before the checkpoint this one began from
  std::int64_t wall_start_ns_;
};

// What the ended phases have put in the result so far.
template <typename Self, typename F>
void ResumableRun::Impl::result_fields(Self& s, F&& field) {
  auto& r = s.result_;
  for (auto* v : {&r.fill_time_s, &r.packing_fraction, &r.t_drain_estimate_s, &r.max_time_s}) field(*v);
  field(r.fill_steps);
  field(r.fill_settled);
  field(r.fill_particle_steps);
  field(r.bond_at_plug_removal);
  field(r.bond_during_flow);
}

ResumableRun::Impl::Impl(const RunConfig& config)
    : config_(config), hopper_(make_hopper(config_.hopper)), rng_(config_.seed), wall_start_ns_(now_ns()) {
  check_runnable(config_);
  sim_ = std::make_unique<Simulation>(hopper_simulation_setup(config_, hopper_));
  result_.seed = config_.seed;
  result_.n_particles = config_.particles.count;
  result_.dt_s = sim_->dt();
  fill_ = std::make_unique<HopperFill>(*sim_, config_, hopper_, rng_);
}

ResumableRun::Impl::Impl(const RunConfig& config, std::string_view state) : Impl(config) {
  StateReader in(state);
  std::string fingerprint;
  in.get(fingerprint);
  const std::string expected = state_fingerprint(config_, sim_->dt());
  if (fingerprint != expected) throw std::runtime_error("run state: " + fingerprint_mismatch(fingerprint, expected));
  in.get(phase_);
  in.get(rng_);
  sim_->load_state(in);
  result_fields(*this, [&](auto& value) { in.get(value); });
  in.get(wall_s_before_);
  if (phase_ == Phase::fill) {
    fill_->load_state(in);
  } else if (phase_ == Phase::discharge) {
    fill_.reset();
    in.get(drain_);
    make_observer();
    observer_->load_state(in);
    discharge_ = std::make_unique<Discharge>(*sim_, hopper_, *observer_, discharge_setup(), &result_.bond_during_flow, in);
  } else {
    throw std::runtime_error("run state: not a running phase");
  }
  if (!in.done()) throw std::runtime_error("run state: longer than this build's");
}

std::string ResumableRun::Impl::save_state() const {
  if (phase_ == Phase::done) throw std::logic_error("save_state: the run has ended");
  StateWriter out;
  out.put(state_fingerprint(config_, sim_->dt()));
  out.put(phase_);
  out.put(rng_);
  sim_->save_state(out);
  result_fields(*this, [&](const auto& value) { out.put(value); });
  out.put(wall_s_before_ + 1e-9 * static_cast<double>(now_ns() - wall_start_ns_));
  if (phase_ == Phase::fill) {
    fill_->save_state(out);
  } else {
    out.put(drain_);
    observer_->save_state(out);
    discharge_->save_state(out);
  }
  return out.bytes();
}

DischargeSetup ResumableRun::Impl::discharge_setup() const {
  return {config_.particles.count,   drain_.t_drain_s,       drain_.max_time_s,
          drain_.mean_diameter_m,    config_.unclog_taps,    config_.hopper.orifice_m,
          smallest_diameter_m(config_.particles.diameter), config_.recirculate,
          config_.recirculate_grains, config_.seed};
}

void ResumableRun::Impl::make_observer() {
  observer_ = std::make_unique<DischargeObserver>(hopper_, config_.particles.count, gravity_m_per_s2(config_),
                                                  derive_material(config_).law,
                                                  config_.particles.density_kg_m3);
}

// Plug removal: the fill's outcome, the drain estimate and time cap, the observers' start.
void ResumableRun::Impl::end_fill() {
  const FillOutcome fill = fill_->outcome();
  fill_.reset();
  result_.fill_time_s = fill.time_s;
  result_.fill_steps = fill.steps;
  result_.fill_settled = fill.settled;
  result_.packing_fraction = fill.packing_fraction;

  const double g = gravity_m_per_s2(config_);
  drain_ = estimate_drain(sim_->particles(), hopper_, config_.hopper.orifice_m, g, config_.max_time_s);
  // Each tap adds a clog's wait (tau >= 0.1 T_drain) and a restart to the run: the automatic
  // cap leaves half a T_drain for each.
  if (config_.max_time_s <= 0) drain_.max_time_s += 0.5 * config_.unclog_taps * drain_.t_drain_s;
  if (config_.max_time_s <= 0 && config_.recirculate)
    drain_.max_time_s += recirculation_extra_time_s(config_.recirculate_grains, config_.particles.count, drain_.t_drain_s);
  result_.t_drain_estimate_s = drain_.t_drain_s;
  result_.max_time_s = drain_.max_time_s;

  make_observer();
  observer_->sample_bond(*sim_, result_.bond_at_plug_removal);
  observer_->start(*sim_);
  result_.fill_particle_steps = sim_->particle_steps();
  if (sim_->unstable()) {
    phase_ = Phase::done;
    return;
  }
  discharge_ = std::make_unique<Discharge>(*sim_, hopper_, *observer_, discharge_setup(), &result_.bond_during_flow);
  phase_ = Phase::discharge;
}

bool ResumableRun::Impl::advance() {
  switch (phase_) {
    case Phase::fill:
      if (!fill_->advance()) end_fill();
      return phase_ != Phase::done;
    case Phase::discharge:
      if (!discharge_->advance()) phase_ = Phase::done;
      return phase_ != Phase::done;
    case Phase::done:
      break;
  }
  return false;
}

const char* ResumableRun::Impl::phase() const {
  return phase_ == Phase::fill ? "fill" : phase_ == Phase::discharge ? "discharge" : "done";
}
double ResumableRun::Impl::phase_time_s() const {
  return fill_ ? fill_->time_s() : discharge_ ? discharge_->time_s() : 0.0;
}
double ResumableRun::Impl::phase_time_limit_s() const { return phase_ == Phase::fill ? 0.0 : result_.max_time_s; }
int ResumableRun::Impl::discharged() const { return discharge_ ? discharge_->criteria().exits() : 0; }

RunResult ResumableRun::Impl::finish() {
  if (phase_ != Phase::done) throw std::logic_error("finish: the run has not ended");
  RunResult& result = result_;
  const Simulation& sim = *sim_;
  const int n = config_.particles.count;
  if (discharge_) {
    const Discharge& discharge = *discharge_;
    result.status = discharge.status();
    result.restarts = discharge.criteria().restarts();
    if (result.status == RunStatus::clogged) {
      result.clog_time_s = discharge.criteria().last_exit_s();
      result.avalanche_size = discharge.criteria().exits();
    }
    if (config_.unclog_taps > 0) {
      result.avalanche_sizes = discharge.avalanche_sizes();
      result.failed_taps = discharge.failed_taps();
      result.avalanche_size.reset();
      if (!result.avalanche_sizes.empty()) result.avalanche_size = result.avalanche_sizes.front();
    }
    if (config_.recirculate) result.avalanches = discharge.avalanches();
    result.sim_time_s = discharge.time_s();
    result.discharge_particle_steps = discharge.discharge_particle_steps();
    result.tail_particle_steps = discharge.tail_particle_steps();
    result.tail_time_s = result.sim_time_s - discharge.criteria().last_exit_s();
  } else {
    result.status = RunStatus::unstable;
  }
  if (result.status == RunStatus::unstable) result.unstable_reason = sim.instability();

  observer_->finish(result);
  if (config_.recirculate) {
    // Clog pauses are no flow time: the rate over the avalanches only.
    const FlowRate rate = flowing_flow_rate(result.exits, result.avalanches, config_.particles.density_kg_m3);
    result.flow_rate_per_s = rate.per_s;
    result.flow_rate_kg_per_s = rate.kg_per_s;
  }
  result.discharged_fraction = static_cast<double>(result.discharged) / n;
  result.steps = sim.steps();
  result.particle_steps = sim.particle_steps();
  result.max_overlap_ratio_seen = sim.max_overlap_ratio_seen();
  result.wall_time_s = wall_s_before_ + 1e-9 * static_cast<double>(now_ns() - wall_start_ns_);
  result.particle_steps_per_s = result.wall_time_s > 0 ? static_cast<double>(result.particle_steps) / result.wall_time_s : 0;
  return std::move(result);
}

ResumableRun::ResumableRun(const RunConfig& config) : impl_(std::make_unique<Impl>(config)) {}
ResumableRun::ResumableRun(const RunConfig& config, std::string_view state)
    : impl_(std::make_unique<Impl>(config, state)) {}
ResumableRun::~ResumableRun() = default;
bool ResumableRun::advance() { return impl_->advance(); }
const char* ResumableRun::phase() const { return impl_->phase(); }
double ResumableRun::phase_time_s() const { return impl_->phase_time_s(); }
double ResumableRun::phase_time_limit_s() const { return impl_->phase_time_limit_s(); }
int ResumableRun::discharged() const { return impl_->discharged(); }
const Simulation& ResumableRun::simulation() const { return *impl_->sim_; }
std::string ResumableRun::save_state() const { return impl_->save_state(); }
RunResult ResumableRun::finish() { return impl_->finish(); }

RunResult run(const RunConfig& config, const RunHooks& hooks, std::string_view resume_state) {
  if (hooks.on_checkpoint && hooks.capture_snapshots)
    throw std::invalid_argument("checkpoints: not with snapshots (a snapshot list is not part of a run's state)");
  std::unique_ptr<ResumableRun> owned =
      resume_state.empty() ? std::make_unique<ResumableRun>(config) : std::make_unique<ResumableRun>(config, resume_state);
  ResumableRun& r = *owned;
  std::vector<Snapshot> snapshots;
  bool plug_removal_taken = false;
  double next_snapshot = hooks.snapshot_interval_s;
  std::string_view progress_phase = r.phase();
  double next_progress = 0;
  std::int64_t next_checkpoint_ns = now_ns() + static_cast<std::int64_t>(hooks.checkpoint_interval_s * 1e9);

  auto progress = [&] {
    return RunProgress{r.phase(), r.phase_time_s(), r.phase_time_limit_s(),
                       static_cast<int>(r.simulation().particles().size()), r.discharged(),
                       r.simulation().particle_steps()};
  };
  while (r.advance()) {
    const bool discharging = std::string_view(r.phase()) == "discharge";
    if (hooks.capture_snapshots && discharging) {
      if (!plug_removal_taken) snapshots.push_back(take_snapshot(r.simulation(), "plug_removal"));
      plug_removal_taken = true;
      if (hooks.snapshot_interval_s > 0 && r.phase_time_s() >= next_snapshot) {
        snapshots.push_back(take_snapshot(r.simulation(), snapshot_label(next_snapshot).c_str()));
        next_snapshot += hooks.snapshot_interval_s;
      }
    }
    // Cancellation at every check (after a last checkpoint); progress every progress_interval_s
    // of the phase's simulated time; checkpoints every checkpoint_interval_s of wall time.
    if (hooks.cancel && hooks.cancel->load(std::memory_order_relaxed)) {
      if (hooks.on_checkpoint) hooks.on_checkpoint(r.save_state(), progress());
      throw RunCancelled{};
    }
    if (progress_phase != r.phase()) {  // progress restarts with each phase's clock
      progress_phase = r.phase();
      next_progress = 0;
    }
    if (hooks.on_progress && r.phase_time_s() >= next_progress) {
      next_progress = r.phase_time_s() + hooks.progress_interval_s;
      hooks.on_progress(progress());
    }
    if (hooks.on_checkpoint && now_ns() >= next_checkpoint_ns) {
      hooks.on_checkpoint(r.save_state(), progress());
      next_checkpoint_ns = now_ns() + static_cast<std::int64_t>(hooks.checkpoint_interval_s * 1e9);
    }
  }
  if (hooks.capture_snapshots && !plug_removal_taken) snapshots.push_back(take_snapshot(r.simulation(), "plug_removal"));
  RunResult result = r.finish();
  if (hooks.capture_snapshots) snapshots.push_back(take_snapshot(r.simulation(), "end"));
  result.snapshots = std::move(snapshots);
  return result;
}

}  // namespace clogmap::engine
