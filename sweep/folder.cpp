#include "sweep/folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <stdexcept>

#include "config/output_paths.hpp"
#include "config/run_config_json.hpp"
#include "sweep/checkpoint.hpp"

namespace clogmap::sweep {
namespace {

namespace fs = std::filesystem;
using config::InputError;

// Everything a sweep writes into DIR (and its checkpoints/ folder); --restart removes exactly
// these, nothing else.
const char* const kOwnedFiles[] = {kSpecFile,           kJournalFile,        "results.h5",
                                   "phase_diagram.csv", "phase_diagram.svg", "boundary.csv"};

// DIR/spec.json: the canonical spec with its hash, as every sweep folder holds it.
void write_spec_file(const SweepSpec& spec, const fs::path& dir) {
  json saved = spec.canonical;
  saved["spec_hash"] = spec.hash;
  write_file_atomic(dir / kSpecFile, saved.dump(2) + "\n");
}

}  // namespace

DirectoryLock::DirectoryLock(const fs::path& dir) : fd_(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
  if (fd_ < 0) throw std::runtime_error("cannot open " + dir.string());
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw std::runtime_error("another clogmap sweep or merge is using " + dir.string());
  }
}

DirectoryLock::~DirectoryLock() { ::close(fd_); }

void remove_owned_files(const fs::path& dir) {
  std::error_code ec;
  for (const char* name : kOwnedFiles) fs::remove(dir / name, ec);
  fs::remove_all(dir / kCheckpointFolder, ec);
}

std::vector<json> journal_records(const fs::path& dir) { return read_journal(dir / kJournalFile).records; }

std::optional<ShardId> journal_shard(const JournalScan& journal) {
  if (!journal.header.is_object() || !journal.header.contains("shard")) return std::nullopt;
  const json& shard = journal.header["shard"];
  if (!shard.is_object() || !shard.value("index", json()).is_number_integer() ||
      !shard.value("count", json()).is_number_integer())
    return std::nullopt;
  const long long k = shard["index"].get<long long>(), n = shard["count"].get<long long>();
  if (k < 1 || k > n) return std::nullopt;
  return ShardId{static_cast<std::size_t>(k - 1), static_cast<std::size_t>(n)};
}

HeldSweep check_directory(const SweepSpec& spec, const fs::path& dir, bool restart, bool resume,
                          bool restart_available) {
  const std::string discard = restart_available ? "use --restart to discard it" : "remove it or give another --out";
  const std::string elsewhere =
      restart_available ? "use --restart to discard its results, or another --out" : "give another --out";
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    if (resume) throw InputError("--out", "no sweep to resume in " + dir.string());
    return {};
  }
  if (!fs::is_directory(dir, ec)) throw InputError("--out", dir.string() + " exists and is not a directory");
  if (restart) return {};
  const fs::path spec_path = dir / kSpecFile;
  if (!fs::exists(spec_path, ec)) {
    if (fs::exists(dir / kJournalFile, ec))
      throw InputError("--out", dir.string() + " has a journal but no spec.json; " + discard);
    if (resume) throw InputError("--out", "no sweep to resume in " + dir.string());
    return {};
  }
  SweepSpec existing;
  try {
    existing = load_spec(spec_path.string());
  } catch (const InputError& e) {
    throw InputError("--out", spec_path.string() + " is not a valid spec (" + e.what() + "); " + discard);
  }
  if (existing.identity != spec.identity)
    throw InputError("--out", dir.string() + " holds a different sweep (spec hash " + existing.hash + ", this spec " +
                                  spec.hash + "); " + elsewhere);
  HeldSweep held{existing.hash, ""};
  if (existing.hash == spec.hash) return held;
  // The same search with other stop settings. Only a later stop replays the folder's rounds as
  // they ran: an earlier one would leave points that already ran past it.
  const SearchSettings& was = existing.boundary->settings;
  const SearchSettings& now = spec.boundary->settings;
  if (now.max_runs < was.max_runs)
    throw InputError("boundary.max_runs_per_point",
                     dir.string() + " holds a search of up to " + std::to_string(was.max_runs) +
                         " runs per point and this spec has " + std::to_string(now.max_runs) +
                         ": a search can be extended to a larger budget, never cut back; " + elsewhere);
  if (now.relative_precision > was.relative_precision)
    throw InputError("boundary.relative_precision",
                     dir.string() + " holds a search to relative_precision " +
                         value_text(json(was.relative_precision)) + " and this spec has " +
                         value_text(json(now.relative_precision)) +
                         ": a search can be extended to a tighter precision, never loosened; " + elsewhere);
  const auto change = [&](const char* key, const std::string& from, const std::string& to) {
    if (from == to) return;
    held.extension += (held.extension.empty() ? "" : ", ") + std::string(key) + " " + from + " -> " + to;
  };
  change("max_runs_per_point", std::to_string(was.max_runs), std::to_string(now.max_runs));
  change("relative_precision", value_text(json(was.relative_precision)), value_text(json(now.relative_precision)));
  return held;
}

void claim_folder(const SweepSpec& spec, const fs::path& dir, const HeldSweep& held) {
  std::error_code ec;
  if (held.extension.empty()) {
    if (!fs::exists(dir / kSpecFile, ec)) write_spec_file(spec, dir);
    return;
  }
  // The journal first: a crash between the two leaves a header naming the identity, which
  // either spec accepts.
  const json header = read_journal(dir / kJournalFile).header;
  if (header.is_object() && header.value("spec_hash", std::string()) == held.hash)
    rename_journal_spec(dir / kJournalFile, spec.identity);
  write_spec_file(spec, dir);
}

std::string spec_file_of(const fs::path& dir) { return (dir / kSpecFile).string(); }

fs::path sweep_folder_of(const fs::path& spec_file) {
  if (spec_file.filename() != kSpecFile) return {};
  json document;
  try {
    document = config::read_json_file(spec_file.string());
  } catch (const InputError&) {
    return {};  // load_spec reports it
  }
  if (!document.is_object() || !document.contains("spec_hash")) return {};
  const fs::path folder = spec_file.parent_path();
  return folder.empty() ? fs::path(".") : folder;
}

}  // namespace clogmap::sweep
