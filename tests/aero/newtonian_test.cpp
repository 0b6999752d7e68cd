// Modified Newtonian panel method (aero/newtonian.hpp) against the exact
// cases of docs/physics.md §10.3 with classical Newtonian Cp_max = 2, and Cp_max(M)
// against its oracle table.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "aero/angles.hpp"
#include "aero/newtonian.hpp"
#include "support/aero_meshes.hpp"
#include "support/errors.hpp"

namespace dtraj::test {
namespace {

using aero::EvaluateNewtonian;
using aero::MakeNewtonianBody;

// Drag coefficient: CD = -C . u_hat (docs/conventions.md §7).
double Cd(const aero::NewtonianCoefficients& c, const Vec3d& u) {
  return -(c.c[kCX] * u.x + c.c[kCY] * u.y + c.c[kCZ] * u.z);
}

}  // namespace

TEST_CASE("aero newtonian: Cp_max(M) matches the oracle table of docs/physics.md §10.3") {
  const double mach[] = {0.3, 0.8, 1.0, 1.5, 2, 3, 5, 10};
  const double cp[] = {1.0227, 1.1704, 1.2756, 1.5322, 1.6573, 1.7557, 1.8088, 1.8317};
  // the table has 5 significant digits: half a unit in the last place
  for (int i = 0; i < 8; ++i) CHECK(aero::CpMaxModifiedNewtonian(mach[i]) == doctest::Approx(cp[i]).epsilon(5e-5));
  CHECK(std::fabs(aero::CpMaxModifiedNewtonian(1e6) - 1.83937) < 5e-6);
  // continuous at M = 1 and at the small-Mach series switch
  CHECK(std::fabs(aero::CpMaxModifiedNewtonian(1.0) - aero::CpMaxModifiedNewtonian(1.0 + 1e-9)) < 1e-7);
  CHECK(std::fabs(aero::CpMaxModifiedNewtonian(1e-8) - aero::CpMaxModifiedNewtonian(1.0001e-8)) < 1e-15);
  // small M: the series 1 + M^2/4 + M^4/40 (gamma = 1.4), no cancellation in the formula
  CHECK(std::fabs(aero::CpMaxModifiedNewtonian(1e-3) - (1 + 0.25e-6 + 1e-12 / 40)) < 1e-15);
  CHECK(aero::CpMaxModifiedNewtonian(0.0) == 1.0);
  CHECK_THROWS(aero::CpMaxModifiedNewtonian(-1.0));
}

TEST_CASE("aero newtonian: cube face-on, edge-on and corner-on are exact") {
  // flat faces: Newtonian is exact for any triangulation, so the tolerance is round-off
  // (a few ulps times the 24 panels summed)
  const double a = 0.3, cp = 2.0, tol = 1e-14;
  const aero::NewtonianBody cube = MakeNewtonianBody(SymmetricBox(a, a, a), "cube");
  CHECK(cube.volume_m3 == doctest::Approx(a * a * a).epsilon(1e-14));
  const double s = a * a;
  const Vec3d face{1, 0, 0};
  const Vec3d edge{std::sqrt(0.5), 0, std::sqrt(0.5)};
  const double r3 = 1.0 / std::sqrt(3.0);
  const Vec3d corner{r3, r3, r3};
  const double face_err = std::fabs(Cd(EvaluateNewtonian(cube, face, cp, s, a, {0, 0, 0}), face) - cp);
  const double edge_err =
      std::fabs(Cd(EvaluateNewtonian(cube, edge, cp, s, a, {0, 0, 0}), edge) - 2 * cp * std::pow(std::sqrt(0.5), 3));
  const double corner_err = std::fabs(Cd(EvaluateNewtonian(cube, corner, cp, s, a, {0, 0, 0}), corner) - 3 * cp * std::pow(r3, 3));
  MESSAGE("cube CD errors: face-on " << face_err << ", edge-on " << edge_err << ", corner-on " << corner_err);
  CHECK(face_err < tol);
  CHECK(edge_err < tol);
  CHECK(corner_err < tol);
  // no side force or moment about the centre by symmetry
  const aero::NewtonianCoefficients c = EvaluateNewtonian(cube, corner, cp, s, a, {0, 0, 0});
  for (int k : {kCl, kCm, kCn}) CHECK(std::fabs(c.c[static_cast<std::size_t>(k)]) < tol);
  // plate at incidence: CN = Cp sin^2 alpha on the plate area (thin box, the edges add to CA only)
  const aero::NewtonianBody plate = MakeNewtonianBody(SymmetricBox(0.3, 0.3, 0.003), "plate");
  const double al = 30.0 * kDegToRad;
  const aero::NewtonianCoefficients p = EvaluateNewtonian(plate, {std::cos(al), 0, std::sin(al)}, cp, 0.09, 0.3, {0, 0, 0});
  CHECK(std::fabs(-p.c[kCZ] - cp * std::sin(al) * std::sin(al)) < tol);
}

TEST_CASE("aero newtonian: sphere CD = Cp_max/2 with second-order mesh convergence") {
  // flat facets on a sphere: the facet-vs-surface error is O(h^2) ~ O(1/N_facets); the
  // error must fall by ~4 per subdivision (each quarters the facet area), and the tolerance
  // at each level is the finest error scaled up by that order with 50% margin
  const double cp = 2.0, r = 0.5;
  const Vec3d u{1, 0, 0};
  std::vector<double> err;
  for (int level = 3; level <= 5; ++level) {
    const aero::NewtonianBody s = MakeNewtonianBody(Icosphere(r, level), "sphere");
    err.push_back(std::fabs(Cd(EvaluateNewtonian(s, u, cp, kPi * r * r, 2 * r, {0, 0, 0}), u) - cp / 2));
  }
  MESSAGE("sphere CD errors at 1280, 5120, 20480 facets: " << err[0] << ", " << err[1] << ", " << err[2]);
  CHECK(err[0] / err[1] == doctest::Approx(4.0).epsilon(0.15));
  CHECK(err[1] / err[2] == doctest::Approx(4.0).epsilon(0.15));
  CHECK(err[2] < 1.5 * err[1] / 4.0);
  // docs/physics.md §10.3: 0.99970 at 20 480 facets
  CHECK(err[2] < 5e-4);
}

TEST_CASE("aero newtonian: cylinder crossflow CD = (2/3) Cp_max on 2RL with second-order convergence") {
  // n flat facets around: midpoint-type quadrature of the cos^3 integral, error O(1/n^2)
  const double cp = 2.0, r = 0.05, l = 0.3;
  const Vec3d u{0, 0, 1};  // alpha = 90 deg: flow across the axis
  std::vector<double> err;
  for (int n : {32, 64, 128, 256}) {
    const aero::NewtonianBody c = MakeNewtonianBody(SymmetricCylinder(r, l, n), "cylinder");
    err.push_back(std::fabs(Cd(EvaluateNewtonian(c, u, cp, 2 * r * l, l, {0, 0, 0}), u) - 2.0 / 3.0 * cp));
  }
  MESSAGE("cylinder CD errors at 32, 64, 128, 256 facets: " << err[0] << ", " << err[1] << ", " << err[2] << ", "
                                                            << err[3]);
  for (int i = 0; i < 3; ++i) CHECK(err[i] / err[i + 1] == doctest::Approx(4.0).epsilon(0.1));
  CHECK(err[3] < 1e-4);
}

TEST_CASE("aero newtonian: box damping derivatives are negative and match central differences") {
  const aero::NewtonianBody box = MakeNewtonianBody(SymmetricBox(2, 1, 0.3), "box");
  const Vec3d u{std::cos(0.3), 0.1, std::sin(0.3)};
  const double n = std::sqrt(u.x * u.x + u.y * u.y + u.z * u.z);
  const Vec3d uh{u.x / n, u.y / n, u.z / n};
  const aero::NewtonianCoefficients c = EvaluateNewtonian(box, uh, 2.0, 2.0, 2.0, {0, 0, 0});
  CHECK(c.d[kClp] < 0);
  CHECK(c.d[kCmq] < 0);
  CHECK(c.d[kCnr] < 0);
  // central difference of the quasi-steady panel model in q^ (panel velocity u + (2/L) w^ x d):
  // the pressure is quadratic in the rate on each panel, so the difference is exact up to
  // round-off while no panel changes side (small h)
  const double h = 1e-6, L = 2.0;
  auto cm_at = [&](double qhat) {
    double M = 0.0;
    for (const aero::Panel& p : box.panels) {
      const Vec3d w{0, qhat * 2.0 / L, 0};
      const Vec3d ui = uh + Cross(w, p.p_C_B_m);
      const double s = Dot(ui, p.n_B);
      if (s > 0) M += Cross(p.p_C_B_m, (-2.0 * s * s * p.area_m2) * p.n_B).y;
    }
    return M / (2.0 * L);
  };
  CHECK(c.d[kCmq] == doctest::Approx((cm_at(h) - cm_at(-h)) / (2 * h)).epsilon(1e-7));
}

TEST_CASE("aero newtonian: meshes that are not closed or face inward are refused") {
  TriangleMesh open = SymmetricBox(1, 1, 1);
  open.triangles.pop_back();
  CHECK(Has(ErrorOf([&] { MakeNewtonianBody(open, "open.stl"); }), "open.stl: the mesh must be closed"));
  CHECK(Has(ErrorOf([&] { MakeNewtonianBody(open, "open.stl"); }), "is open (used by one triangle)"));
  TriangleMesh flipped = SymmetricBox(1, 1, 1);
  for (auto& t : flipped.triangles) std::swap(t[1], t[2]);
  CHECK(Has(ErrorOf([&] { MakeNewtonianBody(flipped, "in.obj"); }), "outward normals"));
  TriangleMesh mixed = SymmetricBox(1, 1, 1);
  std::swap(mixed.triangles[0][1], mixed.triangles[0][2]);
  CHECK(Has(ErrorOf([&] { MakeNewtonianBody(mixed, "m.obj"); }), "same orientation"));
}

TEST_CASE("aero newtonian: database grid, header and options") {
  const aero::NewtonianBody cube = MakeNewtonianBody(SymmetricBox(0.1, 0.1, 0.1, "cube"), "cube");
  aero::NewtonianOptions o;
  o.alpha_step_deg = 30;
  o.beta_step_deg = 45;
  o.mach = {0.5, 2.0};
  const AeroDatabase db = aero::MakeNewtonianDatabase(cube, o);
  CHECK(db.approximate);
  CHECK(db.shape == "cube");
  CHECK(db.alpha_rad.size() == 13);
  CHECK(db.beta_rad.size() == 5);
  CHECK(db.ref_area_m2 == doctest::Approx(0.06 / 4));  // surface area / 4
  CHECK(db.ref_length_m == doctest::Approx(0.1));
  // face-on at Mach 2: CX = -Cp_max(2) a^2 / S
  CHECK(db.statics[kCX].table[db.NodeIndex(6, 2, 1)] ==
        doctest::Approx(-aero::CpMaxModifiedNewtonian(2.0) * 0.01 / 0.015));
  o.mach = {2.0, 1.0};
  CHECK_THROWS_AS(aero::MakeNewtonianDatabase(cube, o), std::invalid_argument);
  o.mach = {1.0};
  o.alpha_step_deg = 7;
  CHECK_THROWS_AS(aero::MakeNewtonianDatabase(cube, o), std::invalid_argument);
}

}  // namespace dtraj::test
