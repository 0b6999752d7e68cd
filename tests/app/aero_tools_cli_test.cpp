// `dtraj aero expand`, `aero newtonian` and `aero check` end to end, the
// located errors of every tool, and the bundled databases of examples/aero
// regenerated from the commands in their README.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "aero/angles.hpp"
#include "aero/newtonian.hpp"
#include "io/aero_db_io.hpp"
#include "io/output_writers.hpp"
#include "support/aero_meshes.hpp"
#include "support/cli.hpp"
#include "support/errors.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

namespace fs = std::filesystem;
const std::string kSource = DTRAJ_SOURCE_DIR;

std::string Obj(const TriangleMesh& m) {
  std::ostringstream os;
  os << "o " << m.name << "\n";
  os.precision(17);
  for (const Vec3d& v : m.vertices) os << "v " << v.x << " " << v.y << " " << v.z << "\n";
  for (const auto& t : m.triangles) os << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  return os.str();
}

// Octant loads of a Newtonian box as a CFD code in "cfd" axes (x aft, y right, z up)
// would report them: F = qbar S C, moments about a point 0.05 m aft of the centre.
std::string OctantLoadsCsv(const aero::NewtonianBody& box, double S, double L, double qbar) {
  std::ostringstream os;
  os.precision(17);
  os << "# octant CFD loads\nalpha,beta,mach,Fx,Fy,Fz,Mx,My,Mz\n";
  const Vec3d r_B{-0.05, 0, 0};  // the moment point, body axes
  for (double m : {0.5, 2.0}) {
    const double cp = aero::CpMaxModifiedNewtonian(m);
    for (double b = 0; b <= 90; b += 30) {
      for (double a = 0; a <= 90; a += 30) {
        const aero::UnitFlow u = aero::FlowDirection(a, b);
        const aero::NewtonianCoefficients c = aero::EvaluateNewtonian(box, {u.x, u.y, u.z}, cp, S, L, {0, 0, 0});
        const Vec3d F{qbar * S * c.c[0], qbar * S * c.c[1], qbar * S * c.c[2]};
        const Vec3d M0{qbar * S * L * c.c[3], qbar * S * L * c.c[4], qbar * S * L * c.c[5]};
        const Vec3d M = M0 - Cross(r_B, F);  // about r: M_r = M_0 - r x F
        // cfd axes: x and z flipped (a proper rotation, moments flip alike)
        os << a << "," << b << "," << m << "," << -F.x << "," << F.y << "," << -F.z << "," << -M.x << "," << M.y
           << "," << -M.z << "\n";
      }
    }
  }
  return os.str();
}

double MaxStaticDiff(const AeroDatabase& a, const AeroDatabase& b) {
  REQUIRE(a.NumNodes() == b.NumNodes());
  double worst = 0.0;
  for (std::size_t n = 0; n < a.NumNodes(); ++n) {
    for (std::size_t k = 0; k < 6; ++k) {
      worst = std::max(worst, std::fabs(AeroDatabase::At(a.statics[k], n) - AeroDatabase::At(b.statics[k], n)));
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("app aero expand: CFD loads of one octant in CFD axes give the direct Newtonian table") {
  TempDir tmp("dtraj-aero-expand");
  const aero::NewtonianBody box = aero::MakeNewtonianBody(SymmetricBox(0.3, 0.2, 0.03), "box");
  const double S = 0.06, L = 0.3, q = 2500.0;
  const std::string csv = tmp.Write("box_octant.csv", OctantLoadsCsv(box, S, L, q));
  const Result r = Dtraj(tmp, "aero expand " + Quote(csv) + " --symmetry octant --ref-area 0.06 --ref-length 0.3 --qbar 2500 "
                              "--axes cfd --moment-ref 0.05,0,0 -o " + Quote(tmp / "box.aero"));
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const AeroDatabase db = ReadAeroDatabase(tmp / "box.aero");
  aero::NewtonianOptions n;
  n.alpha_step_deg = n.beta_step_deg = 30;
  n.mach = {0.5, 2.0};
  n.ref_area_m2 = S;
  n.ref_length_m = L;
  const double err = MaxStaticDiff(db, aero::MakeNewtonianDatabase(box, n));
  MESSAGE("expand from CFD-axis loads: max |expanded - direct| = " << err);
  // loads -> coefficients and the moment transfer round by a few ulps of O(1) values
  CHECK(err < 1e-12);
  CHECK(Has(db.provenance, "octant symmetry"));
  CHECK(Dtraj(tmp, "aero check " + Quote(tmp / "box.aero") + " --symmetry octant").status == 0);

  // the same from a config file
  tmp.Write("cfd.toml", "symmetry = \"octant\"\nref_area = 0.06\nref_length = 0.3\nqbar = 2500\naxes = \"cfd\"\nmoment_ref = [0.05, 0, 0]\n");
  const Result c = Dtraj(tmp, "aero expand " + Quote(csv) + " --config " + Quote(tmp / "cfd.toml") + " -o " + Quote(tmp / "c.aero"));
  INFO(c.err);
  REQUIRE(c.status == 0);
  CHECK(MaxStaticDiff(ReadAeroDatabase(tmp / "c.aero"), db) == 0.0);
}

TEST_CASE("app aero newtonian and check: a mesh to a flagged-approximate table that passes the checks") {
  TempDir tmp("dtraj-aero-newt");
  const std::string obj = tmp.Write("cube.obj", Obj(SymmetricBox(0.1, 0.1, 0.1, "cube")));
  const Result r = Dtraj(tmp, "aero newtonian " + Quote(obj) + " --alpha-step 30 --beta-step 30 --mach 0.5,2 -o " + Quote(tmp / "c.aero"));
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const AeroDatabase db = ReadAeroDatabase(tmp / "c.aero");
  CHECK(db.approximate);
  CHECK(db.shape == "cube");
  CHECK(db.ref_area_m2 == doctest::Approx(0.015));  // surface area / 4 by default
  CHECK(Has(ReadText(tmp / "c.aero"), "\napproximate\n"));
  const Result ok = Dtraj(tmp, "aero check " + Quote(tmp / "c.aero") + " --symmetry octant");
  CHECK(ok.status == 0);
  CHECK(Has(ok.out, "PASS symmetry consistency (octant)"));
  // a planted inconsistency: exit status 1 and the node named
  std::string text = ReadText(tmp / "c.aero");
  const std::size_t at = text.find("CY table");
  REQUIRE(at != std::string::npos);
  const std::size_t block = text.find("# beta = 0 deg, Mach = 0.5", at);
  REQUIRE(block != std::string::npos);
  // replace the first value of that block (alpha = -180 deg) by 0.25
  const std::size_t line = text.find('\n', block) + 1;
  const std::size_t first = text.find_first_not_of(' ', line);
  text.replace(first, text.find_first_of(" \n", first) - first, "0.25");
  tmp.Write("bad.aero", text);
  const Result bad = Dtraj(tmp, "aero check " + Quote(tmp / "bad.aero") + " --symmetry octant");
  INFO(bad.out << bad.err);
  CHECK(bad.status == 1);
  CHECK(Has(bad.out, "FAIL"));
  CHECK(Has(bad.out, "alpha = -180, beta = 0 deg, Mach 0.5"));
}

TEST_CASE("app aero tools: malformed input is refused with file, line and what was expected") {
  TempDir tmp("dtraj-aero-bad");
  auto run = [&](const std::string& args) { return Dtraj(tmp, args); };
  auto refused = [&](const Result& r, const std::string& part) {
    INFO("stdout: " << r.out << "\nstderr: " << r.err);
    CHECK(r.status == 1);
    CHECK(Has(r.err, "dtraj: error: "));
    CHECK(Has(r.err, part));
  };
  const std::string out = " -o " + Quote(tmp / "x.aero");
  SUBCASE("expand") {
    const std::string csv = tmp.Write("runs.csv", "alpha,beta,mach,CX,CY,CZ,Cl,Cm,Cn\n0,0,1,-1,0,0,0,0,0\n10,0,1,-1,0.5,0,0,0,0\n");
    refused(run("aero expand " + Quote(csv) + " --ref-area 1 --ref-length 1" + out), "give --symmetry octant|revolution");
    refused(run("aero expand " + Quote(csv) + " --symmetry mirror --ref-area 1 --ref-length 1" + out), "expected octant or revolution");
    refused(run("aero expand " + Quote(csv) + " --symmetry octant" + out), "--ref-area S > 0");
    refused(run("aero expand " + Quote(csv) + " --symmetry octant --ref-area 1 --ref-length 1 --axes up" + out), "axes: expected body, cfd");
    refused(run("aero expand " + Quote(csv) + " --symmetry octant --ref-area 1 --ref-length 1 --moment-ref 1,2" + out), "--moment-ref: expected three numbers");
    refused(run("aero expand " + Quote(csv) + " --symmetry octant --ref-area 1 --ref-length 1" + out), "runs.csv:3: CY = 0.5 at alpha = 10, beta = 0 deg, Mach 1");
    const std::string short_row = tmp.Write("short.csv", "alpha,beta,mach,CX,CY,CZ,Cl,Cm,Cn\n0,0,1,-1,0,0,0,0\n");
    refused(run("aero expand " + Quote(short_row) + " --symmetry octant --ref-area 1 --ref-length 1" + out), "short.csv:2:");
    const std::string cfg = tmp.Write("c.toml", "symmetry = \"octant\"\nref_area = \"big\"\n");
    refused(run("aero expand " + Quote(csv) + " --config " + Quote(cfg) + out), "c.toml:2: ref_area: expected a number");
    const std::string cfg2 = tmp.Write("d.toml", "symetry = \"octant\"\n");
    refused(run("aero expand " + Quote(csv) + " --config " + Quote(cfg2) + out), "d.toml:1: unknown key 'symetry'");
    refused(run("aero expand " + Quote(tmp / "none.csv") + " --symmetry octant --ref-area 1 --ref-length 1" + out), "none.csv");
  }
  SUBCASE("newtonian") {
    TriangleMesh open = SymmetricBox(1, 1, 1);
    open.triangles.pop_back();
    const std::string o = tmp.Write("open.obj", Obj(open));
    refused(run("aero newtonian " + Quote(o) + " --mach 1" + out), "open.obj: the mesh must be closed");
    const std::string cube = tmp.Write("cube.obj", Obj(SymmetricBox(1, 1, 1)));
    refused(run("aero newtonian " + Quote(cube) + " --mach 2,1" + out), "strictly increasing");
    refused(run("aero newtonian " + Quote(cube) + " --mach 1 --alpha-step 7" + out), "must divide 90 deg");
    refused(run("aero newtonian " + Quote(cube) + " --mach 1 --ref-point 1,x,0" + out), "--ref-point: expected three numbers");
    const std::string broken = tmp.Write("broken.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n");
    refused(run("aero newtonian " + Quote(broken) + " --mach 1" + out), "broken.obj:3:");
    refused(run("aero newtonian " + Quote(tmp / "mesh.ply") + " --mach 1" + out), "mesh.ply");
    CHECK(run("aero newtonian " + Quote(cube) + out).status == 2);  // --mach is required
  }
  SUBCASE("check") {
    const std::string bad = tmp.Write("bad.aero", "dtraj-aero 1\nshape x\nbogus 1\n");
    refused(run("aero check " + Quote(bad)), "bad.aero:3:");
    const std::string good = tmp.Write("s.aero", ReadText(kSource + "/examples/aero/sphere.aero"));
    refused(run("aero check " + Quote(good) + " --symmetry spherical"), "expected octant or revolution");
  }
  CHECK_FALSE(fs::exists(tmp / "x.aero"));
}

TEST_CASE("app aero tools: the bundled databases regenerate from the commands in their README") {
  const std::string dir = kSource + "/examples/aero";
  std::vector<std::string> commands;
  for (const std::string& line : Lines(ReadText(dir + "/README.md"))) {
    if (line.rfind("dtraj aero ", 0) == 0) commands.push_back(line.substr(6));
  }
  REQUIRE(commands.size() == 5);
  TempDir tmp("dtraj-aero-bundle");
  for (const std::string& c : commands) {
    // the output name follows -o or --out; write it to the temp folder instead
    std::istringstream in(c);
    std::vector<std::string> words;
    for (std::string w; in >> w;) words.push_back(w);
    std::string args, name;
    for (std::size_t i = 0; i < words.size(); ++i) {
      if ((words[i] == "-o" || words[i] == "--out") && i + 1 < words.size()) {
        name = words[++i];
        args += " --out " + Quote(tmp / name);
      } else {
        args += " " + words[i];
      }
    }
    REQUIRE_FALSE(name.empty());
    const std::string cmd = "cd " + Quote(dir) + " && " + Quote(kCli) + args + " >/dev/null 2>" + Quote(tmp / "err.txt");
    INFO(c << "\n" << ReadText(tmp / "err.txt"));
    REQUIRE(std::system(cmd.c_str()) == 0);
    const AeroDatabase made = ReadAeroDatabase(tmp / name);
    const AeroDatabase bundled = ReadAeroDatabase(dir + "/" + name);
    CHECK(made.shape == bundled.shape);
    CHECK(made.provenance == bundled.provenance);
    CHECK(made.approximate == bundled.approximate);
    CHECK(made.alpha_rad == bundled.alpha_rad);
    CHECK(made.beta_rad == bundled.beta_rad);
    CHECK(made.mach == bundled.mach);
    // the same binary gives the same bits; another libm may differ by ulps
    const double err = MaxStaticDiff(made, bundled);
    CHECK(err < 1e-13);
    // every bundled table passes the checks (all five shapes have three mirror planes)
    CHECK(Dtraj(tmp, "aero check " + Quote(dir + "/" + name) + " --symmetry octant").status == 0);
  }
}

// Every database the project ships passes its own check, without a warning
// (issue 14 item 5: the constant tumbling brick failed "range coverage", then
// was warned of a missing beta = +-90 deg node and alpha = +-180 deg seam).
TEST_CASE("app aero check: every bundled .aero under examples/ passes") {
  const TempDir tmp("dtraj-check-bundled");
  int checked = 0;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(kSource + "/examples")) {
    if (!e.is_regular_file() || e.path().extension() != ".aero") continue;
    const Result r = Dtraj(tmp, "aero check " + Quote(e.path().string()));
    INFO(e.path().string() << "\n" << r.out << r.err);
    CHECK(r.status == 0);
    CHECK(Has(r.out, "OK: 0 checks failed, 0 warnings"));
    ++checked;
  }
  CHECK(checked >= 10);
}

}  // namespace dtraj::test
