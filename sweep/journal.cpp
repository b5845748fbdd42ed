#include "sweep/journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sweep/hash.hpp"

namespace clogmap::sweep {
namespace {

[[noreturn]] void fail(const std::string& what, const std::filesystem::path& path) {
  throw std::runtime_error(what + " " + path.string() + ": " + std::strerror(errno));
}

void write_all(int fd, const std::string& bytes, const std::filesystem::path& path) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", path);
    }
    done += static_cast<std::size_t>(n);
  }
}

void fsync_directory(const std::filesystem::path& dir) {
  // A new or renamed file is durable only once its directory entry is.
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) fail("cannot open directory", dir);
  ::fsync(fd);
  ::close(fd);
}

std::string read_all(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return {};
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Parses one line without its newline; false if the checksum or JSON is bad.
bool decode_line(const std::string& line, json& out) {
  if (line.size() < 10 || line[8] != ' ') return false;
  std::uint32_t stored = 0;
  if (!parse_hex32(std::string_view(line).substr(0, 8), stored)) return false;
  const std::string_view body = std::string_view(line).substr(9);
  if (crc32(body) != stored) return false;
  out = json::parse(body, nullptr, /*allow_exceptions=*/false);
  return !out.is_discarded() && out.is_object();
}

}  // namespace

std::string encode_record(const json& record) {
  const std::string body = record.dump();
  return hex32(crc32(body)) + " " + body + "\n";
}

JournalScan scan_journal(const std::string& text) {
  JournalScan scan;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    const bool complete = end != std::string::npos;
    json record;
    bool ok = complete && decode_line(text.substr(pos, end - pos), record);
    if (ok) {
      const bool is_header = record.contains("clogmap_journal");
      if (scan.header.is_null()) {
        // Only an intact first line may be the header; task records need one before them.
        ok = is_header && scan.clean;
        if (ok) scan.header = std::move(record);
      } else {
        ok = !is_header;
        if (ok) scan.records.push_back(std::move(record));
      }
    }
    if (!ok) {
      ++scan.discarded;
      scan.clean = false;
    }
    pos = complete ? end + 1 : text.size();
    if (scan.clean) scan.valid_prefix = pos;
  }
  return scan;
}

JournalScan read_journal(const std::filesystem::path& file) { return scan_journal(read_all(file)); }

Journal::Journal(const std::filesystem::path& file, const std::string& spec_hash, const json& header_fields,
                 const std::vector<std::string>& also_accepted)
    : file_(file) {
  const std::string text = read_all(file);
  scan_ = scan_journal(text);
  json header = header_fields;
  header["clogmap_journal"] = 1;
  header["spec_hash"] = spec_hash;
  const std::string named = scan_.header.is_null() ? spec_hash : scan_.header.value("spec_hash", std::string());
  if (named != spec_hash && std::find(also_accepted.begin(), also_accepted.end(), named) == also_accepted.end())
    throw std::runtime_error("journal " + file.string() + " belongs to spec " +
                             scan_.header.value("spec_hash", std::string("?")) + ", not " + spec_hash);
  if (scan_.header.is_null()) {
    // Nothing trustworthy (a fresh folder, or a crash while the header was being written).
    scan_.records.clear();
    scan_.header = header;
    write_file_atomic(file, encode_record(header));
  } else if (!scan_.clean) {
    // Damage only at the end (the kill -9 case) is cut off; damage further in keeps the valid
    // records behind it by rewriting the file from them.
    const bool tail_only = scan_journal(text.substr(0, scan_.valid_prefix)).records.size() == scan_.records.size();
    if (tail_only) {
      if (::truncate(file.c_str(), static_cast<off_t>(scan_.valid_prefix)) != 0) fail("cannot truncate", file);
    } else {
      std::string rewritten = encode_record(scan_.header);
      for (const json& r : scan_.records) rewritten += encode_record(r);
      write_file_atomic(file, rewritten);
    }
  }
  fd_ = ::open(file.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) fail("cannot open", file);
  if (!scan_.clean && ::fsync(fd_) != 0) fail("cannot fsync", file);
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

void Journal::append(const json& record) {
  const std::string line = encode_record(record);
  std::lock_guard<std::mutex> lock(mutex_);
  // O_APPEND + one write per record: a crash leaves at most one torn line, at the end.
  write_all(fd_, line, file_);
  if (::fsync(fd_) != 0) fail("cannot fsync", file_);
}

void rename_journal_spec(const std::filesystem::path& file, const std::string& spec_hash) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return;
  const std::string text = read_all(file);
  JournalScan scan = scan_journal(text);
  if (scan.header.is_null()) return;  // nothing trustworthy: opening it starts it afresh
  scan.header["spec_hash"] = spec_hash;
  // Only the first line changes: the records, and any damage for the next open to report and
  // cut, stay byte for byte.
  write_file_atomic(file, encode_record(scan.header) + text.substr(text.find('\n') + 1));
}

void write_file_atomic(const std::filesystem::path& path, const std::string& bytes) {
  const std::filesystem::path temp = path.string() + ".tmp";
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create", temp);
  write_all(fd, bytes, temp);
  if (::fsync(fd) != 0) fail("cannot fsync", temp);
  ::close(fd);
  if (::rename(temp.c_str(), path.c_str()) != 0) fail("cannot rename to", path);
  fsync_directory(path.parent_path());
}

}  // namespace clogmap::sweep
