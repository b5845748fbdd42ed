// A sweep of recirculating runs through the binary: results.h5, the CSVs and clog_rate.csv
// bit-identical for 1 and 2 threads, /clog_rate one row per grid point; a sweep without
// recirculation writes no clog rate.
#include <doctest/doctest.h>

#include <algorithm>

#include "tests/sweep_test_support.hpp"

namespace {
namespace t = clogmap::sweep_test;
}  // namespace

TEST_CASE("sweep e2e: recirculating runs give clog_rate.csv and /clog_rate, the same bits for 1 and 2 threads") {
  const t::SpecSweep sweep(std::string(CLOGMAP_SOURCE_DIR) + "/tests/data/sweep_recirculate.json",
                           {"results.h5", "phase_diagram.csv", "clog_rate.csv"});
  t::TempDir tmp;
  const t::Result r = t::run(sweep.args(tmp / "out", 2), tmp.path());
  REQUIRE_MESSAGE(r.status == 0, r.err);
  sweep.check_same_as_reference(tmp / "out");
  const std::string csv = sweep.reference().at("clog_rate.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 3);  // header + 2 grid points
  CHECK(csv.rfind("hopper.included_angle_deg,runs,avalanches,clogs,censored,exposure_grains,mean_size,", 0) == 0);
  const t::Result h5 = t::run({"/usr/bin/python3", "-c",
                               "import h5py, math, sys\n"
                               "f = h5py.File(sys.argv[1], 'r')\n"
                               "g = f['clog_rate']\n"
                               "assert g['runs'][:].tolist() == [2, 2], g['runs'][:]\n"
                               "assert g['arch_grains'][0] == 10\n"
                               "assert all(g['clogs'][:] > 0)\n"
                               "for lo, m, hi in zip(g['mean_size_lo'][:], g['mean_size'][:], g['mean_size_hi'][:]):\n"
                               "    assert lo < m < hi, (lo, m, hi)\n"
                               "for name in g: assert 'units' in g[name].attrs, name\n"
                               "print('ok')\n",
                               (tmp / "out" / "results.h5").string()},
                              tmp.path());
  CHECK_MESSAGE(h5.status == 0, h5.err);
  CHECK(h5.out == "ok\n");
}

TEST_CASE("sweep e2e: a sweep without recirculation writes no clog rate") {
  const t::SpecSweep sweep(std::string(CLOGMAP_SOURCE_DIR) + "/tests/data/sweep_tiny.json", {"results.h5"});
  const std::filesystem::path out = sweep.reference_folder();
  CHECK_FALSE(std::filesystem::exists(out / "clog_rate.csv"));
  const t::Result h5 = t::run({"/usr/bin/python3", "-c",
                               "import h5py, sys\nprint('clog_rate' in h5py.File(sys.argv[1], 'r'))\n",
                               (out / "results.h5").string()},
                              out);
  CHECK(h5.out == "False\n");
}
