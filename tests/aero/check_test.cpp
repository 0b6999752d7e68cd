// Database checks (aero/check.hpp): clean tables pass, planted
// inconsistencies are found and located.
#include <doctest/doctest.h>

#include "aero/check.hpp"
#include "aero/newtonian.hpp"
#include "aero/symmetry.hpp"
#include "support/aero_meshes.hpp"
#include "support/errors.hpp"

namespace dtraj::test {
namespace {

AeroDatabase BoxDb() {
  const aero::NewtonianBody box = aero::MakeNewtonianBody(SymmetricBox(0.3, 0.2, 0.03), "box");
  aero::NewtonianOptions o;
  o.alpha_step_deg = o.beta_step_deg = 30;
  o.mach = {0.5, 2.0};
  return aero::MakeNewtonianDatabase(box, o);
}

// One node, every static coefficient a constant, and Clp = -1 (as examples/tumbling_brick/brick.aero).
AeroDatabase ConstantDb() {
  AeroDatabase db;
  db.alpha_rad = {0.0};
  db.beta_rad = {0.0};
  db.mach = {0.0};
  for (auto& c : db.statics) c.constant = true;
  db.damping[static_cast<std::size_t>(kClp)] = {true, true, -1.0, {}};
  return db;
}

aero::CheckResult Find(const std::vector<aero::CheckResult>& r, const std::string& prefix) {
  for (const aero::CheckResult& x : r) {
    if (x.name.rfind(prefix, 0) == 0) return x;
  }
  FAIL("no check named " << prefix);
  return r.front();
}

}  // namespace

TEST_CASE("aero check: a Newtonian box table passes every check") {
  aero::CheckOptions o;
  o.symmetry = aero::Symmetry::kOctant;
  const std::vector<aero::CheckResult> r = aero::CheckDatabase(BoxDb(), o);
  const std::string report = aero::FormatCheckReport("box.aero", r);
  INFO(report);
  CHECK_FALSE(aero::AnyFailed(r));
  CHECK(Has(report, "PASS symmetry consistency (octant)"));
  CHECK(Has(report, "OK: 0 checks failed"));
}

TEST_CASE("aero check: planted inconsistencies are found where they are") {
  aero::CheckOptions o;
  o.symmetry = aero::Symmetry::kOctant;
  AeroDatabase db = BoxDb();
  const std::size_t ia30 = 7, ib30 = 4;  // alpha = 30, beta = 30 deg (13 x 7 nodes)
  SUBCASE("a mirror image that disagrees") {
    db.statics[kCm].table[db.NodeIndex(ia30, ib30, 1)] += 0.01;
    const std::vector<aero::CheckResult> r = aero::CheckDatabase(db, o);
    const aero::CheckResult s = Find(r, "symmetry consistency");
    CHECK(s.status == aero::CheckStatus::kFail);
    REQUIRE_FALSE(s.where.empty());
    CHECK(Has(s.where[0], "alpha = 30, beta = 30 deg, Mach 2"));
    CHECK(aero::AnyFailed(r));
  }
  SUBCASE("alpha dependence at beta = 90") {
    db.statics[kCY].table[db.NodeIndex(3, 6, 0)] += 1e-3;
    const aero::CheckResult s = Find(aero::CheckDatabase(db, o), "alpha-independence");
    CHECK(s.status == aero::CheckStatus::kFail);
    CHECK(Has(s.where.at(0), "CY = "));
    CHECK(Has(s.where.at(0), "beta = 90 deg, Mach 0.5"));
  }
  SUBCASE("a jump across alpha = +-180 and a nonzero value on a mirror plane") {
    db.statics[kCZ].table[db.NodeIndex(12, ib30, 0)] += 0.05;  // alpha = 180
    const aero::CheckResult s = Find(aero::CheckDatabase(db, o), "continuity");
    CHECK(s.status == aero::CheckStatus::kFail);
    CHECK(Has(s.where.at(0), "CZ jumps from"));
    CHECK(s.count >= 2);  // the jump, and CZ != 0 on the xy plane at alpha = 180
    o.symmetry.reset();   // without a declared symmetry the wrap is still checked
    CHECK(Find(aero::CheckDatabase(db, o), "continuity").status == aero::CheckStatus::kFail);
    CHECK(Find(aero::CheckDatabase(db, o), "symmetry").status == aero::CheckStatus::kSkip);
  }
  SUBCASE("incomplete coverage and anti-damping") {
    db.damping[kCmq].table[0] = 0.5;
    AeroDatabase half = db;
    half.alpha_rad.pop_back();
    const std::vector<aero::CheckResult> r = aero::CheckDatabase(db, o);
    CHECK(Find(r, "damping signs").status == aero::CheckStatus::kWarn);
    // a table without alpha = 180 deg: rebuild with the grid of alpha in [-180, 150]
    AeroDatabase cut;
    cut = db;
    cut.alpha_rad.assign(db.alpha_rad.begin(), db.alpha_rad.end() - 1);
    for (auto& c : cut.statics) {
      std::vector<double> t;
      for (std::size_t n = 0; n < db.NumNodes(); ++n) {
        if (n % db.alpha_rad.size() != db.alpha_rad.size() - 1) t.push_back(c.table[n]);
      }
      c.table = t;
    }
    for (auto& c : cut.damping) c = CoefficientData{};
    const std::vector<aero::CheckResult> rc = aero::CheckDatabase(cut, o);
    CHECK(Find(rc, "range coverage").status == aero::CheckStatus::kFail);
    CHECK(Has(Find(rc, "range coverage").where.at(0), "alpha must span -180 .. 180 deg"));
  }
}

// A coefficient given as a constant is the same at every angle: a database of
// constants needs no angle range (examples/tumbling_brick/brick.aero), while
// one table coefficient over a short range still fails (issue 14 item 5).
TEST_CASE("aero check: constant coefficients need no range coverage; a short table does") {
  AeroDatabase db = ConstantDb();
  aero::CheckOptions o;
  const aero::CheckResult one = Find(aero::CheckDatabase(db, o), "range coverage");
  CHECK(one.status == aero::CheckStatus::kPass);
  CHECK(Has(one.detail, "every coefficient is a constant"));
  // constants over partial ordinates: still nothing to cover
  db.alpha_rad = {0.0, 0.5};
  db.beta_rad = {-0.1, 0.1};
  CHECK(Find(aero::CheckDatabase(db, o), "range coverage").status == aero::CheckStatus::kPass);
  CHECK_FALSE(aero::AnyFailed(aero::CheckDatabase(db, o)));
  // one table over those ordinates: alpha and beta must span the sphere
  db.statics[0].constant = false;
  db.statics[0].table.assign(db.NumNodes(), 0.1);
  const aero::CheckResult table = Find(aero::CheckDatabase(db, o), "range coverage");
  CHECK(table.status == aero::CheckStatus::kFail);
  REQUIRE(table.where.size() == 2);
  CHECK(Has(table.where[0], "alpha must span"));
  CHECK(Has(table.where[1], "beta must span"));
  // a table over a single beta ordinate does not vary with beta: only alpha is required
  db.beta_rad = {0.0};
  db.statics[0].table.assign(db.NumNodes(), 0.1);
  const aero::CheckResult flat = Find(aero::CheckDatabase(db, o), "range coverage");
  REQUIRE(flat.where.size() == 1);
  CHECK(Has(flat.where[0], "alpha must span"));
}

// Nor does a database of constants need a beta = +-90 deg node or an alpha = +-180 deg
// seam (examples/tumbling_brick/brick.aero printed two warnings that meant nothing); a
// table over the same ordinates still gets both warnings.
TEST_CASE("aero check: constant coefficients need no pole or seam node; a table without them is warned of") {
  const AeroDatabase db = ConstantDb();
  const aero::CheckOptions o;
  const std::vector<aero::CheckResult> r = aero::CheckDatabase(db, o);
  const aero::CheckResult pole = Find(r, "alpha-independence"), seam = Find(r, "continuity");
  CHECK(pole.status == aero::CheckStatus::kPass);
  CHECK(Has(pole.detail, "every coefficient is a constant"));
  CHECK(seam.status == aero::CheckStatus::kPass);
  CHECK(Has(seam.detail, "every coefficient is a constant"));
  CHECK(Has(aero::FormatCheckReport("brick.aero", r), "OK: 0 checks failed, 0 warnings"));
  // one coefficient a table (the damping counts too): both nodes are missing
  for (const bool damping : {false, true}) {
    CAPTURE(damping);
    AeroDatabase t = db;
    CoefficientData& x = damping ? t.damping[static_cast<std::size_t>(kClp)] : t.statics[kCZ];
    x.constant = false;
    x.table.assign(t.NumNodes(), x.value);
    const std::vector<aero::CheckResult> rt = aero::CheckDatabase(t, o);
    CHECK(Find(rt, "alpha-independence").status == aero::CheckStatus::kWarn);
    CHECK(Find(rt, "alpha-independence").detail == "no beta = +-90 deg node");
    CHECK(Find(rt, "continuity").status == aero::CheckStatus::kWarn);
    CHECK(Has(aero::FormatCheckReport("t.aero", rt), "2 warnings"));
  }
}

TEST_CASE("aero check: revolution tables are checked against their beta = 0 sweep") {
  aero::CoefficientRows rows;
  rows.source = "sweep.csv";
  for (double a = 0; a <= 180; a += 10) {
    aero::CoefficientRow r;
    r.alpha_deg = a;
    const double s = std::sin(a * kDegToRad), c = std::cos(a * kDegToRad);
    r.c[kCX] = -0.3 * c * std::fabs(c) - 0.1;
    r.c[kCZ] = a == 0 || a == 180 ? 0.0 : -1.2 * s * s;
    r.c[kCm] = a == 0 || a == 180 ? 0.0 : 0.1 * s * c;
    rows.rows.push_back(r);
  }
  aero::ExpandOptions e;
  e.symmetry = aero::Symmetry::kRevolution;
  e.alpha_step_deg = e.beta_step_deg = 10;
  e.ref_area_m2 = e.ref_length_m = 1.0;
  AeroDatabase db = aero::ExpandRevolution(rows, e);
  aero::CheckOptions o;
  o.symmetry = aero::Symmetry::kRevolution;
  const std::vector<aero::CheckResult> r = aero::CheckDatabase(db, o);
  INFO(aero::FormatCheckReport("cyl.aero", r));
  CHECK_FALSE(aero::AnyFailed(r));
  // alpha = 0, beta = 40 has alpha_t = 40: plant a wrong side force there
  db.statics[kCY].table[db.NodeIndex(18, 13, 0)] += 0.1;
  const aero::CheckResult s = Find(aero::CheckDatabase(db, o), "symmetry consistency");
  CHECK(s.status == aero::CheckStatus::kFail);
  CHECK(Has(s.where.at(0), "alpha = 0, beta = 40 deg"));
}

}  // namespace dtraj::test
