// Which instruction-set path the hot loops take: the pair and wall fills (AVX-512 gathers and
// compress, or scalar code) and the law and kick clones (8, 4 or 2 lanes). Every path gives the
// same bits; forcing one lets a test compare them on one host.
#pragma once

#include <string>
#include <vector>

namespace clogmap::engine {

enum class InstructionSet {
  scalar,  // scalar fills, baseline (SSE2) clones
  avx2,    // scalar fills, AVX2 clones
  avx512,  // AVX-512 F + VL fills and clones
};

const char* to_string(InstructionSet set);

// The paths this CPU can run, scalar first.
std::vector<InstructionSet> available_instruction_sets();

// The best path this CPU has, unless the environment variable CLOGMAP_ISA names one
// (scalar | avx2 | avx512). Throws std::invalid_argument ("CLOGMAP_ISA: ...") for an unknown
// name or a path this CPU lacks.
InstructionSet instruction_set_from_environment();

}  // namespace clogmap::engine
