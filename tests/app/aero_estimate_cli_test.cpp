// `dtraj aero estimate` end to end: a cylinder history flown by the scalar
// driver and its database written to files, the comparison printed and
// written as CSV, and the located refusals of bad input.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "aero/cylinder_fixture.hpp"
#include "io/aero_db_io.hpp"
#include "io/output_writers.hpp"
#include "support/cli.hpp"
#include "support/errors.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

namespace cyl = cylinder;

std::string BodyArgs() {
  return " --mass " + FormatNumber(cyl::kMass) + " --inertia " + FormatNumber(cyl::kIxx) + "," +
         FormatNumber(cyl::kIyy) + "," + FormatNumber(cyl::kIyy) + " --cm-offset " + FormatNumber(cyl::kCmX) + ",0,0";
}

}  // namespace

TEST_CASE("app aero estimate: a cylinder history against its table, printed and as CSV") {
  TempDir tmp("dtraj-aero-estimate");
  const AeroDatabase db = cyl::Database();
  WriteAeroDatabaseFile(db, tmp / "cylinder.aero");
  const SimulationModel model = cyl::Model(db);
  const TrajectoryResult tr = cyl::Fly(model, cyl::Flights()[1]);
  WriteHistoryFile(tmp / "h.csv", model.env, tr.history);

  const Result r = Dtraj(tmp, "aero estimate " + Quote(tmp / "h.csv") + " --db " + Quote(tmp / "cylinder.aero") +
                                  BodyArgs() + " --out " + Quote(tmp / "est.csv"));
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK(Has(r.out, "CN_est    CN_tab"));
  CHECK(Has(r.out, "RMS"));
  CHECK(Has(r.out, "rows estimated: " + std::to_string(tr.history.size() - 4)));
  CHECK_FALSE(Has(r.out, "warning"));
  const std::vector<std::string> lines = Lines(ReadText(tmp / "est.csv"));
  REQUIRE(lines.size() == tr.history.size() - 4 + 1);
  const std::vector<std::string> head = Split(lines[0]);
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  };
  REQUIRE(col("dCN") < head.size());
  double worst = 0.0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = Split(lines[i]);
    for (const char* c : {"dCA", "dCN", "dCm"}) worst = std::max(worst, std::fabs(std::stod(f[col(c)])));
  }
  // the tolerance derivation is in tests/aero/estimate_test.cpp; this flight's is about 1e-3
  MESSAGE("aero estimate CLI: max |est - table| over CA, CN, Cm = " << worst);
  CHECK(worst < 1e-3);
}

TEST_CASE("app aero estimate: bad input is refused with the file and line") {
  TempDir tmp("dtraj-aero-estimate-bad");
  const AeroDatabase db = cyl::Database();
  WriteAeroDatabaseFile(db, tmp / "cylinder.aero");
  AeroDatabase brick = TumblingBodyAero();
  WriteAeroDatabaseFile(brick, tmp / "brick.aero");
  const SimulationModel model = cyl::Model(db);
  TrajectoryResult tr = cyl::Fly(model, cyl::Flights()[0]);
  tr.history.resize(30);
  WriteHistoryFile(tmp / "h.csv", model.env, tr.history);
  std::string text = ReadText(tmp / "h.csv");
  const std::string no_mach = tmp.Write("no_mach.csv", text.replace(text.find(",mach,"), 6, ",Mach_x,"));

  auto refused = [&](const std::string& args, const std::vector<std::string>& parts) {
    const Result r = Dtraj(tmp, "aero estimate " + args);
    INFO("args: " << args << "\nstdout: " << r.out << "\nstderr: " << r.err);
    CHECK(r.status == 1);
    CHECK(Has(r.err, "dtraj: error: "));
    for (const std::string& p : parts) CHECK(Has(r.err, p));
  };
  const std::string cyl_db = " --db " + Quote(tmp / "cylinder.aero");
  refused(Quote(no_mach) + cyl_db + BodyArgs(), {no_mach + ":1:", "missing column(s) mach"});
  refused(Quote(tmp / "h.csv") + " --db " + Quote(tmp / "brick.aero") + BodyArgs(),
          {"brick.aero", "not a body of revolution"});
  refused(Quote(tmp / "h.csv") + cyl_db + BodyArgs() + " --gravity 0,0", {"--gravity", "three numbers"});
  refused(Quote(tmp / "missing.csv") + cyl_db + BodyArgs(), {"missing.csv"});
  // the mass is required: a usage error
  const Result u = Dtraj(tmp, "aero estimate " + Quote(tmp / "h.csv") + cyl_db + " --inertia 1,1,1");
  CHECK(u.status == 2);
  CHECK(Has(u.err, "--mass"));
}

}  // namespace dtraj::test
