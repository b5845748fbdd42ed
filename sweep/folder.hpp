// A sweep's output folder: what it holds (check_directory), making it hold a spec
// (claim_folder, DIR/spec.json), the shard its journal records, and the lock a sweep or a merge
// holds on it while it writes there.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sweep/journal.hpp"
#include "sweep/spec.hpp"

namespace clogmap::sweep {

inline constexpr const char* kJournalFile = "journal.log";
inline constexpr const char* kSpecFile = "spec.json";

// What DIR holds, as check_directory found it.
struct HeldSweep {
  std::string hash;       // the spec_hash of DIR/spec.json; empty when DIR holds no spec
  // How the spec extends the boundary search DIR holds ("max_runs_per_point 12 -> 24"); empty
  // when DIR holds this very spec, or none.
  std::string extension;
};

// Refusals (a different spec in DIR, --resume of nothing, DIR not a folder) throw
// config::InputError with path "--out"; nothing is created or changed before that check.
// A spec may continue a boundary search of the same identity (SweepSpec::identity) with a
// larger boundary.max_runs_per_point or a smaller boundary.relative_precision: that search,
// replayed under the new stop rule, is the one the new spec runs from its start. A smaller
// budget or a looser precision is refused naming the key (its stopped points may have spent
// more than it allows). `restart_available`: whether the command has --restart to suggest.
HeldSweep check_directory(const SweepSpec& spec, const std::filesystem::path& dir, bool restart, bool resume,
                          bool restart_available);

// Makes DIR (checked by check_directory) hold `spec`: writes DIR/spec.json when DIR has none,
// and when the spec extends DIR's search, first makes DIR's journal header name the spec's
// identity (a journal from before extensions names the old spec's hash), then rewrites
// spec.json, so that DIR describes the search it holds from then on.
void claim_folder(const SweepSpec& spec, const std::filesystem::path& dir, const HeldSweep& held);

// DIR/spec.json as a path string.
std::string spec_file_of(const std::filesystem::path& dir);

// The folder of `spec_file` when it is a sweep folder's own spec.json (named so, and carrying
// the spec_hash a sweep writes), else empty: `clogmap sweep DIR/spec.json` continues DIR.
std::filesystem::path sweep_folder_of(const std::filesystem::path& spec_file);

// The shard a journal's header says its folder runs ({"index": K, "count": N}, K from 1);
// nullopt for a whole sweep or a merged folder.
struct ShardId {
  std::size_t index = 0, count = 1;  // index from 0
};
std::optional<ShardId> journal_shard(const JournalScan& journal);

// Every record of DIR's journal, in journal order.
std::vector<json> journal_records(const std::filesystem::path& dir);

// Removes everything a sweep writes into DIR (its spec, journal, outputs and checkpoints/
// folder), nothing else: --restart.
void remove_owned_files(const std::filesystem::path& dir);

// Exclusive flock on DIR itself for the lifetime of a sweep or a merge: two sweeps appending
// to one journal would each skip nothing the other is running. The kernel drops it when the
// process dies, so kill -9 leaves no stale lock. Throws std::runtime_error when DIR is taken.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::filesystem::path& dir);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_;
};

}  // namespace clogmap::sweep
