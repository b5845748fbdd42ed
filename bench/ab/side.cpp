// One side of bench/ab: a tree's engine, compiled with its top namespace renamed
// (-Dclogmap=clogmap_A or clogmap_B, -DSIDE=A or B) so that two versions link into one binary.
// It uses only the engine interface that every version since the A/B began has had; headers
// an older tree lacks (engine/hash.hpp) come from this tree (run.sh's include order).
#include <algorithm>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../support.hpp"
#include "config/run_config_json.hpp"
#include "engine/fill.hpp"
#include "engine/hopper.hpp"
#include "engine/simulation.hpp"

#define AB_CAT2(a, b) a##b
#define AB_CAT(a, b) AB_CAT2(a, b)
#define AB_SIDE(name) AB_CAT(name, SIDE)

namespace {

struct Side {
  clogmap::engine::RunConfig config;
  clogmap::engine::Hopper hopper;
  std::unique_ptr<clogmap::engine::Simulation> sim;
};

using clogmap::bench::thread_cpu_s;

// Steps with exits removed every ~1 us of simulated time, as bench/throughput does.
void advance(Side& s, long steps) {
  auto& sim = *s.sim;
  const long check_every = std::max<long>(1, static_cast<long>(1e-6 / sim.dt()));
  for (long k = 0; k < steps;) {
    const long chunk = std::min(check_every - k % check_every, steps - k);
    sim.step(static_cast<int>(chunk));
    k += chunk;
    if (k % check_every == 0) {
      const auto& p = sim.particles();
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.y[i] < s.hopper.y_removal_m) sim.remove_particle(i);
    }
  }
}

}  // namespace

// The bench's filled state (a bench/throughput cache file) in the hopper of the config that
// `sets` give, plug out, after `warmup` steps.
void* AB_SIDE(make_)(const std::vector<std::string>& sets, const std::string& state_path, long warmup) {
  namespace config = clogmap::config;
  auto* s = new Side;
  s->config = config::to_run_config(config::resolve_run_json(config::json::object(), sets));
  s->hopper = clogmap::engine::make_hopper(s->config.hopper);
  s->sim = std::make_unique<clogmap::engine::Simulation>(clogmap::engine::hopper_simulation_setup(s->config, s->hopper));
  clogmap::bench::CachedState state;
  clogmap::bench::read_state(state_path, state);
  for (std::size_t i = 0; i < state.size(); ++i)
    s->sim->add_particle(state.x[i], state.y[i], state.r[i], state.vx[i], state.vy[i], state.omega[i]);
  s->sim->set_wall_active(static_cast<std::size_t>(s->hopper.plug_index), false);
  advance(*s, warmup);
  return s;
}

// CPU seconds of this thread and particle-steps over `steps` steps.
std::pair<double, double> AB_SIDE(burst_)(void* side, long steps) {
  Side& s = *static_cast<Side*>(side);
  const double ps0 = static_cast<double>(s.sim->particle_steps());
  const double t0 = thread_cpu_s();
  advance(s, steps);
  return {thread_cpu_s() - t0, static_cast<double>(s.sim->particle_steps()) - ps0};
}

// The state's fingerprint (bench::state_fingerprint), with the list's counts.
std::string AB_SIDE(fingerprint_)(void* side) {
  Side& s = *static_cast<Side*>(side);
  const auto& p = s.sim->particles();
  const std::uint64_t h = clogmap::bench::state_fingerprint(p);
  std::size_t touching = 0;
  s.sim->for_each_touching_pair([&](std::uint32_t, std::uint32_t, double) { ++touching; });
  std::ostringstream o;
  o << "disks " << p.size() << ", listed pairs " << s.sim->pair_count() << " (touching " << touching << "), wall entries "
    << s.sim->wall_contact_count() << ", steps " << s.sim->steps() << ", state hash " << clogmap::bench::hex(h)
    << (s.sim->unstable() ? ", unstable: " + s.sim->instability() : "");
  return o.str();
}
