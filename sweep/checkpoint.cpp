#include "sweep/checkpoint.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "sweep/hash.hpp"

namespace clogmap::sweep {
namespace fs = std::filesystem;
namespace {

std::string config_hash(const json& run_config) { return hex64(fnv1a64(run_config.dump())); }

struct CheckpointFile {
  json header;
  std::string state;
};

// The header and the state of a checkpoint file; nullopt with `why` when it is damaged.
std::optional<CheckpointFile> read_checkpoint(const fs::path& file, std::string& why) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  const std::string bytes = text.str();
  const std::size_t newline = bytes.find('\n');
  CheckpointFile out;
  if (newline != std::string::npos) out.header = json::parse(bytes.substr(0, newline), nullptr, false);
  if (!out.header.is_object() || out.header.value("clogmap_checkpoint", 0) != 1) {
    why = "not a clogmap checkpoint";
    return std::nullopt;
  }
  out.state = bytes.substr(newline + 1);
  std::uint32_t crc = 0;
  if (out.header.value("state_bytes", std::uint64_t{0}) != out.state.size() ||
      !parse_hex32(out.header.value("state_crc32", std::string()), crc) || crc != crc32(out.state)) {
    why = "damaged (its length or checksum does not match)";
    return std::nullopt;
  }
  return out;
}

}  // namespace

CheckpointStore::CheckpointStore(const fs::path& sweep_dir) : dir_(sweep_dir / kCheckpointFolder) {}

fs::path CheckpointStore::file_of(const Task& task) const { return dir_ / (hex64(task.id) + ".state"); }

std::optional<std::string> CheckpointStore::load(const Task& task, const json& run_config, std::string& why) const {
  why.clear();
  std::error_code ec;
  if (!fs::exists(file_of(task), ec)) return std::nullopt;
  std::optional<CheckpointFile> file = read_checkpoint(file_of(task), why);
  if (!file) return std::nullopt;
  if (file->header.value("config_hash", std::string()) != config_hash(run_config)) {
    why = "taken from another run config";
    return std::nullopt;
  }
  return std::move(file->state);
}

void CheckpointStore::save(const Task& task, const json& run_config, const std::string& state,
                           const engine::RunProgress& at) const {
  const json header = {{"clogmap_checkpoint", 1},
                       {"task", hex64(task.id)},
                       {"index", task.index},
                       {"point", task.point},
                       {"repetition", task.repetition},
                       {"config_hash", config_hash(run_config)},
                       {"phase", at.phase},
                       {"phase_time_s", at.sim_time_s},
                       {"phase_time_limit_s", at.phase_time_limit_s},
                       {"present", at.present},
                       {"discharged", at.discharged},
                       {"particle_steps", at.particle_steps},
                       {"state_bytes", state.size()},
                       {"state_crc32", hex32(crc32(state))}};
  fs::create_directories(dir_);
  write_file_atomic(file_of(task), header.dump() + "\n" + state);
}

void CheckpointStore::remove(const Task& task) const {
  std::error_code ec;
  fs::remove(file_of(task), ec);
}

std::vector<json> checkpoint_headers(const fs::path& sweep_dir) {
  std::vector<json> headers;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(sweep_dir / kCheckpointFolder, ec)) {
    if (entry.path().extension() != ".state") continue;
    std::string why;
    if (std::optional<CheckpointFile> file = read_checkpoint(entry.path(), why)) headers.push_back(file->header);
  }
  std::sort(headers.begin(), headers.end(),
            [](const json& a, const json& b) { return a.value("index", 0) < b.value("index", 0); });
  return headers;
}

}  // namespace clogmap::sweep
