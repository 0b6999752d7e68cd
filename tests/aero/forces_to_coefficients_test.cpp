// Forces and moments to coefficients (aero/forces_to_coefficients.hpp): axis
// conventions, dynamic pressure, moment reference point (docs/conventions.md §9),
// and the located errors of the CFD CSV reader.
#include <doctest/doctest.h>

#include <cmath>

#include "aero/forces_to_coefficients.hpp"
#include "support/errors.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {

TEST_CASE("aero forces: reference-point transfer equals the cross product (docs/conventions.md §9)") {
  const std::array<double, 6> c = {-0.7, 0.2, -0.4, 0.03, -0.05, 0.02};
  const Vec3d d{0.3, -0.1, 0.05};
  const double L = 0.5;
  const std::array<double, 6> t = aero::TransferMomentReference(c, d, L);
  const Vec3d m = Cross(d, Vec3d{c[0], c[1], c[2]});
  CHECK(t[kCl] == doctest::Approx(c[kCl] + m.x / L).epsilon(1e-15));
  CHECK(t[kCm] == doctest::Approx(c[kCm] + m.y / L).epsilon(1e-15));
  CHECK(t[kCn] == doctest::Approx(c[kCn] + m.z / L).epsilon(1e-15));
  // reference ahead of the CG gives Cm_cg = Cm_ref + dx CN / L
  const std::array<double, 6> a = aero::TransferMomentReference({0, 0, -0.8, 0, 0, 0}, {0.1, 0, 0}, L);
  CHECK(a[kCm] == doctest::Approx(0.1 * 0.8 / L));
}

TEST_CASE("aero forces: loads in CFD axes to body-axis coefficients") {
  aero::ReferenceValues ref;
  ref.area_m2 = 0.02;
  ref.length_m = 0.2;
  ref.axes = aero::ParseAxes("cfd");  // x aft, y right, z up
  ref.p_MomentRef_file_m = {0, 0, 0};
  const double q = 5000.0;
  // a drag of 100 N along +x_cfd (aft), a lift of 20 N along +z_cfd (up), a nose-up moment
  // about +y_cfd (x aft, z up: +My_cfd turns +z toward +x... nose up = -y_cfd? no: the axes
  // are proper (det +1), so axial vectors rotate like polar ones: My_B = +My_cfd)
  const std::array<double, 6> c = aero::ForcesToCoefficients({100, 0, 20}, {0, 3, 0}, q, ref);
  CHECK(c[kCX] == doctest::Approx(-100 / (q * 0.02)));
  CHECK(c[kCZ] == doctest::Approx(-20 / (q * 0.02)));
  CHECK(c[kCm] == doctest::Approx(3 / (q * 0.02 * 0.2)));
  CHECK(ref.axes.Det() == 1.0);
  // a left-handed file frame (y left) flips the axial vectors once more
  const aero::AxisConvention lh = aero::ParseAxes("+x,-y,+z");
  CHECK(lh.Det() == -1.0);
  CHECK(lh.Axial({1, 0, 0}).x == -1.0);
  CHECK(aero::ParseAxes("+y,+x,+z").Det() == -1.0);
  // moments about a point 0.1 m aft of the centre (file axes): M_O = M + r x F
  ref.axes = aero::ParseAxes("body");
  ref.p_MomentRef_file_m = {-0.1, 0, 0};
  const std::array<double, 6> d = aero::ForcesToCoefficients({0, 0, -50}, {0, 0, 0}, q, ref);
  CHECK(d[kCm] == doctest::Approx(Cross(Vec3d{-0.1, 0, 0}, Vec3d{0, 0, -50}).y / (q * 0.02 * 0.2)));
  CHECK_THROWS_AS(aero::ParseAxes("x,y,z"), std::invalid_argument);
  CHECK_THROWS_AS(aero::ParseAxes("+x,+x,+z"), std::invalid_argument);
}

TEST_CASE("aero forces: the CFD CSV reader converts rows and names bad lines") {
  TempDir tmp("dtraj-aero-csv");
  aero::ReferenceValues ref;
  ref.area_m2 = 2.0;
  ref.length_m = 1.0;
  ref.qbar_Pa = 10.0;
  const std::string good = tmp.Write("good.csv", "# CFD runs\nalpha,beta,mach,Fx,Fy,Fz,Mx,My,Mz,Cmq\n0,0,0.5,-20,0,0,0,0,0,-1\n");
  const aero::CoefficientRows rows = aero::ReadCoefficientCsv(good, ref);
  REQUIRE(rows.rows.size() == 1);
  CHECK(rows.rows[0].c[kCX] == -1.0);
  CHECK(rows.rows[0].line == 3);
  CHECK(rows.damping_present[kCmq]);
  CHECK(rows.rows[0].d[kCmq] == -1.0);

  const std::string coefs = tmp.Write("c.csv", "alpha,mach,CX,CY,CZ,Cl,Cm,Cn,qbar\n10,2,-1,0,-0.1,0,0.02,0,\n");
  CHECK(aero::ReadCoefficientCsv(coefs, ref).rows[0].c[kCm] == 0.02);

  auto err = [&](const std::string& name, const std::string& text, const aero::ReferenceValues& r) {
    const std::string p = tmp.Write(name, text);
    return ErrorOf([&] { aero::ReadCoefficientCsv(p, r); });
  };
  CHECK(Has(err("a.csv", "alpha,beta,mach,Fx,Fy,Fz\n", ref), "a.csv:1: expected either all six loads"));
  CHECK(Has(err("b.csv", "alpha,beta,Fx,Fy,Fz,Mx,My,Mz\n", ref), "b.csv:1: expected the columns alpha and mach"));
  CHECK(Has(err("c.csv", "alpha,beta,mach,Fx,Fy,Fz,Mx,My,Mz\n0,0,1,1,,1,1,1,1\n", ref), "c.csv:2: empty field: column fy"));
  CHECK(Has(err("d.csv", "alpha,beta,mach,Fx,Fy,Fz,Mx,My,Mz\n0,0,1,x,1,1,1,1,1\n", ref), "d.csv:2:"));
  CHECK(Has(err("e.csv", "alpha,beta,mach,Fx,Fy,Fz,Mx,My,Mz\n200,0,1,1,1,1,1,1,1\n", ref), "e.csv:2: alpha: expected degrees in [-180, 180], got 200"));
  CHECK(Has(err("f.csv", "alpha,beta,mach,Fx,Fy,Fz,Mx,My,Mz,wind\n", ref), "f.csv:1:"));
  CHECK(Has(err("g.csv", "alpha,beta,mach,CX,CY,CZ,Cl,Cm,Cn\n", ref), "g.csv: no rows"));
  aero::ReferenceValues no_q = ref;
  no_q.qbar_Pa = 0.0;
  CHECK(Has(err("h.csv", "alpha,beta,mach,Fx,Fy,Fz,Mx,My,Mz\n0,0,1,1,1,1,1,1,1\n", no_q), "h.csv:1: loads need the dynamic pressure"));
  CHECK(Has(err("i.csv", "alpha,beta,mach,qbar,Fx,Fy,Fz,Mx,My,Mz\n0,0,1,-3,1,1,1,1,1,1\n", no_q), "i.csv:2: qbar: expected a dynamic pressure > 0 Pa, got -3"));
  aero::ReferenceValues swap = ref;
  swap.axes = aero::ParseAxes("+y,+x,-z");
  CHECK(Has(err("j.csv", "alpha,beta,mach,Fx,Fy,Fz,Mx,My,Mz,Clp\n", swap), "damping columns need an axis convention"));
}

}  // namespace dtraj::test
