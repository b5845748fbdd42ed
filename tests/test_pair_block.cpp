// The pair block: the AVX-512 filter and gather (gathers, compress) pack it with
// exactly the scalar path's bits, for every chunk length, and both forget the same springs; the
// law in its lanes is contact.hpp's, bit for bit, capped lanes included, on every
// instruction-set path this CPU has.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <numbers>
#include <vector>

#include "engine/pair_block.hpp"
#include "engine/rng.hpp"
#include "engine/walls.hpp"

using namespace clogmap::engine;

namespace {

// Every state field stored (JKR with rolling), so that the packs move all of them.
struct Scene {
  std::vector<double> x, y, vx, vy, omega, radius, radius_sum, radius_i, radius_j;
  std::vector<std::uint32_t> pair_i, pair_j;
  ConstantColumns constants;
  StateColumns history;
  PairSources sources() {
    return {x.data(),      y.data(),      vx.data(),         vy.data(), omega.data(), radius.data(), x.size(),
            pair_i.data(), pair_j.data(), radius_sum.data(), radius_i.data(), radius_j.data(), constants, history};
  }
};

constexpr unsigned kAllFields = kStoredFields<CohesionModel::jkr, RollingModel::sds>;

// A JKR law with rolling resistance; the DMT one with none is the default.
ContactLaw jkr_rolling_law() {
  return {.normal_stiffness_Pa = 43.6e6, .tangential_stiffness_Pa = 50e6, .friction = 0.5,
          .work_of_adhesion_N_per_m = 0.02, .cohesion = CohesionModel::jkr, .rolling = RollingModel::sds,
          .rolling_stiffness_N_per_m = 1e3, .rolling_damping_N_s_per_m = 1e-4, .rolling_friction = 0.1};
}

// A random state of every field, the JKR flag closed about half the time.
ContactState random_state(Rng& rng) {
  return {rng.uniform(-1e-6, 1e-6), rng.uniform(-1e-6, 1e-6), rng.uniform() < 0.5 ? 1.0 : 0.0};
}

bool same_state(const StateColumns& a, const StateColumns& b) {
  for (std::size_t f = 0; f < kStateFieldCount; ++f)
    if (a.field[f].size() != b.field[f].size() ||
        std::memcmp(a.field[f].data(), b.field[f].data(), a.field[f].size() * sizeof(double)) != 0)
      return false;
  return true;
}

bool cpu_has_avx512() {
  for (const InstructionSet set : available_instruction_sets())
    if (set == InstructionSet::avx512) return true;
  return false;
}

void push_constants(ConstantColumns& c, double effective_radius, double damping, double reach) {
  c.effective_radius.push_back(effective_radius);
  c.damping.push_back(damping);
  c.reach.push_back(reach);
}

// Disks on a jittered lattice, listed with the neighbours of a Verlet list: about half touch.
// A grid of disks with pairs to the right, above and above right of every i_step-th disk.
Scene scene(std::size_t disks, std::uint64_t seed, std::uint32_t i_step = 1) {
  Rng rng(seed);
  Scene s;
  s.history.stored = kAllFields;
  const std::size_t row = 20;
  for (std::size_t d = 0; d < disks; ++d) {
    s.x.push_back(2e-4 * static_cast<double>(d % row) + rng.uniform(-2e-5, 2e-5));
    s.y.push_back(2e-4 * static_cast<double>(d / row) + rng.uniform(-2e-5, 2e-5));
    s.vx.push_back(rng.uniform(-0.1, 0.1));
    s.vy.push_back(rng.uniform(-0.1, 0.1));
    s.omega.push_back(rng.uniform(-100, 100));
    s.radius.push_back(rng.uniform(0.95e-4, 1.1e-4));
  }
  for (std::uint32_t i = 0; i < disks; i += i_step)
    for (const std::uint32_t step : {1u, static_cast<std::uint32_t>(row), static_cast<std::uint32_t>(row + 1)}) {
      const std::uint32_t j = i + step;
      if (j >= disks) continue;
      s.pair_i.push_back(i);
      s.pair_j.push_back(j);
      s.radius_sum.push_back(s.radius[i] + s.radius[j]);
      s.radius_i.push_back(s.radius[i]);
      s.radius_j.push_back(s.radius[j]);
      const double effective_radius = rng.uniform(4e-5, 6e-5);
      // A reach 1 % beyond the radius sum: a closed pair a little apart still touches.
      push_constants(s.constants, effective_radius, rng.uniform(1e-3, 2e-3), 1.01 * s.radius_sum.back());
      s.history.push_back(random_state(rng));
    }
  return s;
}

template <typename T>
bool same_bits(const T* a, const T* b, std::size_t n) {
  return std::memcmp(a, b, n * sizeof(T)) == 0;
}

// The packed lanes [0, count) of two blocks: every input, bit for bit.
void check_same_lanes(const PairBlock& a, const PairBlock& b) {
  REQUIRE(a.count == b.count);
  CHECK(same_bits(a.pair, b.pair, a.count));
  CHECK(same_bits(a.disk_i, b.disk_i, a.count));
  CHECK(same_bits(a.disk_j, b.disk_j, a.count));
  for (const auto member : {&PairBlock::dx, &PairBlock::dy, &PairBlock::radius_i, &PairBlock::radius_j, &PairBlock::effective_radius,
                            &PairBlock::damping, &PairBlock::rvx, &PairBlock::rvy, &PairBlock::omega_i,
                            &PairBlock::omega_j})
    CHECK(same_bits(a.*member, b.*member, a.count));
  for (std::size_t f = 0; f < kStateFieldCount; ++f) CHECK(same_bits(a.state[f], b.state[f], a.count));
}

}  // namespace

TEST_CASE("the AVX-512 filter and gather give the scalar path's block bit for bit, at every chunk length") {
  if (!cpu_has_avx512()) {
    MESSAGE("skipped: this CPU has no AVX-512 F + VL, so the AVX-512 pack is not compared with the scalar one");
    return;
  }
  Scene base = scene(400, 7);
  REQUIRE(base.pair_i.size() > 3 * PairBlock::kCapacity);
  std::size_t touching_total = 0, open_total = 0;
  // Chunks of every length 1..kCapacity, starting at varied offsets: partial vector groups at
  // both the filter's and the gather's ends.
  // The JKR law with rolling (every state field, closed pairs touching out to their reach)
  // and the default law (the tangential spring only, the radius sum).
  std::size_t held_total = 0;
  for (const ContactLaw& law : {jkr_rolling_law(), ContactLaw{}})
  for (std::size_t length = 1; length <= PairBlock::kCapacity; ++length) {
    const bool jkr = law.cohesion == CohesionModel::jkr;
    const std::size_t begin = (length * 37) % (base.pair_i.size() - PairBlock::kCapacity);
    Scene a = base, b = base;
    if (!jkr) {
      for (Scene* scene : {&a, &b}) {
        scene->history.field[1].clear();
        scene->history.field[2].clear();
        scene->history.stored = 1;
      }
    }
    auto block_a = std::make_unique<PairBlock>(), block_b = std::make_unique<PairBlock>();
    pack_pair_block(InstructionSet::scalar, law, a.sources(), begin, begin + length, *block_a);
    pack_pair_block(InstructionSet::avx512, law, b.sources(), begin, begin + length, *block_b);
    REQUIRE(block_a->count == block_b->count);
    const std::size_t m = block_a->count;
    touching_total += m;
    open_total += length - m;
    check_same_lanes(*block_a, *block_b);
    CHECK(same_state(a.history, b.history));  // open states forgotten alike
    // The lanes are the touching pairs, in list order; the open ones' state is zero.
    std::vector<std::uint32_t> touching;
    for (std::size_t k = begin; k < begin + length; ++k) {
      const double dx = base.x[base.pair_i[k]] - base.x[base.pair_j[k]];
      const double dy = base.y[base.pair_i[k]] - base.y[base.pair_j[k]];
      const bool closed = jkr && base.history.field[kClosedField][k] != 0;
      const double limit = closed ? base.constants.reach[k] : base.radius_sum[k];
      const bool touches = dx * dx + dy * dy < limit * limit;
      held_total += touches && dx * dx + dy * dy >= base.radius_sum[k] * base.radius_sum[k];
      if (touches) touching.push_back(static_cast<std::uint32_t>(k));
      CHECK(a.history.field[0][k] == (touches ? base.history.field[0][k] : 0.0));
      if (jkr) CHECK(a.history.field[kClosedField][k] == (touches ? base.history.field[kClosedField][k] : 0.0));
    }
    CHECK(std::vector<std::uint32_t>(block_a->pair, block_a->pair + m) == touching);
    // Each lane carries its entry's disks, constants and spring.
    for (std::size_t l = 0; l < m; ++l) {
      const std::uint32_t k = block_a->pair[l];
      CHECK(block_a->disk_i[l] == base.pair_i[k]);
      CHECK(block_a->disk_j[l] == base.pair_j[k]);
      CHECK(block_a->effective_radius[l] == base.constants.effective_radius[k]);
      CHECK(block_a->damping[l] == base.constants.damping[k]);
      CHECK(block_a->state[0][l] == base.history.field[0][k]);
      CHECK(block_a->radius_j[l] == base.radius[base.pair_j[k]]);
      CHECK(block_a->rvx[l] == base.vx[base.pair_i[k]] - base.vx[base.pair_j[k]]);
    }
  }
  CHECK(touching_total > 1000);  // both kinds well represented
  CHECK(open_total > 1000);
  CHECK(held_total > 30);  // closed JKR pairs past the radius sum
}

TEST_CASE("the AVX-512 pack fetches i's values alike whether eight entries span few disks or many") {
  if (!cpu_has_avx512()) {
    MESSAGE("skipped: this CPU has no AVX-512 F + VL");
    return;
  }
  // Every ninth disk has pairs: eight entries span more than 16 disks, so the pack gathers
  // where a dense list lets it load and permute; the list's last entries reach the arrays' end.
  Scene base = scene(400, 11, 9);
  std::size_t wide = 0;
  for (std::size_t k = 0; k + 8 <= base.pair_i.size(); k += 8) wide += base.pair_i[k + 7] - base.pair_i[k] >= 16;
  REQUIRE(wide > 10);
  REQUIRE(base.pair_i.back() + 16 > base.x.size());
  for (std::size_t length = 1; length <= PairBlock::kCapacity; ++length) {
    const std::size_t begin = base.pair_i.size() - length - (length * 13) % 40;
    Scene a = base, b = base;
    auto block_a = std::make_unique<PairBlock>(), block_b = std::make_unique<PairBlock>();
    pack_pair_block(InstructionSet::scalar, jkr_rolling_law(), a.sources(), begin, begin + length, *block_a);
    pack_pair_block(InstructionSet::avx512, jkr_rolling_law(), b.sources(), begin, begin + length, *block_b);
    check_same_lanes(*block_a, *block_b);
    CHECK(same_state(a.history, b.history));
  }
}

TEST_CASE("the block's lanes give contact_force's forces and springs bit for bit, capped lanes included") {
  // The lanes form the kinematics from the block's inputs and leave the capped springs'
  // division to a second pass; every lane must still be exactly the scalar law of contact.hpp,
  // in every damping mode and friction cap, on every instruction-set path.
  for (const InstructionSet set : available_instruction_sets())
    for (const DampingMode damping : {DampingMode::restitution, DampingMode::lammps_hertz_history})
      for (const FrictionCap cap : {FrictionCap::elastic_plus_cohesive, FrictionCap::total_normal})
        for (const double phi : {0.0, 0.02})
        for (const bool extended : {false, true}) {  // the default law; JKR with rolling
          CAPTURE(std::string(to_string(set)));
          CAPTURE(extended);
          ContactLaw law = extended ? jkr_rolling_law() : ContactLaw{};
          law.work_of_adhesion_N_per_m = extended ? 0.02 : phi;
          law.cap = cap;
          law.damping = damping;
          if (!extended) {
            law.normal_stiffness_Pa = 43.6e6;
            law.tangential_stiffness_Pa = 50e6;
            law.friction = 0.5;
          }
          Rng rng(11);
          auto block = std::make_unique<PairBlock>();
          PairBlock& b = *block;
          b.count = 61;  // a partial last vector
          for (std::size_t l = 0; l < b.count; ++l) {
            b.radius_i[l] = rng.uniform(0.5e-4, 1.5e-4);
            b.radius_j[l] = rng.uniform(0.5e-4, 1.5e-4);
            const double radius_sum = b.radius_i[l] + b.radius_j[l];
            const double dist = radius_sum * (1.0 - rng.uniform(1e-4, 2e-2));
            const double angle = rng.uniform(0, 6.283);
            b.dx[l] = dist * std::cos(angle);
            b.dy[l] = dist * std::sin(angle);
            b.effective_radius[l] = b.radius_i[l] * b.radius_j[l] / radius_sum;
            b.damping[l] = rng.uniform(1e-4, 1e-3);
            b.rvx[l] = rng.uniform(-0.2, 0.2);
            b.rvy[l] = rng.uniform(-0.2, 0.2);
            b.omega_i[l] = rng.uniform(-500, 500);
            b.omega_j[l] = rng.uniform(-500, 500);
            b.state[0][l] = rng.uniform(-3e-6, 3e-6);  // about half beyond the cap
            b.state[1][l] = extended ? rng.uniform(-3e-6, 3e-6) : 0.0;  // rolling: some beyond its cap
            b.state[2][l] = extended ? 1.0 : 0.0;
          }
          const PairBlock before = b;
          const double dt = 1e-7;
          evaluate_pair_block(set, law, dt, b);
          int capped = 0;
          for (std::size_t l = 0; l < b.count; ++l) {
            const ContactKinematics k = contact_kinematics(
                {before.dx[l], before.dy[l], before.dx[l] * before.dx[l] + before.dy[l] * before.dy[l],
                 before.radius_i[l] + before.radius_j[l], before.radius_i[l], before.radius_j[l], before.rvx[l], before.rvy[l], before.omega_i[l], before.omega_j[l]});
            ContactState state{before.state[0][l], before.state[1][l], before.state[2][l]};
            const double uncapped = state.tangential_spring_m + k.tangential_speed_m_per_s * dt;
            const PairConstants constants{before.effective_radius[l], before.damping[l], before.damping[l]};
            const ContactOutcome out = contact_outcome(k, contact_force(law, constants, k, state, dt));
            capped += state.tangential_spring_m != uncapped;
            CHECK(b.state[0][l] == state.tangential_spring_m);
            CHECK(b.state[1][l] == state.rolling_spring_m);
            CHECK(b.state[2][l] == state.closed);
            CHECK(b.force_x[l] == out.force_x_N);
            CHECK(b.force_y[l] == out.force_y_N);
            CHECK(b.torque_i[l] == out.torque_i_N_m);
            CHECK(b.torque_j[l] == out.torque_j_N_m);
            CHECK(b.overlap[l] == k.overlap_m);
          }
          CHECK(capped > 5);  // both kinds of lane present
          CHECK(capped < static_cast<int>(b.count) - 5);
        }
}

TEST_CASE("the AVX-512 wall pack gives the scalar one's block bit for bit, its lanes are wall_proximity's contacts") {
  if (!cpu_has_avx512()) {
    MESSAGE("skipped: this CPU has no AVX-512 F + VL, so the AVX-512 pack is not compared with the scalar one");
    return;
  }
  // A zigzag of segments whose end vertices are owned in every combination, and disks scattered
  // about it, each listed with the three nearest segments: contacts along segments, at owned
  // and unowned vertices, and misses.
  Rng rng(5);
  std::vector<Segment> walls;
  for (int w = 0; w < 20; ++w)
    walls.push_back({1e-3 * w, w % 2 ? 5e-4 : 0.0, 1e-3 * (w + 1), w % 2 ? 0.0 : 5e-4, w % 3 != 0, w % 2 == 0});
  std::vector<double> x, y, vx, vy, omega, radius;
  std::vector<std::uint32_t> disk, owns;
  std::vector<double> ax, ay, ex, ey, length_sq;
  StateColumns history;
  history.stored = kAllFields;
  ConstantColumns constants;
  std::vector<std::size_t> wall_of;
  for (std::uint32_t d = 0; d < 300; ++d) {
    x.push_back(rng.uniform(0, 0.02));
    const int w = std::min(19, static_cast<int>(x.back() / 1e-3));
    const double along = x.back() / 1e-3 - w;
    y.push_back((w % 2 ? 5e-4 * (1 - along) : 5e-4 * along) + rng.uniform(-1.5e-4, 1.5e-4));
    vx.push_back(rng.uniform(-0.1, 0.1));
    vy.push_back(rng.uniform(-0.1, 0.1));
    omega.push_back(rng.uniform(-100, 100));
    radius.push_back(rng.uniform(0.5e-4, 1.2e-4));
    for (const int near : {std::max(0, w - 1), w, std::min(19, w + 1)}) {
      const Segment& s = walls[static_cast<std::size_t>(near)];
      disk.push_back(d);
      wall_of.push_back(static_cast<std::size_t>(near));
      ax.push_back(s.ax);
      ay.push_back(s.ay);
      ex.push_back(s.bx - s.ax);
      ey.push_back(s.by - s.ay);
      length_sq.push_back(ex.back() * ex.back() + ey.back() * ey.back());
      owns.push_back((s.owns_a ? 1u : 0u) | (s.owns_b ? 2u : 0u));
      push_constants(constants, radius.back(), rng.uniform(1e-3, 2e-3), 1.05 * radius.back());
      history.push_back(random_state(rng));
    }
  }
  std::size_t touching_total = 0, open_total = 0, held_total = 0;
  for (const ContactLaw& law : {jkr_rolling_law(), ContactLaw{}})
  for (std::size_t length = 1; length <= PairBlock::kCapacity; ++length) {
    const bool jkr = law.cohesion == CohesionModel::jkr;
    const std::size_t begin = (length * 29) % (disk.size() - PairBlock::kCapacity);
    StateColumns history_a = history, history_b = history;
    if (!jkr) {
      for (StateColumns* h : {&history_a, &history_b}) {
        h->field[1].clear();
        h->field[2].clear();
        h->stored = 1;
      }
    }
    const auto sources = [&](StateColumns& h) {
      return WallSources{x.data(),  y.data(),  vx.data(), vy.data(),        omega.data(), radius.data(),
                         disk.data(), ax.data(), ay.data(), ex.data(),      ey.data(),    length_sq.data(),
                         owns.data(), constants,     h};
    };
    auto block_a = std::make_unique<PairBlock>(), block_b = std::make_unique<PairBlock>();
    pack_wall_block(InstructionSet::scalar, law, sources(history_a), begin, begin + length, *block_a);
    pack_wall_block(InstructionSet::avx512, law, sources(history_b), begin, begin + length, *block_b);
    REQUIRE(block_a->count == block_b->count);
    const std::size_t m = block_a->count;
    touching_total += m;
    open_total += length - m;
    check_same_lanes(*block_a, *block_b);
    CHECK(same_state(history_a, history_b));
    std::vector<std::uint32_t> touching;
    for (std::size_t k = begin; k < begin + length; ++k) {
      const WallProximity prox = wall_proximity(walls[wall_of[k]], x[disk[k]], y[disk[k]]);
      const bool closed = jkr && history.field[kClosedField][k] != 0;
      const bool touches = prox.valid && prox.distance_m < (closed ? constants.reach[k] : radius[disk[k]]);
      held_total += touches && prox.distance_m >= radius[disk[k]];
      if (touches) touching.push_back(static_cast<std::uint32_t>(k));
      CHECK(history_a.field[0][k] == (touches ? history.field[0][k] : 0.0));
    }
    CHECK(std::vector<std::uint32_t>(block_a->pair, block_a->pair + m) == touching);
    for (std::size_t l = 0; l < m; ++l) {
      const std::uint32_t k = block_a->pair[l];
      CHECK(block_a->disk_i[l] == disk[k]);
      CHECK(block_a->disk_j[l] == PairBlock::kNoDisk);  // a wall lane has no second disk
      CHECK(block_a->damping[l] == constants.damping[k]);
      CHECK(block_a->effective_radius[l] == radius[disk[k]]);
      CHECK(block_a->state[0][l] == history.field[0][k]);
    }
  }
  CHECK(touching_total > 1000);
  CHECK(open_total > 1000);
  CHECK(held_total > 20);
}
