// Unbounded sizes refused at once, with one line and nothing written (issue
// 14 item 15): an ensemble that cannot fit in memory, an aero table that
// declares more values than its file holds, devices given as input files
// (/dev/zero never ends), and an animation of more frames than allowed.
#include <doctest/doctest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <vector>
#include <string>

#include "run/run_memory.hpp"
#include "io/aero_db_io.hpp"
#include "io/case_reader.hpp"
#include "io/csv_table.hpp"
#include "io/input_error.hpp"
#include "io/input_file.hpp"
#include "io/mesh_reader.hpp"
#include "io/vtk_writers.hpp"
#include "support/cli.hpp"
#include "support/errors.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

namespace fs = std::filesystem;

const std::string kSource = DTRAJ_SOURCE_DIR;

// A short drop, as a Monte Carlo ensemble of `samples` (the text of the key).
std::string DropCase(const std::string& samples, const std::string& output = "") {
  return "[debris]\naero = \"" + kSource + "/examples/default/sphere.aero\"\nmass = 0.1\n"
         "inertia = [1e-4, 1e-4, 1e-4]\n[end]\nt_max = 5\n[initial]\nposition = [0, 0, 2]\n"
         "[monte_carlo]\nsamples = " + samples + "\nseed = 1\n"
         "[dispersions]\nposition = { x = { dist = \"normal\", mean = 0, sd = 1 } }\n" + output;
}

// `dtraj ARGS` ended with exit status 1 and one line on stderr holding `part`.
void CheckRefused(const Result& r, const std::string& part) {
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  CHECK(r.status == 1);
  CHECK(Lines(r.err).size() == 1);
  CHECK(Has(r.err, "dtraj: error: "));
  CHECK(Has(r.err, part));
}

}  // namespace

TEST_CASE("app limits: an ensemble that cannot fit in memory is refused before any output") {
  const TempDir tmp("dtraj-limits");
  for (const char* n : {"1e12", "1e9", "4294967296"}) {
    CAPTURE(n);
    const std::string out = tmp / "out";
    const Result r = Dtraj(tmp, "run " + Quote(tmp.Write("case.toml", DropCase(n))) + " --out " + Quote(out));
    CheckRefused(r, "samples fit in one run");
    CHECK(Has(r.err, "bytes per sample"));
    CHECK_FALSE(fs::exists(out));  // nothing made, not even the folder
  }
  // --samples replaces the count: checked the same way
  const Result over = Dtraj(tmp, "run " + Quote(tmp.Write("case.toml", DropCase("10"))) + " --samples 1000000000000 --out " +
                                     Quote(tmp / "out2"));
  CheckRefused(over, "samples fit in one run");
  CHECK_FALSE(fs::exists(tmp / "out2"));
}

TEST_CASE("app limits: bytes per sample and the refusal's arithmetic") {
  const TempDir tmp("dtraj-limits");
  const Case c = ReadCase(tmp.Write("case.toml", DropCase("10")));
  const SampleBytes b = BytesPerSample(c);
  // the summary is streamed to its files: what stays is the statistics' (and
  // impacts.vtp's) share; measured on this case (README, "Memory")
  CHECK(b.stations == 0);  // no envelope stations without [statistics] envelopes on a flat drop
  CHECK(b.total() > 100);
  CHECK(b.total() < 600);
  const std::uint64_t memory = 1000000000;  // 1 GB: half of it holds this many samples
  const std::uint64_t fit = static_cast<std::uint64_t>(0.5 * 1e9 / static_cast<double>(b.total()));
  CHECK_NOTHROW(CheckEnsembleFits(c, fit, memory));
  try {
    CheckEnsembleFits(c, fit + 2, memory);
    FAIL("expected a refusal");
  } catch (const std::runtime_error& e) {
    CHECK(Has(e.what(), "at most " + std::to_string(fit) + " samples fit in one run"));
  }
  CHECK_NOTHROW(CheckEnsembleFits(c, 1u << 30, 0));  // unknown memory: no check
}

// The limit is the smallest of the physical memory, a cgroup v2 memory.max and
// RLIMIT_AS (issue 14 item 15: only the physical memory was seen), 0 meaning
// unknown or unlimited; the run may plan to hold half of it.
TEST_CASE("app limits: the memory limit is the smallest of the physical memory, the cgroup's and RLIMIT_AS") {
  const std::uint64_t GB = 1000000000;
  CHECK(MemoryLimitBytes(64 * GB, 0, 0) == 64 * GB);       // no cgroup limit ("max"), RLIMIT_AS unlimited
  CHECK(MemoryLimitBytes(64 * GB, 8 * GB, 0) == 8 * GB);   // a container's cgroup
  CHECK(MemoryLimitBytes(64 * GB, 0, 4 * GB) == 4 * GB);   // ulimit -v
  CHECK(MemoryLimitBytes(64 * GB, 8 * GB, 4 * GB) == 4 * GB);
  CHECK(MemoryLimitBytes(64 * GB, 2 * GB, 4 * GB) == 2 * GB);
  CHECK(MemoryLimitBytes(3 * GB, 8 * GB, 4 * GB) == 3 * GB);  // limits above the RAM change nothing
  CHECK(MemoryLimitBytes(0, 0, 4 * GB) == 4 * GB);             // the RAM unknown
  CHECK(MemoryLimitBytes(0, 0, 0) == 0);                       // nothing known: no check
  // this process: never above the physical memory
  const std::uint64_t here = MemoryLimitBytes();
  CHECK(here > 0);
  CHECK(here <= PhysicalMemoryBytes());
  if (AddressSpaceLimitBytes() > 0) CHECK(here <= AddressSpaceLimitBytes());
  if (CgroupMemoryBytes() > 0) CHECK(here <= CgroupMemoryBytes());
}

// Under `ulimit -v` (RLIMIT_AS of 3 GB) a run that half of the physical memory
// would hold is refused, quoting the smaller limit.
TEST_CASE("app limits: dtraj run honours RLIMIT_AS") {
#if defined(__SANITIZE_ADDRESS__)
  MESSAGE("skipped under AddressSanitizer, whose shadow memory needs an unlimited address space");
  return;
#endif
  const TempDir tmp("dtraj-limits");
  const Case c = ReadCase(tmp.Write("case.toml", DropCase("10")));
  const std::uint64_t kib = 3000000, limit = kib * 1024;  // ulimit -v counts KiB: 3.07 GB
  // more samples than half of 3.07 GB holds, fewer than half of the RAM does (unless the RAM is smaller)
  const std::uint64_t n = static_cast<std::uint64_t>(0.6 * static_cast<double>(limit) /
                                                     static_cast<double>(BytesPerSample(c).total()));
  const std::string out = tmp / "out";
  const Result r = Dtraj(tmp, "run " + Quote(tmp / "case.toml") + " --samples " + std::to_string(n) + " --out " + Quote(out),
                         "ulimit -v " + std::to_string(kib) + " && ");
  CheckRefused(r, "samples fit in one run");
  if (CgroupMemoryBytes() == 0 || CgroupMemoryBytes() > limit) CHECK(Has(r.err, "of the 3.07 GB this run may use"));
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("app limits: an aero table declaring more values than its file holds ends in a located error") {
  const TempDir tmp("dtraj-limits");
  // 2000 x 1000 x 2000 ordinates: a CX table of 4e9 values (32 GB), cut short after one block
  auto ordinates = [](const char* key, int n, double lo, double step) {
    // appends only: GCC 12 at -O3 gives a false -Wrestrict on "..." + string&&
    std::string s = key;
    s += ' ';
    s += std::to_string(n);
    for (int i = 0; i < n; ++i) {
      s += ' ';
      s += std::to_string(lo + step * i);
    }
    s += '\n';
    return s;
  };
  std::string text = "dtraj-aero 1\nshape bomb\nprovenance limits test\nunits SI\nref_area 1\nref_length 1\n"
                     "ref_point 0 0 0\n";
  text += ordinates("alpha_deg", 2000, -180.0, 359.0 / 1999.0);
  text += ordinates("beta_deg", 1000, -90.0, 179.0 / 999.0);
  text += ordinates("mach", 2000, 0.0, 0.01);
  const int table_line = 11;
  text += "CX table\n" + std::string(2000 * 2, ' ');
  for (int i = 0; i < 2000; ++i) text += "0 ";
  text += "\n";
  const std::string path = tmp.Write("bomb.aero", text);
  const std::string msg = ErrorOf([&] { ReadAeroDatabase(path); });
  CHECK(Has(msg, path + ":" + std::to_string(table_line + 1) + ": CX: unexpected end of file after 1 of 2000000 blocks"));
  // the CLI says the same in one line
  CheckRefused(Dtraj(tmp, "aero info " + Quote(path)), "unexpected end of file");
}

TEST_CASE("app limits: devices, folders and oversized files are refused as inputs") {
  const TempDir tmp("dtraj-limits");
  CHECK(Has(ErrorOf([] { ReadInputFile("/dev/zero"); }), "/dev/zero: is not a regular file"));
  CHECK(Has(ErrorOf([&] { ReadInputFile(tmp.path().string()); }), "is a folder"));
  CHECK(Has(ErrorOf([&] { ReadInputFile(tmp / "none.txt"); }), "cannot open file: No such file"));
  const std::string big = tmp.Write("big.txt", std::string(100, 'x'));
  CHECK(Has(ErrorOf([&] { ReadInputFile(big, 99); }), "is 100 bytes, more than the 99 bytes"));
  CHECK(ReadInputFile(big, 100) == std::string(100, 'x'));
  // every reader goes through it
  CHECK(Has(ErrorOf([] { ReadAeroDatabase("/dev/zero"); }), "not a regular file"));
  CHECK(Has(ErrorOf([] { ReadCase("/dev/zero"); }), "not a regular file"));
  CHECK(Has(ErrorOf([] { CsvTable::Read("/dev/zero"); }), "not a regular file"));
  CHECK(Has(ErrorOf([] { ReadStl("/dev/zero"); }), "not a regular file"));
  CHECK(Has(ErrorOf([] { ReadObj("/dev/zero"); }), "not a regular file"));
}

TEST_CASE("app limits: /dev/zero through the CLI ends at once") {
  const TempDir tmp("dtraj-limits");
  // a hang would be killed by timeout (status 124), not reported as status 1
  for (const std::string& args : {std::string("aero info /dev/zero"), std::string("aero check /dev/zero"),
                                  std::string("aero sphere --cd-table /dev/zero --diameter 0.1 --out ") +
                                      Quote(tmp / "s.aero"),
                                  std::string("run /dev/zero"), std::string("field info /dev/zero")}) {
    CAPTURE(args);
    const std::string cmd = "timeout 20 " + Quote(kCli) + " " + args + " >" + Quote(tmp / "o.txt") + " 2>" +
                            Quote(tmp / "e.txt");
    const int raw = std::system(cmd.c_str());
    Result r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.err = ReadText(tmp / "e.txt");
    CheckRefused(r, "/dev/zero");
  }
  CHECK_FALSE(fs::exists(tmp / "s.aero"));
}

TEST_CASE("app limits: an animation of more frames than allowed is refused before the run") {
  const TempDir tmp("dtraj-limits");
  const std::string out = tmp / "out";
  const std::string text = DropCase("2", "[output]\nhistory_samples = 2\nanimation_dt = 1e-7\n");
  const std::string path = tmp.Write("case.toml", text);
  const std::string msg = ErrorOf([&] { ReadCase(path); });
  CHECK(Has(msg, "output.animation_dt: a frame every 1e-07 s up to end.t_max = 5 s makes 50000001 frame files"));
  CHECK(Has(msg, "more than the limit of 10000"));
  CheckRefused(Dtraj(tmp, "run " + Quote(path) + " --out " + Quote(out)), "animation_dt");
  CHECK_FALSE(fs::exists(out));
  // without histories there are no bodies to animate: nothing to refuse
  CHECK_NOTHROW(ReadCase(tmp.Write("case.toml", DropCase("2", "[output]\nanimation_dt = 1e-7\n"))));
  // the writer keeps the bound too
  std::vector<TrackHistory> tracks(1);
  tracks[0].rows.resize(2);
  tracks[0].rows[1].t_s = 1.0;
  CHECK_THROWS_AS(WriteBodiesSeries(tmp / "pv", "bodies", tracks, 1e-5), std::invalid_argument);
  CHECK_FALSE(fs::exists(tmp / "pv/bodies.pvd"));
}

}  // namespace dtraj::test
