// Inputs the fuzz targets (fuzz/, README.md "Fuzzing") found to crash, hang
// or exhaust memory in a reader, each refused now with an InputError. The
// binary ones are in tests/data/fuzz_regressions/ (tests/data/README.md).
#include <doctest/doctest.h>

#include <hdf5.h>

#include <cmath>
#include <string>

#include "io/aero_db_io.hpp"
#include "io/case_reader.hpp"
#include "io/cgns_file.hpp"
#include "io/cgns_reader.hpp"
#include "io/hdf5_util.hpp"
#include "io/loci_reader.hpp"
#include "support/errors.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

const std::string kRegressions = std::string(DTRAJ_TEST_DATA_DIR) + "/fuzz_regressions/";

constexpr const char* kAeroHead = "dtraj-aero 1\nshape plate\nunits SI\nref_area 1\nref_length 1\nref_point 0 0 0\n";
constexpr const char* kAeroBody =
    "alpha_deg 1 0\nbeta_deg 1 0\nmach 1 0\n"
    "CX constant 0\nCY constant 0\nCZ constant 0\nCl constant 0\nCm constant 0\nCn constant 0\n";

// fuzz_aero: a lone '\r' inside the provenance line was kept; the writer then
// refused the database with std::invalid_argument (it cannot hold a '\r').
TEST_CASE("fuzz regressions: aero free text with a control byte is refused at its line") {
  const std::string cr = std::string(kAeroHead) + "provenance wind \r tunnel\n" + kAeroBody;
  const std::string e = ErrorOf([&] { ParseAeroDatabase(cr, "t.aero"); });
  CHECK(Has(e, "t.aero:7: provenance: expected printable text, found the control byte 0x0d at character 6"));
  std::string nul = std::string(kAeroHead) + kAeroBody;
  nul.replace(nul.find("plate"), 5, std::string("pl\0te", 5));
  CHECK(Has(ErrorOf([&] { ParseAeroDatabase(nul, "t.aero"); }), "t.aero:2: shape: expected printable text, found "
                                                                  "the control byte 0x00 at character 3"));
  // a tab is text
  const std::string tab = std::string(kAeroHead) + "provenance a\tb\n" + kAeroBody;
  CHECK(ParseAeroDatabase(tab, "t.aero").provenance == "a\tb");
}

// fuzz_motions_csv: two times of a [[motions]] table 1e-320 s apart. The
// estimated velocity (p1 - p0) / h overflowed to inf (and 0 * (1 / h) made a
// NaN where the positions agree); the case was accepted and its release rode
// the frame off as non_finite. Such a table is refused at its entry now; equal
// poses that close give a frame at rest.
TEST_CASE("fuzz regressions: a motion table whose times are too close for its motion is refused") {
  const TempDir tmp("fuzzreg");
  const std::string head = "[debris]\naero = \"" + std::string(DTRAJ_SOURCE_DIR) +
                           "/examples/default/sphere.aero\"\nmass = 0.5\ninertia = [5e-4, 5e-4, 5e-4]\n"
                           "[[motions]]\nname = \"crane\"\ntable = \"";
  const std::string tail = "\"\n[initial]\nframe = \"crane\"\ntime = 0.5\nposition = [0.0, 0.0, 2.0]\n";
  auto read = [&](const std::string& table) { return ParseCase(head + table + tail, tmp / "case.toml"); };
  const std::string e = ErrorOf([&] { read(kRegressions + "motions_subnormal_step.csv"); });
  CAPTURE(e);
  CHECK(Has(e, "motions_subnormal_step.csv: motion 'crane', entry 1: the velocity estimated from the positions is not finite"));
  // the attitude the same way: 90 deg of yaw in 1e-320 s
  tmp.Write("turn.csv", "t,x,y,z,psi,theta,phi\n0,0,0,0,0,0,0\n1e-320,0,0,0,90,0,0\n");
  CHECK(Has(ErrorOf([&] { read("turn.csv"); }), "turn.csv: motion 'crane', entry 2: the angular velocity"));
  // no motion in those 1e-320 s: at rest, finite
  tmp.Write("still.csv", "t,x,y,z\n0,0,0,0\n1e-320,0,0,0\n");
  const Case c = read("still.csv");
  REQUIRE(c.motions.size() == 1);
  for (const Vec3d& v : c.motions[0].velocities()) CHECK(Norm(v) == 0.0);
  const FramePose f = c.motions[0].At(0.5);
  CHECK(Norm(f.v_W) == 0.0);
  CHECK(Norm(f.w_W) == 0.0);
  CHECK(std::isfinite(c.releases.at(0).init.x0.p_W().z));
}

// fuzz_vog: a mutated positions type (a float member about 4 GB wide) made
// HDF5's type conversion allocate 4 GB before it failed.
TEST_CASE("fuzz regressions: a .vog whose positions have an impossible number type is refused") {
  const std::string e = ErrorOf([&] { ReadVog(kRegressions + "vog_positions_huge_member.vog"); });
  CAPTURE(e);
  CHECK(Has(e, "dataset /node_info/positions cannot be read"));
  CHECK(Has(e, "(a damaged file)"));
}

// fuzz_vog: a mutated dataspace of /face_info/cluster_info declared 2^59
// bytes (and its layout message as many stored): the reader allocated for them.
TEST_CASE("fuzz regressions: a .vog whose cluster bytes declare 2^59 elements is refused") {
  const std::string e = ErrorOf([&] { ReadVog(kRegressions + "vog_cluster_info_huge_count.vog"); });
  CAPTURE(e);
  CHECK(Has(e, "dataset /face_info/cluster_info cannot be read: 576460752303433005 elements of 1 bytes declared"));
}

// fuzz_vog (CI): a group's local heap declares 3 GiB of data. HDF5 sizes a
// buffer from that field (libFuzzer stopped the 3 GiB malloc; a plain build's
// succeeds lazily and the read past the end of the file fails); the lookup
// error then read as "missing dataset". It is named as a damaged group now.
TEST_CASE("fuzz regressions: a .vog whose group heap declares 3 GiB is refused as damaged, not as missing") {
  const std::string e = ErrorOf([&] { ReadVog(kRegressions + "vog_local_heap_3GiB.vog"); });
  CAPTURE(e);
  CHECK(Has(e, "vog_local_heap_3GiB.vog: cannot look up /face_info/cluster_sizes (a damaged group?)"));
  CHECK_FALSE(Has(e, "missing"));
}

// The same bound for a dataset that declares more elements than the file
// stores: HDF5 would allocate for all of them (and return fill values).
TEST_CASE("fuzz regressions: an HDF5 dataset declaring more values than it stores is refused") {
  const TempDir dir("fuzzreg");
  const std::string path = dir.Write("unwritten.h5", "");
  {
    const h5::Id file = h5::write::CreateFile(path);
    const hsize_t dims[1] = {1000};
    const h5::Id space(H5Screate_simple(1, dims, nullptr), H5Sclose);
    const h5::Id set(H5Dcreate2(file.get(), "d", H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                     H5Dclose);
    REQUIRE(set.valid());  // never written: no storage allocated
  }
  const h5::File f(path);
  const std::string e = ErrorOf([&] { f.ReadReals("d"); });
  CHECK(Has(e, "dataset d cannot be read: 1000 elements of 8 bytes declared, but only 0 bytes stored (a damaged file)"));
}

// Damaged CGNS files on which the libraries under the reader fail in memory:
// the ADF code overruns a heap buffer (an abort), HDF5's group iteration
// frees an invalid pointer (a crash under ASan; in a release build the heap
// is silently damaged). The library runs only in a child process
// (io/cgns_file.hpp ReadInChild): each file is refused with one error, and
// this process goes on.
TEST_CASE("fuzz regressions: CGNS files that crash the CGNS or HDF5 library are refused, not fatal") {
  // the sanitizer build reads in-process (io/CMakeLists.txt): there these files are what ASan reports
  if (!cgns::ReadsInChildProcess()) return;
  for (const char* name : {"cgns_adf_sub_node_table_overflow.cgns", "cgns_hdf5_dense_group_invalid_free.cgns"}) {
    CAPTURE(name);
    const std::string path = kRegressions + name;
    const std::string e = ErrorOf([&] { (void)ReadCgns(path); });
    CAPTURE(e);
    // crashed in the child or refused by the library there, as the child's heap happens to lie
    CHECK(Has(e, path + ": "));
    CHECK((Has(e, "a damaged file: the CGNS library crashed") || Has(e, "not a CGNS file") ||
           Has(e, "not a readable CGNS file") || Has(e, "zone 'Zone1'")));
    CHECK(IsCgnsFile(path));  // by its first bytes and HDF5 root: the library's own test is what crashes
  }
}

}  // namespace
}  // namespace dtraj::test
