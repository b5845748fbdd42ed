// The journal: checksummed lines, a torn or corrupt tail discarded (never trusted), damage
// further in removed without losing the valid records behind it.
#include <doctest/doctest.h>

#include "sweep/journal.hpp"
#include "sweep/task_status.hpp"
#include "tests/sweep_test_support.hpp"

namespace {

using clogmap::sweep::json;
namespace sw = clogmap::sweep;
namespace t = clogmap::sweep_test;

json record(int i) { return {{"id", sw::json(i)}, {"status", "drained"}, {"result", {{"x", 0.1 * i}}}}; }

std::string three_records(const std::filesystem::path& file) {
  {
    sw::Journal journal(file, "feedface00000000");
    for (int i = 0; i < 3; ++i) journal.append(record(i));
  }
  return t::read_file(file);
}

}  // namespace

TEST_CASE("sweep journal: records round-trip and a reopened journal appends after them") {
  t::TempDir tmp;
  const auto file = tmp / "journal.log";
  three_records(file);
  sw::Journal again(file, "feedface00000000");
  REQUIRE(again.records().size() == 3);
  CHECK(again.records()[2] == record(2));
  CHECK(again.discarded() == 0);
  again.append(record(3));
  CHECK(sw::read_journal(file).records.size() == 4);
  CHECK_THROWS_WITH_AS(sw::Journal(file, "0123456789abcdef"), doctest::Contains("belongs to spec"), std::runtime_error);
}

TEST_CASE("sweep journal: a torn last record (kill -9 mid-write) is discarded and truncated away") {
  t::TempDir tmp;
  const auto file = tmp / "journal.log";
  const std::string intact = three_records(file);
  const std::string next = sw::encode_record(record(3));
  for (std::size_t cut : {std::size_t{1}, std::size_t{9}, next.size() / 2, next.size() - 1}) {
    CAPTURE(cut);
    t::write_text(file, intact + next.substr(0, cut));
    const sw::JournalScan scan = sw::read_journal(file);
    CHECK(scan.records.size() == 3);
    CHECK(scan.discarded == 1);
    CHECK_FALSE(scan.clean);
    sw::Journal journal(file, "feedface00000000");
    CHECK(journal.records().size() == 3);
    CHECK(t::read_file(file) == intact);  // the torn bytes are gone before anything is appended
  }
}

TEST_CASE("sweep journal: a complete but corrupt last record (bad checksum or flipped byte) is never trusted") {
  t::TempDir tmp;
  const auto file = tmp / "journal.log";
  const std::string intact = three_records(file);
  std::string bad = sw::encode_record(record(3));
  bad[bad.size() / 2] ^= 0x20;  // a flipped bit inside the JSON
  t::write_text(file, intact + bad);
  sw::Journal journal(file, "feedface00000000");
  CHECK(journal.records().size() == 3);
  CHECK(journal.discarded() == 1);
  CHECK(t::read_file(file) == intact);
  // A line that is valid JSON with a wrong checksum is rejected as well.
  t::write_text(file, intact + "00000000 {\"id\": 9}\n");
  CHECK(sw::read_journal(file).records.size() == 3);
}

TEST_CASE("sweep journal: damage in the middle drops only the damaged line") {
  t::TempDir tmp;
  const auto file = tmp / "journal.log";
  std::string text = three_records(file);
  const std::size_t second = text.find('\n', text.find('\n') + 1) + 1;  // start of record 1
  text[second + 3] = 'x';                                               // break record 1's checksum
  t::write_text(file, text);
  {
    sw::Journal journal(file, "feedface00000000");
    REQUIRE(journal.records().size() == 2);
    CHECK(journal.records()[0] == record(0));
    CHECK(journal.records()[1] == record(2));
  }
  const sw::JournalScan scan = sw::read_journal(file);
  CHECK(scan.clean);
  CHECK(scan.records.size() == 2);
}

TEST_CASE("sweep journal: a missing or empty or header-less file starts a fresh journal") {
  t::TempDir tmp;
  const auto file = tmp / "journal.log";
  for (const char* content : {"", "garbage without newline", "00000000 {}\n"}) {
    t::write_text(file, content);
    sw::Journal journal(file, "feedface00000000");
    CHECK(journal.records().empty());
    CHECK(sw::read_journal(file).header["spec_hash"] == "feedface00000000");
  }
}

TEST_CASE("sweep journal: an earlier hash of the same sweep opens it; renaming its spec changes the header alone") {
  t::TempDir tmp;
  const auto file = tmp / "journal.log";
  const std::string intact = three_records(file);
  {
    sw::Journal accepted(file, "0123456789abcdef", json::object(), {"feedface00000000"});
    CHECK(accepted.records().size() == 3);
    CHECK(accepted.header()["spec_hash"] == "feedface00000000");  // opening renames nothing
  }
  CHECK(t::read_file(file) == intact);
  CHECK_THROWS_WITH_AS(sw::Journal(file, "0123456789abcdef", json::object(), {"0000000000000000"}),
                       doctest::Contains("belongs to spec feedface00000000"), std::runtime_error);
  // Damage behind the header stays for the next open to report and cut.
  t::write_text(file, intact + "1234abcd {\"id\":");
  sw::rename_journal_spec(file, "0123456789abcdef");
  const std::string renamed = t::read_file(file);
  const std::string old_header = intact.substr(0, intact.find('\n') + 1);
  CHECK(renamed.substr(renamed.find('\n') + 1) == intact.substr(old_header.size()) + "1234abcd {\"id\":");
  const sw::JournalScan scan = sw::read_journal(file);
  CHECK(scan.header["spec_hash"] == "0123456789abcdef");
  CHECK(scan.header["clogmap_journal"] == 1);
  CHECK(scan.records.size() == 3);
  CHECK(scan.discarded == 1);
  sw::rename_journal_spec(tmp / "none.log", "0123456789abcdef");
  CHECK_FALSE(std::filesystem::exists(tmp / "none.log"));
}

TEST_CASE("task status: one parser of the journal's status text") {
  using clogmap::sweep::TaskStatus;
  namespace sw = clogmap::sweep;
  for (const TaskStatus s : {TaskStatus::drained, TaskStatus::clogged, TaskStatus::timeout, TaskStatus::unstable,
                             TaskStatus::wall_stuck, TaskStatus::failed})
    CHECK(sw::record_status(sw::json{{"status", sw::to_string(s)}}) == s);
  for (const auto e : {clogmap::engine::RunStatus::drained, clogmap::engine::RunStatus::clogged,
                       clogmap::engine::RunStatus::timeout, clogmap::engine::RunStatus::unstable,
                       clogmap::engine::RunStatus::wall_stuck})
    CHECK(std::string(sw::to_string(sw::task_status(e))) == clogmap::engine::to_string(e));
  // What no version wrote, or no status at all, is a failure, never an outcome.
  CHECK(sw::record_status(sw::json{{"status", "Clogged"}}) == TaskStatus::failed);
  CHECK(sw::record_status(sw::json{{"status", 3}}) == TaskStatus::failed);
  CHECK(sw::record_status(sw::json::object()) == TaskStatus::failed);
  CHECK(sw::record_status(sw::json()) == TaskStatus::failed);
  CHECK(sw::counts_for_clogging(TaskStatus::timeout));
  CHECK_FALSE(sw::is_observation(TaskStatus::timeout));
  CHECK(sw::is_observation(TaskStatus::wall_stuck));
  CHECK_FALSE(sw::counts_for_clogging(TaskStatus::unstable));
  CHECK(sw::is_failure(TaskStatus::unstable));
  CHECK_FALSE(sw::is_failure(TaskStatus::timeout));
}
