// Crash-safe, append-only record of finished tasks: the single source of truth for resume.
// One line per record, "<crc32 hex> <compact JSON>\n", written with one write(2) + fsync.
#pragma once

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace clogmap::sweep {

using nlohmann::json;

// One line of the journal, newline included.
std::string encode_record(const json& record);

struct JournalScan {
  json header;                   // first record ({"clogmap_journal": 1, "spec_hash": ...}); null if none
  std::vector<json> records;     // valid task records after the header, in file order
  std::size_t valid_prefix = 0;  // bytes up to the first bad or torn line
  std::size_t discarded = 0;     // lines rejected (bad checksum, bad JSON, no newline)
  bool clean = true;             // every byte of the file belongs to a valid line
};

// Pure: splits text into lines and keeps those whose checksum and JSON are intact. A final
// line without its newline is a torn write and is discarded like a corrupt one.
JournalScan scan_journal(const std::string& text);

// Reads a journal file without changing it (for `clogmap status`). A missing file is empty.
JournalScan read_journal(const std::filesystem::path& file);

class Journal {
 public:
  // Opens file for appending, creating it with a header naming spec_hash (plus header_fields,
  // e.g. the shard the folder runs) if absent or empty. Damaged lines are removed first (a
  // torn tail is truncated; damage further in rewrites the file from its valid lines,
  // atomically). Throws std::runtime_error if the header names another spec than spec_hash or
  // one of also_accepted (a hash that journals of the same sweep written before may name).
  Journal(const std::filesystem::path& file, const std::string& spec_hash,
          const json& header_fields = json::object(), const std::vector<std::string>& also_accepted = {});
  const json& header() const { return scan_.header; }
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  const std::vector<json>& records() const { return scan_.records; }
  std::size_t discarded() const { return scan_.discarded; }

  // Appends one record and returns after fsync; safe to call from several threads.
  void append(const json& record);

 private:
  std::filesystem::path file_;
  int fd_ = -1;
  JournalScan scan_;
  std::mutex mutex_;
};

// Makes the header of the journal `file` name spec_hash, its other fields and every valid
// record kept (the file rewritten atomically): for a folder whose spec changes in a way that
// keeps its records valid. A missing file is left missing.
void rename_journal_spec(const std::filesystem::path& file, const std::string& spec_hash);

// Writes bytes to path via a temporary file in the same folder, fsync and rename, so readers
// see the old file or the new one, never a half-written one.
void write_file_atomic(const std::filesystem::path& path, const std::string& bytes);

}  // namespace clogmap::sweep
