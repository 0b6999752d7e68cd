// Symmetry expansion (aero/symmetry.hpp): octant data of a Newtonian box and
// an alpha sweep of an analytic Newtonian cylinder, expanded to the full
// sphere, against direct evaluation at every node of every octant.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "aero/angles.hpp"
#include "aero/newtonian.hpp"
#include "aero/symmetry.hpp"
#include "support/aero_meshes.hpp"
#include "support/errors.hpp"

namespace dtraj::test {
namespace {

// Exact up to the order of summation: mirrored panels are summed in another order,
// so expanded and direct values differ by a few ulps of the largest panel term.
constexpr double kExpansionTol = 1e-12;

aero::CoefficientRows OctantRows(const aero::NewtonianBody& body, double step, const std::vector<double>& mach,
                                 double S, double L) {
  aero::CoefficientRows rows;
  rows.source = "octant.csv";
  rows.damping_present.fill(true);
  int line = 2;
  for (double m : mach) {
    const double cp = aero::CpMaxModifiedNewtonian(m);
    for (double b = 0; b <= 90; b += step) {
      for (double a = 0; a <= 90; a += step) {
        const aero::UnitFlow u = aero::FlowDirection(a, b);
        const aero::NewtonianCoefficients c = aero::EvaluateNewtonian(body, {u.x, u.y, u.z}, 1.0, S, L, {0, 0, 0});
        aero::CoefficientRow r;
        r.alpha_deg = a;
        r.beta_deg = b;
        r.mach = m;
        r.line = line++;
        for (std::size_t k = 0; k < 6; ++k) r.c[k] = cp * c.c[k] + 0.0;
        for (std::size_t k = 0; k < 5; ++k) r.d[k] = cp * c.d[k] + 0.0;
        rows.rows.push_back(r);
      }
    }
  }
  return rows;
}

double MaxDiff(const AeroDatabase& a, const AeroDatabase& b, bool damping) {
  REQUIRE(a.alpha_rad == b.alpha_rad);
  REQUIRE(a.beta_rad == b.beta_rad);
  REQUIRE(a.mach == b.mach);
  double worst = 0.0;
  for (std::size_t n = 0; n < a.NumNodes(); ++n) {
    for (std::size_t k = 0; k < 6; ++k) {
      worst = std::max(worst, std::fabs(AeroDatabase::At(a.statics[k], n) - AeroDatabase::At(b.statics[k], n)));
    }
    if (damping) {
      for (std::size_t k = 0; k < 5; ++k) {
        worst = std::max(worst, std::fabs(AeroDatabase::At(a.damping[k], n) - AeroDatabase::At(b.damping[k], n)));
      }
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("aero expand: octant data of a Newtonian box reproduce direct evaluation in every octant") {
  // 2 x 1 x 0.3 box (docs/physics.md §10.1), mirror-symmetric triangulation
  const aero::NewtonianBody box = aero::MakeNewtonianBody(SymmetricBox(2.0, 1.0, 0.3), "box");
  const double S = 2.0, L = 2.0;
  const std::vector<double> mach = {0.5, 2.0};
  aero::ExpandOptions o;
  o.symmetry = aero::Symmetry::kOctant;
  o.ref_area_m2 = S;
  o.ref_length_m = L;
  o.tolerance = 1e-12;
  for (double step : {15.0, 10.0}) {
    const AeroDatabase expanded = aero::ExpandOctant(OctantRows(box, step, mach, S, L), o);
    aero::NewtonianOptions n;
    n.alpha_step_deg = n.beta_step_deg = step;
    n.mach = mach;
    n.ref_area_m2 = S;
    n.ref_length_m = L;
    const AeroDatabase direct = aero::MakeNewtonianDatabase(box, n);
    const double err = MaxDiff(expanded, direct, true);
    MESSAGE("box octant expansion, step " << step << " deg: max |expanded - direct| = " << err
                                          << " over statics and damping, " << direct.NumNodes() << " nodes");
    CHECK(err < kExpansionTol);
  }
}

TEST_CASE("aero expand: an alpha sweep of an analytic Newtonian cylinder reproduces direct evaluation") {
  // the sweep is given at exactly the alpha_t of every output node, so no interpolation
  // enters: what is left is the (alpha_t, phi_a) algebra of docs/physics.md §10.2, exact to round-off
  const double r = 0.05, l = 0.3, x_ref = -0.04, S = 2 * r * l, L = l, step = 15.0;
  const std::vector<double> mach = {0.8, 3.0};
  std::set<double> alpha_t;
  for (double a : aero::NodesDeg(step, 2, "a")) {
    for (double b : aero::NodesDeg(step, 1, "b")) alpha_t.insert(aero::TotalAngleOfAttackDeg(a, b));
  }
  alpha_t.insert(0.0);
  alpha_t.insert(180.0);
  aero::CoefficientRows rows;
  rows.source = "sweep.csv";
  rows.damping_present[kCmq] = true;
  for (double m : mach) {
    const double cp = aero::CpMaxModifiedNewtonian(m);
    for (double at : alpha_t) {
      const aero::SinCos sc = aero::SinCosDeg(at);
      aero::CoefficientRow row;
      row.alpha_deg = at;
      row.mach = m;
      row.c = CylinderCoefs({sc.c, 0, sc.s}, cp, r, l, x_ref, S, L);
      row.d[kCmq] = -1.0 - 0.5 * sc.s * sc.s;
      rows.rows.push_back(row);
    }
  }
  aero::ExpandOptions o;
  o.symmetry = aero::Symmetry::kRevolution;
  o.alpha_step_deg = o.beta_step_deg = step;
  o.ref_area_m2 = S;
  o.ref_length_m = L;
  o.tolerance = 1e-12;
  const AeroDatabase db = aero::ExpandRevolution(rows, o);
  double err = 0.0, damp_err = 0.0;
  for (std::size_t im = 0; im < db.mach.size(); ++im) {
    const double cp = aero::CpMaxModifiedNewtonian(db.mach[im]);
    const std::vector<double> ad = aero::NodesDeg(step, 2, "a"), bd = aero::NodesDeg(step, 1, "b");
    for (std::size_t ib = 0; ib < bd.size(); ++ib) {
      for (std::size_t ia = 0; ia < ad.size(); ++ia) {
        const aero::UnitFlow u = aero::FlowDirection(ad[ia], bd[ib]);
        const std::array<double, 6> c = CylinderCoefs({u.x, u.y, u.z}, cp, r, l, x_ref, S, L);
        const std::size_t node = db.NodeIndex(ia, ib, im);
        for (std::size_t k = 0; k < 6; ++k) err = std::max(err, std::fabs(db.statics[k].table[node] - c[k]));
        // Cmq applied isotropically: Cnr = Cmq(alpha_t)
        const double at = aero::TotalAngleOfAttackDeg(ad[ia], bd[ib]);
        const double s = aero::SinCosDeg(at).s;
        damp_err = std::max(damp_err, std::fabs(db.damping[kCmq].table[node] - (-1.0 - 0.5 * s * s)));
        damp_err = std::max(damp_err, std::fabs(db.damping[kCnr].table[node] - db.damping[kCmq].table[node]));
      }
    }
  }
  MESSAGE("cylinder alpha-sweep expansion: max |expanded - direct| = " << err << ", damping " << damp_err);
  CHECK(err < kExpansionTol);
  CHECK(damp_err < kExpansionTol);
  CHECK_FALSE(db.damping[kClr].present);
  // stability signs of docs/physics.md §10.2: alpha = 0, beta > 0 gives CY = -CN < 0
  CHECK(db.statics[kCY].table[db.NodeIndex(12, 7, 0)] < 0);
}

TEST_CASE("aero expand: the sign table of docs/physics.md §10.1, damping parities included") {
  // Clp, Cmq, Cnr even under all three mirrors; Clr and Cnp (+, -, -) under (Y, Z, X)
  const aero::MirrorSigns* m[3] = {&aero::kMirrorY, &aero::kMirrorZ, &aero::kMirrorX};
  const double clr[3] = {1, -1, -1};
  for (int i = 0; i < 3; ++i) {
    for (int d : {kClp, kCmq, kCnr}) CHECK(aero::DampingSign(m[i]->s, m[i]->sr, d) == 1.0);
    CHECK(aero::DampingSign(m[i]->s, m[i]->sr, kClr) == clr[i]);
    CHECK(aero::DampingSign(m[i]->s, m[i]->sr, kCnp) == clr[i]);
  }
}

TEST_CASE("aero expand: data contradicting the declared symmetry are refused, naming the row") {
  const aero::NewtonianBody box = aero::MakeNewtonianBody(SymmetricBox(2.0, 1.0, 0.3), "box");
  aero::ExpandOptions o;
  o.ref_area_m2 = o.ref_length_m = 2.0;
  const aero::CoefficientRows good = OctantRows(box, 30.0, {2.0}, 2.0, 2.0);
  SUBCASE("side force at beta = 0") {
    aero::CoefficientRows rows = good;
    rows.rows[1].c[kCY] = 0.01;  // alpha = 30, beta = 0
    const std::string e = ErrorOf([&] { aero::ExpandOctant(rows, o); });
    CHECK(Has(e, "octant.csv:3: CY = 0.01 at alpha = 30, beta = 0 deg, Mach 2"));
    CHECK(Has(e, "xz mirror plane"));
    CHECK(Has(e, "tolerance 1e-06"));
    o.tolerance = 0.1;  // within a loose tolerance it is accepted and set to 0
    const AeroDatabase db = aero::ExpandOctant(rows, o);
    CHECK(db.statics[kCY].table[db.NodeIndex(7, 3, 0)] == 0.0);  // alpha = 30, beta = 0
  }
  SUBCASE("alpha dependence at beta = 90") {
    aero::CoefficientRows rows = good;
    rows.rows.back().c[kCY] += 1e-3;  // alpha = 90, beta = 90
    CHECK(Has(ErrorOf([&] { aero::ExpandOctant(rows, o); }), "must not depend on alpha"));
  }
  SUBCASE("cross damping at alpha = 0") {
    aero::CoefficientRows rows = good;
    rows.rows[4].d[kClr] = 0.2;  // alpha = 0, beta = 30
    CHECK(Has(ErrorOf([&] { aero::ExpandOctant(rows, o); }), "octant.csv:6: Clr = 0.2"));
  }
  SUBCASE("rows outside the octant, duplicates, holes and missing planes") {
    aero::CoefficientRows rows = good;
    rows.rows[2].alpha_deg = 120;
    CHECK(Has(ErrorOf([&] { aero::ExpandOctant(rows, o); }), "octant.csv:4: alpha = 120, beta = 0 deg, Mach 2 lies outside the octant"));
    rows = good;
    rows.rows[2] = rows.rows[1];
    rows.rows[2].line = 4;
    const std::string e = ErrorOf([&] { aero::ExpandOctant(rows, o); });
    CHECK(Has(e, "octant.csv:4: duplicate node alpha = 30, beta = 0 deg, Mach 2 (first given at line 3)"));
    CHECK(Has(e, "more problem"));  // the hole at alpha = 60 as well
    rows = good;
    std::erase_if(rows.rows, [](const aero::CoefficientRow& r) { return r.alpha_deg == 90; });
    CHECK(Has(ErrorOf([&] { aero::ExpandOctant(rows, o); }), "must include alpha = 0 and 90 deg"));
  }
  SUBCASE("revolution data off beta = 0, or with side force") {
    aero::CoefficientRows rows;
    rows.source = "sweep.csv";
    for (double a : {0.0, 90.0, 180.0}) {
      aero::CoefficientRow r;
      r.alpha_deg = a;
      r.line = static_cast<int>(a / 90) + 2;
      rows.rows.push_back(r);
    }
    o.symmetry = aero::Symmetry::kRevolution;
    aero::CoefficientRows bad = rows;
    bad.rows[1].beta_deg = 5;
    CHECK(Has(ErrorOf([&] { aero::ExpandRevolution(bad, o); }), "sweep.csv:3: beta = 5 deg: revolution data are a beta = 0 sweep"));
    bad = rows;
    bad.rows[1].c[kCn] = 0.3;
    CHECK(Has(ErrorOf([&] { aero::ExpandRevolution(bad, o); }), "sweep.csv:3: Cn = 0.3"));
    bad = rows;
    bad.rows[0].c[kCm] = 0.3;
    CHECK(Has(ErrorOf([&] { aero::ExpandRevolution(bad, o); }), "with the flow along its axis"));
    bad = rows;
    bad.damping_present[kCnr] = true;
    CHECK(Has(ErrorOf([&] { aero::ExpandRevolution(bad, o); }), "Cnr = Cmq"));
    CHECK(aero::ExpandRevolution(rows, o).alpha_rad.size() == 73);
  }
}

}  // namespace dtraj::test
