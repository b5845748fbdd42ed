#include "engine/instruction_set.hpp"

#include <cstdlib>
#include <stdexcept>

namespace clogmap::engine {

const char* to_string(InstructionSet set) {
  switch (set) {
    case InstructionSet::scalar: return "scalar";
    case InstructionSet::avx2: return "avx2";
    case InstructionSet::avx512: return "avx512";
  }
  return "?";
}

std::vector<InstructionSet> available_instruction_sets() {
  std::vector<InstructionSet> sets{InstructionSet::scalar};
  if (__builtin_cpu_supports("avx2")) sets.push_back(InstructionSet::avx2);
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl")) sets.push_back(InstructionSet::avx512);
  return sets;
}

InstructionSet instruction_set_from_environment() {
  const std::vector<InstructionSet> available = available_instruction_sets();
  const char* forced = std::getenv("CLOGMAP_ISA");
  if (forced == nullptr || *forced == '\0') return available.back();
  const std::string name = forced;
  for (const InstructionSet set : {InstructionSet::scalar, InstructionSet::avx2, InstructionSet::avx512}) {
    if (name != to_string(set)) continue;
    for (const InstructionSet a : available)
      if (a == set) return set;
    throw std::invalid_argument("CLOGMAP_ISA: this CPU cannot run the " + name + " path");
  }
  throw std::invalid_argument("CLOGMAP_ISA: '" + name + "' is not one of scalar, avx2, avx512");
}

}  // namespace clogmap::engine
