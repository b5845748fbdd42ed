// bench/ab: two builds of the engine in one process, stepped in alternating bursts on the same
// filled state, so that the machine's slow spells fall on both alike (see run.sh).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

void* make_A(const std::vector<std::string>&, const std::string&, long);
void* make_B(const std::vector<std::string>&, const std::string&, long);
std::pair<double, double> burst_A(void*, long);
std::pair<double, double> burst_B(void*, long);
std::string fingerprint_A(void*);
std::string fingerprint_B(void*);

int main(int argc, char** argv) {
  const bool json = argc > 1 && std::string(argv[1]) == "--json";
  if (json) --argc, ++argv;
  if (argc < 5) {
    std::fprintf(stderr, "usage: ab [--json] STATE_FILE ROUNDS BURST_STEPS WARMUP_STEPS [key=value ...]\n");
    return 2;
  }
  const std::string state = argv[1];
  const int rounds = std::atoi(argv[2]);
  const long burst = std::atol(argv[3]), warmup = std::atol(argv[4]);
  const std::vector<std::string> sets(argv + 5, argv + argc);
  void* a = make_A(sets, state, warmup);
  void* b = make_B(sets, state, warmup);
  std::vector<double> ns[2];
  double seconds[2] = {0, 0}, particle_steps[2] = {0, 0};
  for (int r = 0; r < rounds; ++r)
    for (int turn = 0; turn < 2; ++turn) {
      const int side = (r + turn) % 2;  // A first in even rounds, B first in odd ones
      const auto [t, ps] = side == 0 ? burst_A(a, burst) : burst_B(b, burst);
      ns[side].push_back(1e9 * t / ps);
      seconds[side] += t;
      particle_steps[side] += ps;
    }
  double mean[2], fastest[2];
  for (int side = 0; side < 2; ++side) {
    mean[side] = 1e9 * seconds[side] / particle_steps[side];
    fastest[side] = *std::min_element(ns[side].begin(), ns[side].end());
  }
  std::printf("ns per particle-step (CPU time), %d rounds of %ld steps each:\n", rounds, burst);
  std::printf("  A: mean %.2f, fastest round %.2f\n  B: mean %.2f, fastest round %.2f\n", mean[0], fastest[0],
              mean[1], fastest[1]);
  std::printf("  B/A: mean %.3f, fastest %.3f\n", mean[1] / mean[0], fastest[1] / fastest[0]);
  const std::string fa = fingerprint_A(a), fb = fingerprint_B(b);
  std::printf("A: %s\nB: %s\nsame bits: %s\n", fa.c_str(), fb.c_str(), fa == fb ? "yes" : "no");
  if (json)
    std::printf("{\"bench\":\"ab\",\"rounds\":%d,\"burst_steps\":%ld,\"a_mean_ns\":%.4f,\"b_mean_ns\":%.4f,"
                "\"b_over_a_mean\":%.4f,\"b_over_a_fastest\":%.4f,\"same_bits\":%s}\n",
                rounds, burst, mean[0], mean[1], mean[1] / mean[0], fastest[1] / fastest[0], fa == fb ? "true" : "false");
}
