// The clogmap binary at its edges: output paths checked before any simulation step, arguments
// that make no sense refused, contact's dt held to the stable bound. Every refusal is one line
// naming the option, exit status 2, nothing written.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "test_helpers.hpp"

namespace {

namespace fs = std::filesystem;
using clogmap::test::binary;
using clogmap::test::run_command;

// A run whose fill alone takes a few seconds: a refusal must come before it.
const std::string kSmallRun = " --set particles.count=40 --set hopper.throat_length_m=0.002 --set max_time_s=0.001";

std::size_t lines(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

// One line naming `option`, exit status 2.
void check_refused(const clogmap::test::CommandResult& r, const std::string& option) {
  INFO(r.output);
  CHECK(r.exit_status == 2);
  CHECK(lines(r.output) == 1);
  CHECK(r.output.find(option) != std::string::npos);
  CHECK(r.output.find("filesystem error") == std::string::npos);
}

}  // namespace

TEST_CASE("cli: run and export-lammps check their output paths before the first simulation step") {
  const std::string dir = clogmap::test::scratch_dir("cli_outputs");
  std::ofstream(dir + "/a_file") << "keep";
  const std::string run = binary() + " run" + kSmallRun;
  // Each would have run the whole fill and discharge, then failed with exit 1.
  check_refused(run_command(run + " --out " + dir), "--out");                          // a directory
  check_refused(run_command(run + " --out " + dir + "/a_file/r.json"), "--out");       // below a file
  check_refused(run_command(run + " --snapshot-dir " + dir + "/a_file/s"), "--snapshot-dir");
  check_refused(run_command(run + " --snapshot-dir " + dir + "/a_file"), "--snapshot-dir");
  check_refused(run_command(binary() + " export-lammps --set particles.count=40 --out " + dir + "/a_file/lmp"), "--out");
  CHECK(clogmap::test::run_command("cat " + dir + "/a_file").output == "keep");

  SUBCASE("a missing folder of --out is created, and the result lands there") {
    const auto r = run_command(run + " --out " + dir + "/new/deeper/r.json");
    INFO(r.output);
    CHECK(r.exit_status == 0);
    CHECK(fs::exists(dir + "/new/deeper/r.json"));
    CHECK_FALSE(fs::exists(dir + "/new/deeper/r.json.tmp"));
  }
}

TEST_CASE("cli: arguments that make no sense are refused with one line naming the option and exit 2") {
  const std::string sweep = binary() + " sweep --validate";
  for (const char* shard : {"1/-2", "0/2", "3/2", "1/0", "+1/2", "1/2/3", "1/ 2", "a/b", "1/99999999999999999999"}) {
    CAPTURE(shard);
    check_refused(run_command(sweep + " --shard '" + shard + "'"), "--shard");
  }
  for (const char* threads : {"0", "-1", "abc", "1.5"}) {
    CAPTURE(threads);
    const auto r = run_command(binary() + " sweep --quiet --out /nonexistent/x --threads " + threads);
    check_refused(r, "--threads");
    CHECK(r.output.size() < 200);  // not "Value 0 not in range 0.000000 to <309 digits>"
  }
  check_refused(run_command(sweep + " --threads 2"), "--threads");  // --validate runs nothing
  check_refused(run_command(binary() + " run --seed abc" + kSmallRun), "--seed");
  check_refused(run_command(binary() + " run --seed -1" + kSmallRun), "--seed");
  check_refused(run_command(binary() + " run --bogus"), "--bogus");
  check_refused(run_command(binary() + " export-lammps --out x --steps 1e30"), "--steps");
  check_refused(run_command(binary() + " status /nonexistent"), "/nonexistent");
  check_refused(run_command(binary() + " sweep --resume --out /nonexistent/x"), "--out");
  // contact: inf and NaN used to hang in a 1e8-step loop; --dt <= 0 silently meant the default.
  const std::string contact = "timeout 20 " + binary() + " contact";
  check_refused(run_command(contact + " --r1 5e-5 --r2 5e-5 --speed inf"), "--speed");
  check_refused(run_command(contact + " --r1 inf --r2 5e-5 --speed 0.1"), "--r1");
  check_refused(run_command(contact + " --r1 5e-5 --r2 5e-5 --speed 0.1 --angle-deg nan"), "--angle-deg");
  check_refused(run_command(contact + " --r1 5e-5 --r2 5e-5 --speed 0.1 --dt -1"), "--dt");
  check_refused(run_command(contact + " --r1 5e-5 --r2 5e-5 --speed 0.1 --dt 0"), "--dt");
  // Options the command would ignore.
  check_refused(run_command(contact + " --r1 5e-5 --r2 5e-5 --capture-speed --dt 1e-9"), "--dt");
  check_refused(run_command(contact + " --r1 5e-5 --r2 5e-5 --capture-speed --speed 0.1"), "--speed");
  check_refused(run_command(contact + " --r1 5e-5 --r2 5e-5 --speed 0.1 --set gravity_G=0.16"), "gravity_G");
  check_refused(run_command(contact + " --r1 5e-5 --r2 5e-5 --speed 0.1 --set dt_s=1e-9"), "dt_s");
  check_refused(run_command(contact + " --r1 5e-5 --r2 5e-5 --speed 0.1 --force-dt"), "--force-dt");
}

TEST_CASE("cli: contact refuses a --dt above the stable bound as run does, unless --force-dt") {
  const std::string contact = "timeout 20 " + binary() + " contact --r1 5e-5 --r2 5e-5 --speed 0.1";
  // dt = 1e-3 s used to report stuck: true with an overlap of the radius, as if it were physics.
  const auto refused = run_command(contact + " --dt 1e-3");
  check_refused(refused, "--dt");
  CHECK(refused.output.find("stable bound") != std::string::npos);
  const auto forced = run_command(contact + " --dt 1e-3 --force-dt");
  CHECK(forced.exit_status == 0);
  // The default dt and one just below the bound run; the output says the bound.
  const auto fine = run_command(contact);
  REQUIRE(fine.exit_status == 0);
  CHECK(fine.output.find("\"stable_dt_s\"") != std::string::npos);
  CHECK(fine.output.find("\"stuck\": false") != std::string::npos);
}
