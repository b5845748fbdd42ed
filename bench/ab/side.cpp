// One side of bench/ab: a tree's engine, compiled with its top namespace renamed
// (-Dclogmap=clogmap_A or clogmap_B, -DSIDE=A or B) so that two versions link into one binary.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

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

double thread_cpu_s() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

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
  std::ifstream in(state_path);
  std::string header;
  std::getline(in, header);
  double v[6];
  while (in >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5]) s->sim->add_particle(v[0], v[1], v[2], v[3], v[4], v[5]);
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

// FNV-1a of the bits of every disk's position, velocity and spin, with the list's counts.
std::string AB_SIDE(fingerprint_)(void* side) {
  Side& s = *static_cast<Side*>(side);
  const auto& p = s.sim->particles();
  std::uint64_t h = 1469598103934665603ull;
  for (const auto* v : {&p.x, &p.y, &p.vx, &p.vy, &p.omega})
    for (const double d : *v) {
      std::uint64_t bits;
      std::memcpy(&bits, &d, sizeof bits);
      for (int b = 0; b < 8; ++b) h = (h ^ ((bits >> (8 * b)) & 0xff)) * 1099511628211ull;
    }
  std::size_t touching = 0;
  s.sim->for_each_touching_pair([&](std::uint32_t, std::uint32_t, double) { ++touching; });
  std::ostringstream o;
  o << "disks " << p.size() << ", listed pairs " << s.sim->pair_count() << " (touching " << touching << "), wall entries "
    << s.sim->wall_contact_count() << ", steps " << s.sim->steps() << ", state hash " << std::hex << h
    << (s.sim->unstable() ? ", unstable: " + s.sim->instability() : "");
  return o.str();
}
