// `dtraj field info` and cases with a [field]: CFD files from the command line.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>

#include "support/cli.hpp"
#include "support/grids.hpp"
#include "support/loci_fixture.hpp"
#include "support/plot3d_fixture.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

namespace fs = std::filesystem;

const std::string kData = DTRAJ_TEST_DATA_DIR;
const std::string kSourceDir = DTRAJ_SOURCE_DIR;

bool Has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

// A case flying the default example's sphere through the given [field] table.
std::string FieldCase(const std::string& field_toml, const std::string& position) {
  const std::string ex = kSourceDir + "/examples/default/";
  return "name = \"field\"\n"
         "[debris]\nname = \"ball\"\naero = \"" + ex + "sphere.aero\"\nmass = 0.5\ninertia = [5e-4, 5e-4, 5e-4]\n"
         "[integrator]\nmethod = \"rk4_doubling\"\ndt = 1e-3\nsteps_per_cell = 2\n"
         "[end]\nt_max = 0.5\nground = false\n"
         "[initial]\nposition = " + position + "\nvelocity = [0, 0, 0]\n" + field_toml;
}

TEST_CASE("app field info: Plot3D grid and Q, detected layout, blocks, bounds and ranges") {
  TempDir tmp("dtraj-field-cli");
  const Result r = Dtraj(tmp, "field info " + Quote(kData + "/plot3d/vtkdata_multi-bin.xyz") + " " +
                                  Quote(kData + "/plot3d/vtkdata_multi-bin.q"));
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  REQUIRE(r.status == 0);
  CHECK(Has(r.out, "Fortran"));
  CHECK(Has(r.out, "8"));
  CHECK(Has(r.out, "12"));
  CHECK(Has(r.out, "-7.81575"));
  CHECK(Has(r.out, "14.3622"));
}

TEST_CASE("app field info: a Loci grid names its boundaries and counts its cells") {
  TempDir tmp("dtraj-field-cli");
  const Result r = Dtraj(tmp, "field info " + Quote(kData + "/loci/flowPsi_rotor67_rotor67.vog"));
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  REQUIRE(r.status == 0);
  CHECK(Has(r.out, "42625"));
  CHECK(Has(r.out, "38880"));
  CHECK(Has(r.out, "blade"));
  CHECK(Has(r.out, "shroud"));
}

TEST_CASE("app field info: a Loci output/ with grid_iblank reports its blanked nodes and cells") {
  TempDir tmp("dtraj-field-cli");
  const PolyMesh mesh = loci::HexBox(2, 1, 1);  // 12 nodes; cells [0, 0.5] and [0.5, 1] in x
  loci::WriteVog(tmp / "box.vog", mesh);
  loci::LociOutputOptions o;
  o.iblank.resize(mesh.num_nodes());
  for (std::size_t i = 0; i < mesh.num_nodes(); ++i)
    o.iblank[i] = static_cast<std::uint8_t>(mesh.p_W[i].x > 0.25 ? 2 : 0);  // blanks cell 1
  loci::WriteLociOutput(tmp / "output", "box", "7", loci::LinearGas(mesh), 1e5, 0.0, o);
  const Result r = Dtraj(tmp, "field info " + Quote(tmp / "box.vog") + " " + Quote(tmp / "output"));
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  REQUIRE(r.status == 0);
  CHECK(Has(r.out, "grid_iblank.7_box: 8 of 12 nodes >= 2, 1 of 2 cells blanked"));
}

TEST_CASE("app field info: the broken HDF5 grid and a truncated Plot3D file fail naming the file") {
  TempDir tmp("dtraj-field-cli");
  const std::string broken = kData + "/loci/quickTest_FVM_tests_wedges_broken.vog";
  Result r = Dtraj(tmp, "field info " + Quote(broken));
  CHECK(r.status == 1);
  CHECK(Has(r.err, "dtraj: error: " + broken));
  CHECK(Lines(r.err).size() == 1);

  const std::string full = ReadText(kData + "/plot3d/mayavi_tiny.xyz");
  const std::string cut = tmp.Write("cut.xyz", full.substr(0, full.size() - 7));
  r = Dtraj(tmp, "field info " + Quote(cut));
  CHECK(r.status == 1);
  CHECK(Has(r.err, "dtraj: error: " + cut));
}

TEST_CASE("app field info: a damaged .vog fails with exactly one line on stderr") {
  TempDir tmp("dtraj-field-cli");
  for (const loci::VogDamage d : loci::kVogDamages) {
    INFO(loci::Name(d));
    const std::string path = tmp / "damaged.vog";
    loci::WriteDamagedVog(path, loci::HexBox(2, 2, 1), d);
    const Result r = Dtraj(tmp, "field info " + Quote(path));
    INFO("stderr: " << r.err);
    CHECK(r.status == 1);
    CHECK(Lines(r.err).size() == 1);  // no "HDF5: infinite loop closing library" after it
    CHECK(r.err.rfind("dtraj: error: " + path + ": ", 0) == 0);
  }
}

// The sample grid with its Q file rewritten with 50 NaN densities and 20
// infinite energies at points of block 0 the grid does not blank; returns the Q path.
std::string NonFiniteQ(const TempDir& tmp) {
  const Plot3dGrid g = ReadPlot3dGrid(kData + "/plot3d/vtkdata_multi-bin.xyz");
  Plot3dSolution s = ReadPlot3dSolution(kData + "/plot3d/vtkdata_multi-bin.q", g);
  Plot3dQBlock& b = s.blocks[0];
  const std::size_t n = b.num_points();
  std::size_t nan = 0, inf = 0;
  for (std::size_t i = 0; i < n && inf < 20; ++i) {
    if (!g.blocks[0].iblank.empty() && g.blocks[0].iblank[i] == 0) continue;
    if (nan < 50) {
      b.q[i] = std::numeric_limits<double>::quiet_NaN();
      ++nan;
    } else {
      b.q[4 * n + i] = std::numeric_limits<double>::infinity();
      ++inf;
    }
  }
  P3dFormat f;
  f.encoding = g.layout.encoding;
  f.order = g.layout.byte_order;
  f.marker_bytes = g.layout.marker_bytes;
  f.multi = g.layout.multi;
  f.ndim = g.layout.ndim;
  f.real_bytes = s.layout.real_bytes;
  return tmp.Write("nonfinite.q", WriteP3dQ(s.blocks, f));
}

TEST_CASE("app field info and run: non-finite Q values are an error naming the file, block and count") {
  TempDir tmp("dtraj-field-cli");
  const std::string q = NonFiniteQ(tmp);
  const std::string expected = "dtraj: error: " + q + ": block 0: 70 non-finite values at points the grid does not "
                               "blank (q1: 50 NaN; q5: 20 infinite)";
  const Result info = Dtraj(tmp, "field info " + Quote(kData + "/plot3d/vtkdata_multi-bin.xyz") + " " + Quote(q));
  INFO("stderr: " << info.err);
  CHECK(info.status == 1);
  CHECK(Lines(info.err).size() == 1);
  CHECK(info.err.rfind(expected, 0) == 0);

  for (const std::string extra : {"", "allow_unnormalised = true\n"}) {
    const std::string field = "[field]\nformat = \"plot3d\"\ngrid = \"" + kData + "/plot3d/vtkdata_multi-bin.xyz\"\n"
                              "solutions = [\"" + q + "\"]\nlength_unit = 10.0\n"
                              "[field.reference]\npressure = 101325.0\ntemperature = 288.15\n" + extra;
    const std::string path = tmp.Write("case.toml", FieldCase(field, "[20.0, 40.0, 30.0]"));
    const Result r = Dtraj(tmp, "run " + Quote(path) + " --out " + Quote(tmp / "out"));
    INFO("stderr: " << r.err);
    CHECK(r.status == 1);
    CHECK(Lines(r.err).size() == 1);
    CHECK(Has(r.err, q + ": block 0: 70 non-finite values"));
    CHECK_FALSE(Has(r.err, "normalised"));  // the cause, not a symptom
    CHECK_FALSE(fs::exists(tmp / "out"));
  }
}

TEST_CASE("app run: a case flies through a Plot3D field read from the sample files") {
  TempDir tmp("dtraj-field-cli");
  const std::string field = "[field]\nformat = \"plot3d\"\ngrid = \"" + kData + "/plot3d/vtkdata_multi-bin.xyz\"\n"
                            "solutions = [\"" + kData + "/plot3d/vtkdata_multi-bin.q\"]\n"
                            "length_unit = 10.0\n"
                            "[field.reference]\npressure = 101325.0\ntemperature = 288.15\n";
  const std::string path = tmp.Write("case.toml", FieldCase(field, "[20.0, 40.0, 30.0]"));
  const Result r = Dtraj(tmp, "run " + Quote(path) + " --out " + Quote(tmp / "out"));
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  REQUIRE(r.status == 0);
  const std::vector<std::string> rows = Lines(ReadText(tmp / "out/summary.csv"));
  REQUIRE(rows.size() == 2);
  const std::vector<std::string> hist = Lines(ReadText(tmp / "out/trajectories/1.csv"));
  CHECK(hist.size() > 10);
}

TEST_CASE("app run: a case flies through a Loci field; missing reference state is a located error") {
  TempDir tmp("dtraj-field-cli");
  const PolyMesh mesh = MixedMesh(4, 10.0, false, 20.0);
  loci::WriteVog(tmp / "box.vog", mesh);
  loci::WriteLociOutput(tmp / "output", "box", "0", UniformGas(mesh.num_nodes(), 1.2, 101325, 294, 343.7, {30, 0, 0}),
                        101325, 0.0);
  const std::string field = "[field]\nformat = \"loci\"\ngrid = \"box.vog\"\noutput = \"output\"\n";
  const std::string path = tmp.Write("case.toml", FieldCase(field, "[5.0, 20.0, 30.0]"));
  Result r = Dtraj(tmp, "run " + Quote(path) + " --out " + Quote(tmp / "out"));
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  REQUIRE(r.status == 0);
  CHECK(fs::exists(tmp / "out/summary.csv"));

  const std::string bad = tmp.Write("bad.toml", FieldCase("[field]\nformat = \"plot3d\"\ngrid = \"box.vog\"\n"
                                                          "solutions = [\"box.vog\"]\n", "[5.0, 20.0, 30.0]"));
  r = Dtraj(tmp, "run " + Quote(bad));
  CHECK(r.status == 1);
  CHECK(Has(r.err, "bad.toml:"));
  CHECK(Has(r.err, "field.reference"));
}

}  // namespace
}  // namespace dtraj::test

namespace dtraj::test {
namespace {

TEST_CASE("app run: the bundled CFD example flies its releases through the Plot3D sample") {
  TempDir tmp("dtraj-field-cli");
  const Result r = Dtraj(tmp, "run " + Quote(kSourceDir + "/examples/cfd_plot3d/case.toml") + " --out " + Quote(tmp / "out"));
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  REQUIRE(r.status == 0);
  const std::vector<std::string> rows = Lines(ReadText(tmp / "out/summary.csv"));
  REQUIRE(rows.size() == 4);
  // the stream (about 3 x 340 m/s along +x) carries every ball far downstream
  auto fields = [](const std::string& line) {
    std::vector<std::string> f;
    std::istringstream in(line);
    for (std::string x; std::getline(in, x, ',');) f.push_back(x);
    return f;
  };
  const std::vector<std::string> header = fields(rows[0]);
  const auto x_col = static_cast<std::size_t>(std::find(header.begin(), header.end(), "x_m") - header.begin());
  REQUIRE(x_col < header.size());
  for (std::size_t k = 1; k < rows.size(); ++k) CHECK(std::stod(fields(rows[k])[x_col]) > 200.0);
}

}  // namespace
}  // namespace dtraj::test
