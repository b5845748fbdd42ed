// Recirculation (docs/model.md §4): the disks that leave come back at the top with their sizes,
// the hopper passes more grains than it holds at the rate it drains at, the avalanche records
// add up, checkpoints carry the new state, and a config without it is the config it always was.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "config/run_config_json.hpp"
#include "engine/recirculation.hpp"
#include "engine/resumable_run.hpp"
#include "engine/run.hpp"

using namespace clogmap;

namespace {

config::json recirculating(config::json user, std::int64_t grains) {
  user["recirculate"] = true;
  user["recirculate_grains"] = grains;
  return config::resolve_run_json(user);
}

engine::RunResult run_json(const config::json& resolved, const engine::RunHooks& hooks = {}) {
  return engine::run(config::to_run_config(resolved), hooks);
}

std::string result_bits(const engine::RunResult& r, const config::json& resolved) {
  config::json j = config::result_to_json(r, resolved);
  j.erase("wall_time_s");
  j.erase("particle_steps_per_s");
  return config::canonical_dump(j);
}

// 200 non-cohesive disks above a 2 mm throat: D/<d> = 8.75, a steady flow.
const config::json kFlowing = {{"particles", {{"count", 200}}}, {"hopper", {{"throat_length_m", 2e-3}}}, {"seed", 4}};
// A small orifice (D = 3.5 <d>) under a one-diameter throat: clogs every few tens of disks.
const config::json kClogging = {{"particles", {{"count", 120}}},
                                {"hopper", {{"orifice_m", 0.7e-3}, {"throat_length_m", 0.2e-3}}},
                                {"seed", 5}};

}  // namespace

TEST_CASE("recirculation config: off by default and then out of the resolved config; a grain count needs it") {
  const config::json plain = config::resolve_run_json(config::json::object());
  CHECK_FALSE(plain.contains("recirculate"));
  CHECK_FALSE(plain.contains("recirculate_grains"));
  CHECK(config::resolve_run_json({{"recirculate", false}}) == plain);
  CHECK_FALSE(config::to_run_config(plain).recirculate);

  try {
    config::resolve_run_json({{"recirculate_grains", 5000}});
    FAIL("a grain count without recirculation was accepted");
  } catch (const config::InputError& e) {
    CHECK(e.path() == "recirculate_grains");
    CHECK(std::string(e.what()).find("recirculate=false") != std::string::npos);
  }
  const config::json on = recirculating(config::json::object(), 5000);
  CHECK(on.at("recirculate") == true);
  CHECK(on.at("recirculate_grains") == 5000);
  const engine::RunConfig c = config::to_run_config(on);
  CHECK(c.recirculate);
  CHECK(c.recirculate_grains == 5000);
  // Without a grain count the time cap ends the run.
  const config::json capped = config::resolve_run_json({{"recirculate", true}});
  CHECK(capped.at("recirculate_grains").is_null());
  CHECK(config::to_run_config(capped).recirculate_grains == 0);
  CHECK_THROWS_AS(config::resolve_run_json({{"recirculate", true}, {"recirculate_grains", 0}}), config::InputError);
}

TEST_CASE("recirculation: a hopper of N disks passes 3 N, every disk back with its own size") {
  const config::json resolved = recirculating(kFlowing, 600);
  engine::RunHooks hooks;
  hooks.capture_snapshots = true;
  const engine::RunResult r = run_json(resolved, hooks);
  REQUIRE(engine::to_string(r.status) == std::string("drained"));
  CHECK(r.discharged >= 600);
  CHECK(r.discharged < 620);  // the count stops it at the check that reached it
  // One avalanche, still flowing at the end: censored.
  REQUIRE(r.avalanches.size() == 1);
  CHECK_FALSE(r.avalanches[0].clogged);
  CHECK(r.avalanches[0].size == r.discharged);
  CHECK(r.avalanches[0].last_exit_s == r.exits.back().time_s);
  CHECK(engine::arch_at_opening(r.avalanches) == std::optional<bool>(false));
  // The size distribution is kept: the disks at the end (those of the last check not yet put
  // back included) are the disks at plug removal, radius for radius.
  REQUIRE(r.snapshots.size() == 2);
  auto radii = [](const engine::Snapshot& s) {
    std::vector<double> out;
    for (const auto& p : s.particles) out.push_back(p.radius_m);
    std::sort(out.begin(), out.end());
    return out;
  };
  CHECK(radii(r.snapshots.front()) == radii(r.snapshots.back()));
  // Every exit's disk was present at plug removal or is one put back.
  const std::vector<double> start = radii(r.snapshots.front());
  for (const auto& e : r.exits) CHECK(std::binary_search(start.begin(), start.end(), e.radius_m));
  const config::json out = config::result_to_json(r, resolved);
  CHECK(out.at("avalanches").at("size") == config::json::array({r.discharged}));
  CHECK(out.at("avalanches").at("clogged") == config::json::array({false}));
  CHECK(out.at("arch_at_opening") == false);
}

namespace {

// The middle-50 % rate's noise from the run itself: the rates of 4 equal blocks of exits in its
// window, the standard error of their mean.
double rate_noise(const std::vector<engine::ExitEvent>& exits) {
  const std::size_t n = exits.size(), i1 = n / 4, block = (3 * n / 4 - i1) / 4;
  std::vector<double> rates;
  for (std::size_t b = 0; b < 4; ++b) {
    const std::size_t from = i1 + b * block, to = from + block;
    rates.push_back(static_cast<double>(block) / (exits[to].time_s - exits[from].time_s));
  }
  double mean = 0, var = 0;
  for (const double w : rates) mean += w / 4;
  for (const double w : rates) var += (w - mean) * (w - mean) / 3;
  return std::sqrt(var / 4);
}

}  // namespace

TEST_CASE("recirculation: the steady flow rate is the draining hopper's at phi = 0, within its noise") {
  // 600 disks in a 4 mm wide reservoir over a 0.2 mm throat: a pile 3.8 D deep, so that the
  // draining hopper's rate (Beverloo: independent of the height) is measured on a deep pile too.
  const config::json user = {{"particles", {{"count", 600}}},
                             {"hopper", {{"top_width_m", 4e-3}, {"throat_length_m", 0.2e-3}}},
                             {"seed", 4}};
  const engine::RunResult draining = run_json(config::resolve_run_json(user));
  REQUIRE(engine::to_string(draining.status) == std::string("drained"));
  REQUIRE(draining.flow_rate_per_s.has_value());
  const engine::RunResult rec = run_json(recirculating(user, 1500));
  REQUIRE(engine::to_string(rec.status) == std::string("drained"));
  REQUIRE(rec.flow_rate_per_s.has_value());
  const double noise = std::hypot(rate_noise(draining.exits), rate_noise(rec.exits));
  MESSAGE("draining W = " << *draining.flow_rate_per_s << " +- " << rate_noise(draining.exits)
                          << " 1/s, recirculating W = " << *rec.flow_rate_per_s << " +- " << rate_noise(rec.exits)
                          << " 1/s");
  CHECK(std::abs(*rec.flow_rate_per_s - *draining.flow_rate_per_s) < 3.0 * noise);
  CHECK(std::abs(*rec.flow_rate_per_s / *draining.flow_rate_per_s - 1.0) < 0.08);
}

TEST_CASE("recirculation with taps: a stationary sequence of avalanches and clogs, every grain in one") {
  config::json user = kClogging;
  user["unclog_taps"] = 200;
  const config::json resolved = recirculating(user, 800);
  const engine::RunResult r = run_json(resolved);
  CAPTURE(engine::to_string(r.status));
  REQUIRE(r.avalanches.size() >= 3);
  CHECK(r.discharged > 120);  // more than the hopper holds
  std::int64_t sum = 0;
  for (std::size_t k = 0; k < r.avalanches.size(); ++k) {
    const engine::Avalanche& a = r.avalanches[k];
    sum += a.size;
    CHECK(a.end_s >= a.start_s);
    if (a.size > 0) CHECK(a.last_exit_s <= a.end_s);
    if (k + 1 < r.avalanches.size()) {
      CHECK(a.clogged);  // every avalanche but the last ended in a clog and a tap
      CHECK(r.avalanches[k + 1].start_s == a.end_s);
    }
  }
  CHECK(sum == r.discharged);
  // The unclog_taps records are the same avalanches: the clogged ones that freed disks (and the first).
  std::vector<int> clogged_sizes;
  int failed = 0;
  for (std::size_t k = 0; k < r.avalanches.size(); ++k) {
    if (!r.avalanches[k].clogged) continue;
    if (k == 0 || r.avalanches[k].size > 0) clogged_sizes.push_back(static_cast<int>(r.avalanches[k].size));
    else ++failed;
  }
  CHECK(clogged_sizes == r.avalanche_sizes);
  CHECK(failed == r.failed_taps);
  // The rate counts flowing time only: above the rate over the whole run's span.
  REQUIRE(r.flow_rate_per_s.has_value());
  const double naive = static_cast<double>(r.exits.size() - 1) / (r.exits.back().time_s - r.exits.front().time_s);
  CHECK(*r.flow_rate_per_s > naive);
  // Deterministic.
  CHECK(result_bits(run_json(resolved), resolved) == result_bits(r, resolved));
}

TEST_CASE("recirculation: a run saved in its discharge and resumed gives the uninterrupted bits") {
  config::json user = kClogging;
  user["unclog_taps"] = 50;
  const config::json resolved = recirculating(user, 400);
  const engine::RunConfig config = config::to_run_config(resolved);
  const engine::RunResult straight = engine::run(config);
  REQUIRE(straight.avalanches.size() >= 2);

  engine::ResumableRun first(config);
  while (first.phase() == std::string("fill") && first.advance()) {
  }
  // Past the first load: disks put back, avalanches recorded.
  while (first.discharged() < 200 && first.advance()) {
  }
  REQUIRE(first.phase() == std::string("discharge"));
  const std::string state = first.save_state();
  engine::ResumableRun second(config, state);
  while (second.advance()) {
  }
  CHECK(result_bits(second.finish(), resolved) == result_bits(straight, resolved));
}

TEST_CASE("recirculation: flow rate over flowing time skips the pauses between avalanches") {
  std::vector<engine::ExitEvent> exits;
  for (int k = 0; k < 40; ++k) exits.push_back({0.01 * k + (k >= 20 ? 5.0 : 0.0), 0, 0, 0, 1e-4});
  std::vector<engine::Avalanche> two(2);
  two[0].size = 20;
  two[1].size = 20;
  const engine::FlowRate w = engine::flowing_flow_rate(exits, two, 2500);
  REQUIRE(w.per_s.has_value());
  CHECK(*w.per_s == doctest::Approx(100.0));
  // One avalanche: the middle-50 % rate, pause included.
  std::vector<engine::Avalanche> one(1);
  one[0].size = 40;
  CHECK(*engine::flowing_flow_rate(exits, one, 2500).per_s == doctest::Approx(20.0 / (exits[30].time_s - exits[10].time_s)));
}

TEST_CASE("recirculation: the auto time cap gets 3 T_drain for each load beyond the first") {
  CHECK(engine::recirculation_extra_time_s(0, 100, 1.0) == 0.0);
  CHECK(engine::recirculation_extra_time_s(100, 100, 1.0) == 0.0);
  CHECK(engine::recirculation_extra_time_s(500, 100, 1.0) == doctest::Approx(12.0));
}
