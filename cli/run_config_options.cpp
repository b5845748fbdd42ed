#include "cli/run_config_options.hpp"

#include <limits>

namespace clogmap::cli {
namespace {

// --seed N: a decimal integer in the run config's seed range, refused with the option's name.
std::string seed_assignment(const std::string& text) {
  const bool digits = !text.empty() && text.size() <= 19 && text.find_first_not_of("0123456789") == std::string::npos;
  if (!digits || std::stoull(text) > static_cast<unsigned long long>(std::numeric_limits<long long>::max()))
    throw config::InputError("--seed", "expected an integer in [0, 9223372036854775807], got \"" + text + "\"");
  return "seed=" + text;
}

}  // namespace

RunConfigOptions::RunConfigOptions(CLI::App* command, File file, bool with_seed) : command_(command) {
  if (file == File::positional)
    command->add_option("config", config_path_, "Run config JSON (default: the built-in defaults)");
  else
    command->add_option("--config", config_path_, "Run config JSON (default: the built-in defaults)");
  set_option_ = command
                    ->add_option("--set", sets_,
                                 "Override a key by dotted path, e.g. material.cohesion_N_per_m=0.01; the --set "
                                 "and --seed options apply in command-line order")
                    ->expected(1)
                    ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
                    ->allow_extra_args(false);
  if (with_seed)
    seed_option_ = command->add_option("--seed", seeds_, "Random seed: the same as --set seed=N, in command-line order")
                       ->expected(1)
                       ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
                       ->allow_extra_args(false);
}

std::vector<std::string> RunConfigOptions::assignments() const {
  // CLI11 keeps each option's values apart; its parse order (one entry per value) interleaves them.
  std::vector<std::string> out;
  std::size_t next_set = 0, next_seed = 0;
  for (const CLI::Option* option : command_->parse_order()) {
    if (option == set_option_ && next_set < sets_.size()) out.push_back(sets_[next_set++]);
    if (option == seed_option_ && next_seed < seeds_.size()) out.push_back(seed_assignment(seeds_[next_seed++]));
  }
  return out;
}

config::json RunConfigOptions::resolve() const { return config::resolve_run_file(config_path_, assignments()); }

std::string RunConfigOptions::source() const {
  return config_path_.empty() ? std::string("(built-in defaults)") : config_path_;
}

}  // namespace clogmap::cli
