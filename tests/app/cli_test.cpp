// The `dtraj` program end to end (app/): runs the default example, checks
// the files it writes against the documented columns, and checks that bad
// input ends with one line on stderr, exit status 1 and no files written.
#include <doctest/doctest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/aero_db_io.hpp"
#include "io/ensemble_writers.hpp"
#include "io/output_writers.hpp"
#include "kernel/aero_sphere.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

namespace fs = std::filesystem;

const std::string kSourceDir = DTRAJ_SOURCE_DIR;


}  // namespace

TEST_CASE("app cli: run the default example") {
  TempDir tmp("dtraj-cli");
  const std::string out = tmp / "result";
  const Result r = Dtraj(tmp, "run " + Quote(kSourceDir + "/examples/default/case.toml") + " --out " + Quote(out));
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("5 trajectories") != std::string::npos);
  CHECK(r.out.find("summary.csv") != std::string::npos);

  // summary: header + one row per release, in release order; without [monte_carlo] no
  // drawn-parameter columns, and the first columns are those of the release-list summary
  const std::vector<std::string> summary = Lines(ReadText(out + "/summary.csv"));
  REQUIRE(summary.size() == 6);
  const std::vector<std::string> columns = EnsembleSummaryColumns({});
  CHECK(summary[0] == Join(columns));
  CHECK(summary[0].rfind("id,debris,end_reason,t_end_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,steps,rejected,evals,", 0) == 0);
  CHECK(summary[0] ==
        "id,debris,end_reason,t_end_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,steps,rejected,evals,out_of_table_steps,"
        "rate_clamp_steps,atmosphere_clamp_steps,min_step_steps,sample,release,psi_deg,theta_deg,phi_deg,p_degps,"
        "q_degps,r_degps,max_cross_range_m");
  CHECK(fs::exists(out + "/summary.h5"));
  const std::vector<std::string> ids = {"drop_top", "toss_downwind", "fling_side", "tumble_low", "steel_ball"};
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::vector<std::string> f = Split(summary[i + 1]);
    REQUIRE(f.size() == columns.size());
    CHECK(f[0] == ids[i]);
    CHECK(f[1] == "sphere10cm");
    CHECK(f[2] == "ground");  // every release of the example lands
    CHECK(std::stod(f[6]) == doctest::Approx(0.0).epsilon(1e-6));
    CHECK(f[17] == std::to_string(i));  // sample
    CHECK(f[18] == ids[i]);             // release
  }

  // one history per release, with the documented header
  const std::string header =
      "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,q0,q1,q2,q3,psi_deg,theta_deg,phi_deg,p_degps,q_degps,r_degps,"
      "alpha_deg,beta_deg,mach,qbar_Pa,Fx_N,Fy_N,Fz_N,Mx_Nm,My_Nm,Mz_Nm,altitude_m,wall_distance_m";
  CHECK(Join(HistoryColumns()) == header);
  for (const std::string& id : ids) {
    const std::vector<std::string> h = Lines(ReadText(out + "/trajectories/" + id + ".csv"));
    REQUIRE(h.size() >= 3);
    CHECK(h[0] == header);
    CHECK(Split(h[1]).size() == HistoryColumns().size());
    CHECK(Split(h.back()).size() == HistoryColumns().size());
  }
  // the first row of toss_downwind is its release state, Euler angles in degrees
  const std::vector<std::string> first = Split(Lines(ReadText(out + "/trajectories/toss_downwind.csv"))[1]);
  CHECK(std::stod(first[0]) == 0.0);
  CHECK(std::stod(first[1]) == 0.5);
  CHECK(std::stod(first[3]) == 60.0);
  CHECK(std::stod(first[11]) == doctest::Approx(30.0).epsilon(1e-12));  // psi
  CHECK(std::stod(first[12]) == doctest::Approx(10.0).epsilon(1e-12));  // theta
  CHECK(std::stod(first[15]) == doctest::Approx(90.0).epsilon(1e-12));  // q in deg/s

  // no temporary files are left behind
  for (const auto& e : fs::recursive_directory_iterator(out)) CHECK(e.path().extension() != ".tmp");
}

TEST_CASE("app cli: a bad case ends with one line, exit status 1 and nothing written") {
  TempDir tmp("dtraj-cli");
  tmp.Write("block.aero", ReadText(kSourceDir + "/examples/tumbling_brick/brick.aero"));
  const std::string case_path = tmp.Write("bad.toml",
                                          "[debris]\naero = \"block.aero\"\nmass = 1\ninertia = [1, 1, 1]\n"
                                          "[initial]\nposition = [0, 0, 10]\n[integrator]\ndt = -1\n");
  const std::string out = tmp / "never";
  const Result r = Dtraj(tmp, "run " + Quote(case_path) + " --out " + Quote(out));
  CHECK(r.status == 1);
  CHECK(r.out.empty());
  const std::vector<std::string> lines = Lines(r.err);
  REQUIRE(lines.size() == 1);
  CHECK(lines[0] == "dtraj: error: " + case_path + ":8: integrator.dt: expected a number > 0, got -1");
  CHECK_FALSE(fs::exists(out));

  // and without --out, the default output folder is not created either
  const Result r2 = Dtraj(tmp, "run " + Quote(case_path));
  CHECK(r2.status == 1);
  CHECK_FALSE(fs::exists(tmp.path() / "out"));

  // a case file that does not exist
  const Result r3 = Dtraj(tmp, "run " + Quote(tmp / "nothere.toml"));
  CHECK(r3.status == 1);
  CHECK(r3.err == "dtraj: error: " + (tmp / "nothere.toml") + ": case file not found\n");
}

TEST_CASE("app cli: the run says how many samples left their aero table's range") {
  TempDir tmp("dtraj-cli");
  // a sphere table up to Mach 0.05 (17 m/s): a 100 m drop leaves it, a 1 m drop does not
  REQUIRE(Dtraj(tmp, "aero sphere --diameter 0.1 --alpha-step 90 --beta-step 90 --out " +
                         Quote(tmp / "slow.aero") + " --cd-table " + Quote(tmp.Write("cd.csv", "mach,cd\n0,0.47\n0.05,0.47\n")))
              .status == 0);
  const std::string body = "[debris]\naero = \"slow.aero\"\nmass = 0.5\ninertia = [5e-4, 5e-4, 5e-4]\n"
                           "[environment]\natmosphere = \"us76\"\n[end]\nground = true\n";
  const Result high = Dtraj(tmp, "run " + Quote(tmp.Write("high.toml", body + "[initial]\nposition = [0, 0, 100]\n")) +
                                     " --out " + Quote(tmp / "high"));
  REQUIRE_MESSAGE(high.status == 0, high.err);
  CHECK(high.out.find("out of table: 1 sample left the aero table's range") != std::string::npos);
  const Result low = Dtraj(tmp, "run " + Quote(tmp.Write("low.toml", body + "[initial]\nposition = [0, 0, 1]\n")) +
                                    " --out " + Quote(tmp / "low"));
  REQUIRE_MESSAGE(low.status == 0, low.err);
  CHECK(low.out.find("out of table") == std::string::npos);
}

TEST_CASE("app cli: aero sphere then aero info") {
  TempDir tmp("dtraj-cli");
  const std::string db_path = tmp / "ball.aero";
  const Result made = Dtraj(tmp, "aero sphere --cd 0.47 --diameter 0.2 --alpha-step 30 --beta-step 45 --provenance " +
                                     Quote("cli test ball") + " --out " + Quote(db_path));
  INFO(made.err);
  REQUIRE(made.status == 0);
  const AeroDatabase db = ReadAeroDatabase(db_path);
  const AeroDatabase want = MakeSphereDatabase({0.0}, {0.47}, kPi * 0.01, 0.2, 30, 45, "cli test ball");
  CHECK(db.shape == want.shape);
  CHECK(db.provenance == "cli test ball");
  CHECK(db.ref_area_m2 == want.ref_area_m2);
  CHECK(db.ref_length_m == 0.2);
  CHECK(db.alpha_rad == want.alpha_rad);
  CHECK(db.beta_rad == want.beta_rad);
  for (int c = 0; c < kNumStaticCoefs; ++c) {
    const CoefficientData& a = db.statics[static_cast<std::size_t>(c)];
    const CoefficientData& b = want.statics[static_cast<std::size_t>(c)];
    CHECK(a.constant == b.constant);
    CHECK(a.value == b.value);
    CHECK(a.table == b.table);
  }

  const Result info = Dtraj(tmp, "aero info " + Quote(db_path));
  CHECK(info.status == 0);
  CHECK(info.out == DescribeAeroDatabase(db));
  CHECK(info.out.find("cli test ball") != std::string::npos);

  // a drag curve from a CSV file
  tmp.Write("cd.csv", "mach,cd\n0,0.4\n1,0.9\n2,1.0\n");
  const Result table = Dtraj(tmp, "aero sphere --cd-table " + Quote(tmp / "cd.csv") +
                                      " --area 0.01 --length 0.1 --out " + Quote(tmp / "t.aero"));
  REQUIRE(table.status == 0);
  CHECK(ReadAeroDatabase(tmp / "t.aero").mach == std::vector<double>{0, 1, 2});
}

TEST_CASE("app cli: bad aero input and usage errors") {
  TempDir tmp("dtraj-cli");
  SUBCASE("a CD table with a bad row names the file and line") {
    const std::string csv = tmp.Write("cd.csv", "mach,cd\n0,0.4\n0.5,-1\n");
    const Result r = Dtraj(tmp, "aero sphere --cd-table " + Quote(csv) + " --diameter 0.1 --out " + Quote(tmp / "x.aero"));
    CHECK(r.status == 1);
    CHECK(r.err == "dtraj: error: " + csv + ":3: cd: expected a number >= 0, got -1\n");
    CHECK_FALSE(fs::exists(tmp / "x.aero"));
  }
  SUBCASE("aero info of a broken file") {
    const std::string bad = tmp.Write("bad.aero", "dtraj-aero 1\nshape x\nbogus 1\n");
    const Result r = Dtraj(tmp, "aero info " + Quote(bad));
    CHECK(r.status == 1);
    CHECK(r.err.rfind("dtraj: error: " + bad + ":3: ", 0) == 0);
    CHECK(Lines(r.err).size() == 1);
  }
  SUBCASE("usage errors exit with status 2") {
    CHECK(Dtraj(tmp, "").status == 2);
    CHECK(Dtraj(tmp, "fly case.toml").status == 2);
    CHECK(Dtraj(tmp, "run").status == 2);
    CHECK(Dtraj(tmp, "aero sphere --out " + Quote(tmp / "y.aero")).status == 2);  // no --cd
    CHECK(Dtraj(tmp, "aero sphere --cd 0.5 --out " + Quote(tmp / "y.aero")).status == 2);  // no size
    CHECK(Dtraj(tmp, "aero sphere --cd 0.5 --diameter 1 --area 1 --length 1 --out " + Quote(tmp / "y.aero")).status == 2);
    CHECK_FALSE(fs::exists(tmp / "y.aero"));
  }
  SUBCASE("--version") {
    const Result r = Dtraj(tmp, "--version");
    CHECK(r.status == 0);
    CHECK(r.out.rfind("dtraj ", 0) == 0);
    // the SIMD target chosen for this CPU, those it runs and those compiled in
    CHECK(r.out.find("\nSIMD: ") != std::string::npos);
    CHECK(r.out.find("lanes (this CPU runs ") != std::string::npos);
    CHECK(r.out.find("SCALAR") != std::string::npos);
  }
  SUBCASE("--simd with a target not compiled in") {
    const Result r = Dtraj(tmp, "--simd NEON --version");
    CHECK(r.status == 0);  // --version answers first
    const Result bad = Dtraj(tmp, "--simd NEON aero info " + Quote(kSourceDir + "/examples/default/sphere.aero"));
    CHECK(bad.status == 1);
    CHECK(bad.err.find("unknown SIMD target 'NEON'") != std::string::npos);
  }
}

TEST_CASE("app cli: --simd (and DTRAJ_SIMD) fly the batch paths on another target, to the same bits") {
  TempDir tmp("dtraj-cli-simd");
  const std::string case_path = tmp.Write("drop.toml", QuarterDropCase("samples = 300"));
  const Result best = Dtraj(tmp, "run " + Quote(case_path) + " --out " + Quote(tmp / "best"));
  REQUIRE(best.status == 0);
  const Result scalar = Dtraj(tmp, "--simd SCALAR run " + Quote(case_path) + " --out " + Quote(tmp / "scalar"));
  REQUIRE(scalar.status == 0);
  const Result env = Dtraj(tmp, "run " + Quote(case_path) + " --out " + Quote(tmp / "env"), "DTRAJ_SIMD=SCALAR ");
  REQUIRE(env.status == 0);
  const std::string a = ReadText(tmp / "best/summary.csv");
  CHECK(a == ReadText(tmp / "scalar/summary.csv"));
  CHECK(a == ReadText(tmp / "env/summary.csv"));
  // the manifest says which target flew the run
  CHECK(ReadText(tmp / "scalar/manifest.json").find("\"SCALAR, 1 lanes\"") != std::string::npos);
  CHECK(ReadText(tmp / "env/manifest.json").find("\"SCALAR, 1 lanes\"") != std::string::npos);
}

TEST_CASE("app cli: control bytes of a bad CSV field are shown escaped, in a short quote") {
  TempDir tmp("dtraj-cli");
  const std::string csv = tmp.Write("cd.csv", "mach,cd\n0.5,0.4\x01\x1b[31m" + std::string(200, 'z') + "\n");
  const Result r = Dtraj(tmp, "aero sphere --cd-table " + Quote(csv) + " --diameter 0.1 --out " + Quote(tmp / "s.aero"));
  CHECK(r.status == 1);
  CHECK(r.err == "dtraj: error: " + csv + ":2: column 'cd': expected a finite number, got '0.4\\x01\\x1b[31m" +
                     std::string(31, 'z') + "'...\n");
  CHECK_FALSE(fs::exists(tmp / "s.aero"));
}

}  // namespace dtraj::test

namespace dtraj::test {

TEST_CASE("app run: [output] history_dt rows at fixed times and history_coefficients columns (check case 03)") {
  TempDir tmp("dtraj-cli-coef");
  const std::string dir = kSourceDir + "/examples/checkcases/";
  std::string toml = ReadText(dir + "03_tumbling_brick_damping.toml");
  const std::string every = "history_every = 10";
  REQUIRE(toml.find(every) != std::string::npos);
  toml.replace(toml.find(every), every.size(), "history_dt = 0.25\nhistory_coefficients = true");
  fs::copy_file(dir + "brick_damping.aero", tmp / "brick_damping.aero");
  std::ofstream(tmp / "case.toml") << toml;
  const Result r = Dtraj(tmp, "run " + Quote(tmp / "case.toml") + " --out " + Quote(tmp / "out"));
  INFO("stderr: " << r.err);
  REQUIRE(r.status == 0);
  const std::vector<std::string> h = Lines(ReadText(tmp / "out/trajectories/brick.csv"));
  const std::vector<std::string> cols = Split(h[0]);
  const std::vector<std::string> tail(cols.end() - 9, cols.end());
  CHECK(Join(tail) == "CX,CY,CZ,Cl,Cm,Cn,CD,CYw,CL");
  auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin());
  };
  // a row every 0.25 s exactly, the last at t_max = 30 s
  REQUIRE(h.size() == 1 + 121);
  for (std::size_t i = 1; i < h.size(); ++i) CHECK(std::stod(Split(h[i])[0]) == 0.25 * double(i - 1));
  // no statics; the damping coefficients as applied, Cl = Clp p b / 2V with p relative to the
  // air (the Earth's rate is ~4e-4 of the brick's), b = 0.33333 ft; V = tas
  for (std::size_t i = 2; i < h.size(); ++i) {
    const std::vector<std::string> f = Split(h[i]);
    CHECK(std::stod(f[col("CX")]) == 0.0);
    const double V = std::stod(f[col("tas_ftps")]), p = std::stod(f[col("p_degps")]) * kDegToRad;
    const double q = std::stod(f[col("q_degps")]) * kDegToRad;
    CHECK(std::stod(f[col("Cl")]) == doctest::Approx(-p * 0.33333 / (2 * V)).epsilon(2e-3));
    CHECK(std::stod(f[col("Cm")]) == doctest::Approx(-q * 0.66667 / (2 * V)).epsilon(2e-3));
    CHECK(std::stod(f[col("CD")]) == 0.0);
  }
  // at release the body is at rest: no loads, no coefficients
  CHECK(Split(h[1])[col("Cl")] == "nan");
}

}  // namespace dtraj::test
