// Coefficient estimation from trajectories (aero/estimate.hpp): the 5-point
// derivative weights, a set of cylinder trajectories flown by the scalar
// driver whose histories give back the table's CA, CN, Cm within the
// differencing error, and the refusals of malformed input.
#include <doctest/doctest.h>

#include <algorithm>
#include <functional>
#include <initializer_list>
#include <sstream>
#include <cmath>
#include <string>
#include <vector>

#include "aero/cylinder_fixture.hpp"
#include "aero/estimate.hpp"
#include "io/output_writers.hpp"
#include "support/errors.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

namespace cyl = cylinder;

// Largest jump of the slope dC/d(angle) across a node line of the table, along
// alpha (the seam at +-180 deg included) and along beta, over the node values
// `value(node)` of one coefficient [1/rad].
struct SlopeJumps {
  double alpha = 0.0, beta = 0.0;
};
template <class F>
SlopeJumps MaxSlopeJumps(const AeroDatabase& db, F value) {
  SlopeJumps k;
  const std::size_t na = db.alpha_rad.size(), nb = db.beta_rad.size();
  for (std::size_t im = 0; im < db.mach.size(); ++im) {
    for (std::size_t ib = 0; ib < nb; ++ib) {
      auto slope = [&](std::size_t i) {  // cell i .. i+1 along alpha
        return (value(db.NodeIndex(i + 1, ib, im)) - value(db.NodeIndex(i, ib, im))) /
               (db.alpha_rad[i + 1] - db.alpha_rad[i]);
      };
      for (std::size_t ia = 1; ia + 1 < na; ++ia) k.alpha = std::max(k.alpha, std::fabs(slope(ia) - slope(ia - 1)));
      k.alpha = std::max(k.alpha, std::fabs(slope(0) - slope(na - 2)));  // across +-180 deg
    }
    for (std::size_t ia = 0; ia < na; ++ia) {
      auto slope = [&](std::size_t i) {
        return (value(db.NodeIndex(ia, i + 1, im)) - value(db.NodeIndex(ia, i, im))) / (db.beta_rad[i + 1] - db.beta_rad[i]);
      };
      for (std::size_t ib = 1; ib + 1 < nb; ++ib) k.beta = std::max(k.beta, std::fabs(slope(ib) - slope(ib - 1)));
    }
  }
  return k;
}

// Largest |d alpha/dt| and |d beta/dt| of a history (alpha unwrapped across +-180 deg) [rad/s].
std::pair<double, double> MaxAngleRates(const aero::HistorySamples& h) {
  std::vector<double> a = h.alpha_rad;
  for (std::size_t i = 1; i < a.size(); ++i) {
    while (a[i] - a[i - 1] > kPi) a[i] -= 2 * kPi;
    while (a[i] - a[i - 1] < -kPi) a[i] += 2 * kPi;
  }
  double da = 0.0, db = 0.0;
  for (std::size_t i = 2; i + 2 < a.size(); ++i) {
    std::vector<double> x;
    for (std::size_t j = i - 2; j <= i + 2; ++j) x.push_back(h.t_s[j] - h.t_s[i]);
    const std::vector<double> w = aero::DerivativeWeights(x, 0.0);
    double sa = 0.0, sb = 0.0;
    for (std::size_t j = 0; j < 5; ++j) {
      sa += w[j] * a[i - 2 + j];
      sb += w[j] * h.beta_rad[i - 2 + j];
    }
    da = std::max(da, std::fabs(sa));
    db = std::max(db, std::fabs(sb));
  }
  return {da, db};
}

// The message of the std::invalid_argument `f` throws ("" when none).
std::string ArgumentErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  FAIL_CHECK("expected std::invalid_argument");
  return "";
}

// Every part in the message (printed when one is not).
bool HasAll(const std::string& msg, std::initializer_list<const char*> parts) {
  for (const char* p : parts) {
    if (!Has(msg, p)) {
      MESSAGE("message: " << msg << "\nlacks: " << p);
      return false;
    }
  }
  return true;
}

aero::EstimateOptions CylinderOptions() {
  aero::EstimateOptions o;
  o.mass_kg = cyl::kMass;
  o.I_B = Diag(cyl::kIxx, cyl::kIyy, cyl::kIyy);
  o.cm_offset_B_m = {cyl::kCmX, 0, 0};
  return o;
}

}  // namespace

TEST_CASE("aero estimate: 5-point derivative weights are the classical ones and fourth order") {
  const double h = 0.01;
  const std::vector<double> w = aero::DerivativeWeights({-2 * h, -h, 0, h, 2 * h}, 0.0);
  const double want[5] = {1, -8, 0, 8, -1};
  for (int k = 0; k < 5; ++k) CHECK(w[k] == doctest::Approx(want[k] / (12 * h)).epsilon(1e-12));
  // uneven nodes: exact for a quartic
  const std::vector<double> x = {-0.03, -0.01, 0.0, 0.015, 0.035};
  const std::vector<double> u = aero::DerivativeWeights(x, 0.0);
  double d = 0.0;
  for (int k = 0; k < 5; ++k) d += u[k] * (1 + 2 * x[k] - 3 * x[k] * x[k] + x[k] * x[k] * x[k] * x[k] * 5);
  CHECK(d == doctest::Approx(2.0).epsilon(1e-10));
  // sin: the error falls 16x per halving (h^4/30 |f^(5)|)
  double e_prev = 0.0;
  for (double s : {0.1, 0.05, 0.025}) {
    const std::vector<double> ws = aero::DerivativeWeights({-2 * s, -s, 0, s, 2 * s}, 0.0);
    double g = 0.0;
    for (int k = 0; k < 5; ++k) g += ws[k] * std::sin(1.0 + (k - 2) * s);
    const double e = std::fabs(g - std::cos(1.0));
    CHECK(e <= 1.01 * s * s * s * s / 30.0 * std::cos(1.0) + 1e-14);
    if (e_prev > 0) CHECK(e_prev / e == doctest::Approx(16.0).epsilon(0.02));
    e_prev = e;
  }
}

TEST_CASE("aero estimate: cylinder trajectories give back the table's CA, CN, Cm within the differencing error") {
  TempDir tmp("dtraj-estimate");
  const AeroDatabase db = cyl::Database();
  const SimulationModel model = cyl::Model(db);

  // Tolerance. The estimate and the table agree up to the differencing error
  // alone: the table side is the same trilinear interpolant, damping and CM
  // transfer the engine flew with (kernel/aero_loads.hpp), so no
  // interpolation error enters directly. It enters through the interpolant's
  // kinks: the loads are continuous but their time derivative jumps where
  // alpha or beta crosses a node line, by at most K |d angle/dt| (K the
  // largest slope jump of the node values across a line, below). For
  // f = v (or w) with f'' jumping by J at a point of the stencil, the
  // 5-point formula (f_-2 - 8 f_-1 + 8 f_1 - f_2)/(12h) errs by at most J h/6
  // (worst when the kink is at the row itself; J h (1/6, 0.094, 0.042, 0.010)
  // at 0, 1/2, 1, 3/2 steps away). Dividing by qbar S / m (or qbar S L for
  // moments, with a diagonal inertia) turns that into coefficient units:
  //   |dC| <= (h/6) (n_a K_a max|alpha_dot| + n_b K_b max|beta_dot|),
  // with n = 1 + floor(4 h max|angle_dot| / grid step) node lines the stencil
  // can span. CN and Cm combine two body-axis components (a rotation by
  // phi_a), so they get sqrt(2) of it. The smooth part, h^4/30 |C^(5)|, is
  // (Omega h)^4/30 |C| ~ 1e-7 for motion frequencies Omega <= 60 rad/s and
  // round-off is eps |v| / h ~ 1e-13 m/s^2: 1e-6 covers both.
  const double step = cyl::kStepDeg * kDegToRad, h = cyl::kDt;
  auto jumps = [&](auto f) { return MaxSlopeJumps(db, f); };
  const double L = cyl::kL, dx = cyl::kCmX;
  const auto& st = db.statics;
  const SlopeJumps k_force[3] = {jumps([&](std::size_t n) { return AeroDatabase::At(st[kCX], n); }),
                                 jumps([&](std::size_t n) { return AeroDatabase::At(st[kCY], n); }),
                                 jumps([&](std::size_t n) { return AeroDatabase::At(st[kCZ], n); })};
  // moments about the CM: Cm + dx CZ / L, Cn - dx CY / L (docs/conventions.md §9, ref - cm = (-dx, 0, 0))
  const SlopeJumps k_moment[2] = {
      jumps([&](std::size_t n) { return AeroDatabase::At(st[kCm], n) + dx * AeroDatabase::At(st[kCZ], n) / L; }),
      jumps([&](std::size_t n) { return AeroDatabase::At(st[kCn], n) - dx * AeroDatabase::At(st[kCY], n) / L; })};
  SlopeJumps kf, km;
  for (const SlopeJumps& k : k_force) kf = {std::max(kf.alpha, k.alpha), std::max(kf.beta, k.beta)};
  for (const SlopeJumps& k : k_moment) km = {std::max(km.alpha, k.alpha), std::max(km.beta, k.beta)};
  constexpr double kSmooth = 1e-6;

  int flight = 0;
  for (const cyl::Flight& f : cyl::Flights()) {
    CAPTURE(flight);
    const TrajectoryResult tr = cyl::Fly(model, f);
    REQUIRE(tr.history.size() > 500);
    const std::string path = tmp / ("flight" + std::to_string(flight) + ".csv");
    WriteHistoryFile(path, model.env, tr.history);
    const aero::HistorySamples hs = aero::ReadHistoryCsv(path);
    REQUIRE(hs.size() == tr.history.size());
    const aero::EstimateResult r = aero::EstimateCoefficients(hs, db, CylinderOptions());
    CHECK(r.warnings.empty());
    CHECK(r.out_of_table == 0);
    CHECK(r.rows.size() + r.skipped_ends + r.skipped_uneven == hs.size());

    const auto [ad, bd] = MaxAngleRates(hs);
    const double na = 1 + std::floor(4 * h * ad / step), nb = 1 + std::floor(4 * h * bd / step);
    const double tol_f = h / 6 * (na * kf.alpha * ad + nb * kf.beta * bd) + kSmooth;
    const double tol_m = h / 6 * (na * km.alpha * ad + nb * km.beta * bd) + kSmooth;
    const double tol_ca = tol_f, tol_cn = std::sqrt(2.0) * tol_f, tol_cm = std::sqrt(2.0) * tol_m;
    double alpha_t_lo = 180, alpha_t_hi = 0;
    for (const aero::EstimateRow& x : r.rows) {
      alpha_t_lo = std::min(alpha_t_lo, x.alpha_t_deg);
      alpha_t_hi = std::max(alpha_t_hi, x.alpha_t_deg);
    }
    MESSAGE("flight " << flight << ": " << r.rows.size() << " rows, alpha_t " << alpha_t_lo << " .. " << alpha_t_hi
                      << " deg, max |alpha_dot| " << ad << ", |beta_dot| " << bd << " rad/s; max |est - table| CA "
                      << r.CA.max << " (tol " << tol_ca << "), CN " << r.CN.max << " (tol " << tol_cn << "), Cm "
                      << r.Cm.max << " (tol " << tol_cm << "); RMS CA " << r.CA.rms << ", CN " << r.CN.rms << ", Cm "
                      << r.Cm.rms << "; out of plane CN " << r.CN_out.max << ", Cm " << r.Cm_out.max);
    CHECK(r.CA.max <= tol_ca);
    CHECK(r.CN.max <= tol_cn);
    CHECK(r.Cm.max <= tol_cm);
    CHECK(r.CN_out.max <= tol_cn);
    CHECK(r.Cm_out.max <= tol_cm);
    // the RMS is far below the worst row: kinks touch few rows
    CHECK(r.CN.rms < 0.5 * tol_cn);

    // cross-check of the table side with the engine's own loads of the history
    // (the force columns, used here only): the same reduction of F_B, M_B
    double worst = 0.0;
    for (const aero::EstimateRow& x : r.rows) {
      const HistoryRow& hr = tr.history[static_cast<std::size_t>(x.line - 2)];  // line 1 is the header
      REQUIRE(hr.t_s == x.t_s);
      const double qS = hr.aero.qbar_Pa * cyl::kS, sphi = std::sin(x.phi_a_deg * kDegToRad),
                   cphi = std::cos(x.phi_a_deg * kDegToRad);
      const Vec3d cf = (1.0 / qS) * hr.aero.F_B, cm = (1.0 / (qS * cyl::kL)) * hr.aero.M_B;
      worst = std::max({worst, std::fabs(-cf.x - x.CA_tab), std::fabs(-(cf.y * sphi + cf.z * cphi) - x.CN_tab),
                        std::fabs(cm.y * cphi - cm.z * sphi - x.Cm_tab)});
    }
    MESSAGE("flight " << flight << ": table side vs the history's own loads: " << worst);
    CHECK(worst < 1e-9);
    ++flight;
  }
}

TEST_CASE("aero estimate: malformed histories are refused naming the file and line") {
  TempDir tmp("dtraj-estimate-bad");
  const AeroDatabase db = cyl::Database();
  const SimulationModel model = cyl::Model(db);
  TrajectoryResult tr = cyl::Fly(model, cyl::Flights()[0]);
  tr.history.resize(12);
  std::ostringstream os;
  WriteHistoryCsv(os, model.env, tr.history);
  const std::string good = os.str();
  std::vector<std::string> lines;
  {
    std::istringstream in(good);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  auto join = [](const std::vector<std::string>& ls) {
    std::string s;
    for (const std::string& l : ls) s += l + "\n";
    return s;
  };
  CHECK(aero::ParseHistoryCsv(good, "h.csv").size() == 12);

  // a missing column
  {
    std::vector<std::string> ls = lines;
    const std::size_t p = ls[0].find("q_degps");
    REQUIRE(p != std::string::npos);
    ls[0].replace(p, 7, "qq_degps");
    CHECK(HasAll(ErrorOf([&] { (void)aero::ParseHistoryCsv(join(ls), "h.csv"); }), {"h.csv:1:", "missing column(s) q_degps"}));
  }
  // too few rows
  CHECK(HasAll(ErrorOf([&] { (void)aero::ParseHistoryCsv(join({lines[0], lines[1], lines[2], lines[3]}), "h.csv"); }), {"h.csv:4:", "too few rows: 3", "at least 5"}));
  // time not increasing
  {
    std::vector<std::string> ls = lines;
    std::swap(ls[5], ls[6]);
    CHECK(HasAll(ErrorOf([&] { (void)aero::ParseHistoryCsv(join(ls), "h.csv"); }), {"h.csv:7:", "t_s", "does not increase"}));
  }
  // a field that is not a number, named by its column
  {
    std::vector<std::string> ls = lines;
    const std::size_t c = ls[3].find(',');
    ls[3] = "abc" + ls[3].substr(c);
    CHECK(HasAll(ErrorOf([&] { (void)aero::ParseHistoryCsv(join(ls), "h.csv"); }), {"h.csv:4:", "'t_s'", "abc"}));
  }
  // an Earth-model history
  {
    std::vector<std::string> ls = lines;
    ls[0] += ",lat_deg";
    for (std::size_t i = 1; i < ls.size(); ++i) ls[i] += ",0";
    CHECK(HasAll(ErrorOf([&] { (void)aero::ParseHistoryCsv(join(ls), "h.csv"); }), {"h.csv:1:", "Earth model"}));
  }
}

TEST_CASE("aero estimate: a database that is not axisymmetric, and bad options, are refused") {
  TempDir tmp("dtraj-estimate-db");
  const AeroDatabase db = cyl::Database();
  const SimulationModel model = cyl::Model(db);
  TrajectoryResult tr = cyl::Fly(model, cyl::Flights()[0]);
  tr.history.resize(20);
  std::ostringstream os;
  WriteHistoryCsv(os, model.env, tr.history);
  const aero::HistorySamples h = aero::ParseHistoryCsv(os.str(), "h.csv");

  // a brick table (three mirror planes, not a body of revolution)
  AeroDatabase brick = TumblingBodyAero();
  brick.source = "brick.aero";
  CHECK(HasAll(ErrorOf([&] { (void)aero::EstimateCoefficients(h, brick, CylinderOptions()); }), {"brick.aero:", "not a body of revolution", "--axisymmetry-tolerance", "first:"}));
  // the cylinder with one node disturbed by 1e-2: refused at 1e-3, accepted at 0.1
  AeroDatabase bent = db;
  bent.source = "bent.aero";
  const std::size_t node = bent.NodeIndex(36, 25, 0);  // alpha 0, beta 35 deg: alpha_t = 35 deg, a sweep node
  bent.statics[kCY].table[node] += 1e-2;
  CHECK(HasAll(ErrorOf([&] { (void)aero::EstimateCoefficients(h, bent, CylinderOptions()); }), {"bent.aero:", "CY", "not a body of revolution about x within 0.001"}));
  aero::EstimateOptions loose = CylinderOptions();
  loose.axisymmetry_tolerance = 0.1;
  CHECK_NOTHROW(aero::EstimateCoefficients(h, bent, loose));

  aero::EstimateOptions o = CylinderOptions();
  o.mass_kg = 0.0;
  CHECK(HasAll(ArgumentErrorOf([&] { (void)aero::EstimateCoefficients(h, db, o); }), {"mass", "> 0"}));
  o = CylinderOptions();
  o.cm_offset_B_m = {0.01, 0.002, 0};
  CHECK(HasAll(ArgumentErrorOf([&] { (void)aero::EstimateCoefficients(h, db, o); }), {"CM must lie on the body axis"}));
  o = CylinderOptions();
  o.I_B = Diag(0, 1, 1);
  CHECK(HasAll(ArgumentErrorOf([&] { (void)aero::EstimateCoefficients(h, db, o); }), {"inertia"}));
}

}  // namespace dtraj::test
