// The fill (engine/fill): a whole fill ends at docs/model.md §4's settle criterion with every disk
// in, held by the plug, at a packing of a settled 2D pile.
#include <doctest/doctest.h>

#include <cmath>

#include "config/run_config_json.hpp"
#include "engine/fill.hpp"
#include "engine/filled_hopper.hpp"
#include "engine/run.hpp"

using namespace clogmap;
using namespace clogmap::engine;

TEST_CASE("a fill puts every disk in and stops at the settle criterion, plug closed") {
  // Away from 1 G too: the settle threshold is in the run's own sqrt(g <d>), and at 0.05 G a
  // threshold taken at standard gravity would stop the fill 4.5x too fast.
  double gravity_G = 1.0;
  SUBCASE("1 G") { gravity_G = 1.0; }
  SUBCASE("0.05 G") { gravity_G = 0.05; }
  CAPTURE(gravity_G);
  const config::json user = {{"particles", {{"count", 120}}},
                             {"hopper", {{"throat_length_m", 2e-3}}},
                             {"gravity_G", gravity_G},
                             {"material", {{"cohesion_N_per_m", 0.01 * gravity_G}}}};
  const RunConfig cfg = config::to_run_config(config::resolve_run_json(user));
  const FilledHopper filled = fill_only(cfg);
  CHECK(filled.fill.settled);
  const Particles& p = filled.simulation->particles();
  REQUIRE(p.size() == 120);
  double d_sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    d_sum += 2 * p.radius[i];
    CHECK(p.y[i] > filled.hopper.y_exit_m);  // held by the plug
  }
  const double g = cfg.gravity_G * kStandardGravity;
  CHECK(mean_speed(p) < cfg.fill.settle_speed_factor * std::sqrt(g * d_sum / 120));
  CHECK(filled.fill.packing_fraction > 0.7);
  CHECK(filled.fill.packing_fraction < 0.92);
  CHECK(static_cast<double>(filled.fill.steps) == doctest::Approx(filled.fill.time_s / filled.simulation->dt()).epsilon(1e-6));
}

TEST_CASE("a disk no place above the pile can take stops the fill with a reason instead of spinning") {
  // Typed directly, past the config checks that refuse such sizes: a 25 mm disk in a 20 mm
  // reservoir.
  RunConfig cfg = config::to_run_config(config::resolve_run_json({{"particles", {{"count", 10}}}}));
  cfg.particles.diameter.distribution = SizeDistribution::monodisperse;
  cfg.particles.diameter.median_m = 25e-3;
  CHECK_THROWS_WITH(fill_only(cfg), doctest::Contains("no free place above the pile for a disk of diameter"));
}
