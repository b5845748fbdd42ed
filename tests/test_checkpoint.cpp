// Checkpoints: a run saved in its fill or its discharge and resumed in a fresh engine gives
// the uninterrupted run's result bit for bit; states of another run or damaged ones are
// refused; the sweep's checkpoint files go with their task's run config and survive nothing else.
#include <doctest/doctest.h>

#include <atomic>
#include <filesystem>
#include <fstream>

#include "config/run_config_json.hpp"
#include "engine/resumable_run.hpp"
#include "engine/run.hpp"
#include "sweep/boundary.hpp"
#include "sweep/checkpoint.hpp"
#include "sweep/driver.hpp"
#include "sweep/hash.hpp"
#include "sweep/scheduler.hpp"
#include "sweep/spec.hpp"
#include "sweep/status_text.hpp"
#include "sweep/tasks.hpp"
#include "sweep_test_support.hpp"

using namespace clogmap;

namespace {

config::json small_hopper_json(double phi, int n, int taps = 0) {
  return config::resolve_run_json({{"particles", {{"count", n}}},
                                   {"hopper", {{"throat_length_m", 2e-3}}},
                                   {"material", {{"cohesion_N_per_m", phi}}},
                                   {"unclog_taps", taps},
                                   {"seed", 3}});
}

// The result without its wall-clock fields, as canonical text.
std::string result_bits(const engine::RunResult& r) {
  config::json j = config::result_to_json(r, config::json::object());
  j.erase("wall_time_s");
  j.erase("particle_steps_per_s");
  return config::canonical_dump(j);
}

// Advances `count` check intervals, or to the end; returns whether the run goes on.
bool advance(engine::ResumableRun& run, int count) {
  for (int k = 0; k < count; ++k)
    if (!run.advance()) return false;
  return true;
}

}  // namespace

TEST_CASE("checkpoint: a run saved in its fill and in its discharge and resumed gives the uninterrupted bits") {
  // Drained, clogged, and clogged with taps (the discharge's avalanche bookkeeping in the state).
  for (const auto& [phi, taps] : {std::pair{0.0, 0}, std::pair{0.5, 0}, std::pair{0.5, 2}}) {
    CAPTURE(phi);
    CAPTURE(taps);
    const engine::RunConfig config = config::to_run_config(small_hopper_json(phi, 120, taps));
    const std::string straight = result_bits(engine::run(config));

    auto first = std::make_unique<engine::ResumableRun>(config);
    REQUIRE(advance(*first, 301));
    REQUIRE(first->phase() == std::string("fill"));
    const std::string in_fill = first->save_state();
    first.reset();

    engine::ResumableRun second(config, in_fill);
    while (second.phase() == std::string("fill") && second.advance()) {
    }
    REQUIRE(advance(second, 97));  // into the discharge: exits, samples, a list rebuild or more
    REQUIRE(second.phase() == std::string("discharge"));
    const std::string in_discharge = second.save_state();

    engine::ResumableRun third(config, in_discharge);
    while (third.advance()) {
    }
    CHECK(result_bits(third.finish()) == straight);
    // The run that was saved goes on to the same end too: saving changes nothing.
    while (second.advance()) {
    }
    CHECK(result_bits(second.finish()) == straight);
  }
}

TEST_CASE("checkpoint: run() hands its state over when cancelled and resumes from it to the same result") {
  const engine::RunConfig config = config::to_run_config(small_hopper_json(0.0, 120));
  const std::string straight = result_bits(engine::run(config));
  // Its fill takes ~1.2e8 particle-steps, the whole run ~1.5e8: stop in each phase.
  for (const std::uint64_t stop_after : {std::uint64_t{2'000'000}, std::uint64_t{130'000'000}}) {
    CAPTURE(stop_after);
    std::atomic<bool> cancel{false};
    std::string state, phase;
    engine::RunHooks hooks;
    hooks.cancel = &cancel;
    hooks.progress_interval_s = 0;
    hooks.on_progress = [&](const engine::RunProgress& p) { cancel = p.particle_steps > stop_after; };
    hooks.on_checkpoint = [&](const std::string& s, const engine::RunProgress& at) {
      state = s;
      phase = at.phase;
    };
    CHECK_THROWS_AS(engine::run(config, hooks), engine::RunCancelled);
    REQUIRE_FALSE(state.empty());
    CHECK(phase == (stop_after < 100'000'000 ? "fill" : "discharge"));
    const engine::RunResult resumed = engine::run(config, {}, state);
    CHECK(result_bits(resumed) == straight);
    CHECK(resumed.wall_time_s > 0);
  }
}

TEST_CASE("checkpoint: a state of another run, a damaged or a cut one is refused with a reason") {
  const engine::RunConfig config = config::to_run_config(small_hopper_json(0.0, 60));
  engine::ResumableRun run(config);
  REQUIRE(advance(run, 40));
  const std::string state = run.save_state();
  CHECK_NOTHROW(engine::ResumableRun(config, state));

  engine::RunConfig other_seed = config;
  other_seed.seed = 4;
  CHECK_THROWS_WITH_AS(engine::ResumableRun(other_seed, state), doctest::Contains("for another run"),
                       std::runtime_error);
  engine::RunConfig other_n = config;
  other_n.particles.count = 61;
  CHECK_THROWS_WITH_AS(engine::ResumableRun(other_n, state), doctest::Contains("for another run"), std::runtime_error);
  CHECK_THROWS_WITH_AS(engine::ResumableRun(config, state.substr(0, state.size() / 2)), doctest::Contains("truncated"),
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(engine::ResumableRun(config, state + "x"), doctest::Contains("longer than"), std::runtime_error);
  // A state of an older format names the format it has and the one this build reads.
  std::string older = state;
  const std::size_t format = older.find("clogmap run state ") + 18;
  older.replace(format, older.find('\n', format) - format, "0");
  CHECK_THROWS_WITH_AS(engine::ResumableRun(config, older),
                       doctest::Contains("in another state format (\"clogmap run state 0\"; this build: \"clogmap run state "),
                       std::runtime_error);
  std::string not_ours = state;
  not_ours[8] = 'X';  // inside the fingerprint's magic words
  CHECK_THROWS_WITH_AS(engine::ResumableRun(config, not_ours), doctest::Contains("not a clogmap run state"),
                       std::runtime_error);
  CHECK_THROWS_AS(engine::run(config, {}, "garbage"), std::runtime_error);
}

TEST_CASE("checkpoint: snapshots and checkpoints together are refused") {
  engine::RunHooks hooks;
  hooks.capture_snapshots = true;
  hooks.on_checkpoint = [](const std::string&, const engine::RunProgress&) {};
  CHECK_THROWS_WITH_AS(engine::run(config::to_run_config(small_hopper_json(0.0, 60)), hooks),
                       doctest::Contains("checkpoints"), std::invalid_argument);
}

TEST_CASE("checkpoint: a sweep task stopped mid-run goes on from its file to the uninterrupted record") {
  namespace fs = std::filesystem;
  sweep_test::TempDir tmp;
  const sweep::SweepSpec spec = sweep::parse_spec(config::json::parse(
      R"({"name": "c", "base": {"particles": {"count": 120}, "hopper": {"throat_length_m": 0.002}},
          "grid": {"material.cohesion_N_per_m": [0.0]}, "repetitions": 1, "seed": 2})"));
  const sweep::TaskSet tasks = sweep::expand_tasks(spec);
  const sweep::Task& task = tasks.tasks.at(0);
  const config::json run_config = tasks.run_config(task);
  auto without_wall_clock = [](config::json record) {
    record["result"].erase("wall_time_s");
    record["result"].erase("particle_steps_per_s");
    return record;
  };
  const config::json straight = without_wall_clock(sweep::run_task(task, run_config, nullptr, {}));
  REQUIRE(straight["status"] == "drained");

  const sweep::CheckpointStore store(tmp.path());
  std::atomic<bool> cancel{false};
  const auto stop_midway = [&](std::uint64_t steps) { cancel = steps > 8'000'000; };
  CHECK_THROWS_AS(sweep::run_task(task, run_config, &cancel, stop_midway, &store, 600.0), engine::RunCancelled);
  const fs::path file = tmp / "checkpoints" / (sweep::hex64(task.id) + ".state");
  REQUIRE(fs::exists(file));
  const std::vector<config::json> headers = sweep::checkpoint_headers(tmp.path());
  REQUIRE(headers.size() == 1);
  CHECK(headers[0]["index"] == task.index);
  CHECK(headers[0]["particle_steps"].get<std::uint64_t>() > 8'000'000);
  const std::string listed = sweep::checkpoints_text(spec, tasks, {}, tmp.path());
  CHECK(listed.find("checkpointed runs in flight: 1 ") == 0);
  CHECK(listed.find("  task 0 (material.cohesion_N_per_m=0, point 0, repetition 0): ") != std::string::npos);

  std::string why;
  CHECK(store.load(task, run_config, why).has_value());
  config::json other_config = run_config;
  other_config["material"]["friction"] = 0.3;
  CHECK_FALSE(store.load(task, other_config, why).has_value());
  CHECK(why == "taken from another run config");

  cancel = false;
  CHECK(without_wall_clock(sweep::run_task(task, run_config, &cancel, {}, &store, 600.0)) == straight);

  // A damaged file is reported and not used: the run starts over, to the same record.
  std::string bytes = sweep_test::read_file(file);
  bytes[bytes.size() - 5] ^= 1;
  sweep_test::write_text(file, bytes);
  CHECK_FALSE(store.load(task, run_config, why).has_value());
  CHECK(why.find("damaged") != std::string::npos);
  CHECK(without_wall_clock(sweep::run_task(task, run_config, nullptr, {}, &store, 600.0)) == straight);
  store.remove(task);
  CHECK_FALSE(fs::exists(file));
}

TEST_CASE("checkpoint: status names a boundary-search run by its grid point and axis value, and lists a foreign one") {
  sweep_test::TempDir tmp;
  const sweep::SweepSpec spec = sweep::parse_spec(config::json::parse(
      R"({"name": "b", "base": {"particles": {"count": 60}}, "grid": {"gravity_G": [1.0, 0.16]},
          "boundary": {"axis": "material.cohesion_N_per_m", "range": [1e-4, 1], "batch": 3, "max_runs_per_point": 12}})"));
  const sweep::TaskSet outer = sweep::expand_tasks(spec);
  const sweep::BoundaryPlan plan = sweep::plan_boundary(spec, outer, {});
  const sweep::BoundaryRun& run = plan.points.at(1).runs.at(2);  // 0.16 G, the round's third value
  const sweep::CheckpointStore store(tmp.path());
  const engine::RunProgress at{"discharge", 0.25, 2.0, 40, 20, 123456};
  store.save(run.task, run.resolved, "state bytes", at);
  sweep::Task foreign = run.task;
  foreign.id ^= 1;  // a task this spec does not plan (another spec's folder, another model)
  foreign.index = 99;
  store.save(foreign, run.resolved, "other bytes", at);

  const std::string listed = sweep::checkpoints_text(spec, outer, {}, tmp.path());
  CHECK(listed.find("checkpointed runs in flight: 2 ") == 0);
  const std::string expected = "  task " + std::to_string(run.task.index) + " (gravity_G=0.16, material.cohesion_N_per_m=" +
                               sweep::value_text(config::json(run.value)) + ", point 1, repetition 2): discharge at 0.25 s of 2 s, 40 disks in, 20 out, 1.23e+05 particle-steps\n";
  CHECK_MESSAGE(listed.find(expected) != std::string::npos, listed);
  CHECK(listed.find("  task 99 (not a run this spec plans now, point 1, repetition 2)") != std::string::npos);
  CHECK(sweep::checkpoints_text(spec, outer, {}, tmp / "elsewhere").empty());
}
