#include "kernel/earth.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dtraj {
namespace {

using LD = long double;

struct Vec3L {
  LD x, y, z;
};

Vec3L Cross(const Vec3L& a, const Vec3L& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
Vec3d Round(const Vec3L& v) { return {double(v.x), double(v.y), double(v.z)}; }

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("Earth model: " + what);
}

// the W axes in E at the anchor (earth.hpp: z_W up, x_W at the azimuth)
void AnchorAxes(const EarthSpec& s, Vec3L* x, Vec3L* y, Vec3L* z) {
  const LD sl = std::sin(LD(s.anchor.lat_rad)), cl = std::cos(LD(s.anchor.lat_rad));
  const LD so = std::sin(LD(s.anchor.lon_rad)), co = std::cos(LD(s.anchor.lon_rad));
  const LD sa = std::sin(LD(s.azimuth_rad)), ca = std::cos(LD(s.azimuth_rad));
  const Vec3L north{-sl * co, -sl * so, cl}, east{-so, co, 0}, up{cl * co, cl * so, sl};
  *x = {ca * north.x + sa * east.x, ca * north.y + sa * east.y, ca * north.z + sa * east.z};
  *y = {sa * north.x - ca * east.x, sa * north.y - ca * east.y, sa * north.z - ca * east.z};
  *z = up;
}

// e^2 of the model's ellipsoid (a_m, b_m), in long double
LD E2L(const EarthModel& e) {
  const LD q = LD(e.b_m) / LD(e.a_m);
  return 1 - q * q;
}

Vec3L EcefL(const EarthModel& e, const Geodetic& g) {
  const LD a = e.a_m, e2 = E2L(e);
  const LD s = std::sin(LD(g.lat_rad)), c = std::cos(LD(g.lat_rad));
  const LD N = a / std::sqrt(1 - e2 * s * s);
  const LD ph = (N + LD(g.h_m)) * c;
  return {ph * std::cos(LD(g.lon_rad)), ph * std::sin(LD(g.lon_rad)), (N * (1 - e2) + LD(g.h_m)) * s};
}

}  // namespace

// ECEF (long double) -> geodetic, rounded once
static Geodetic GeodeticFromEcefL(const EarthModel& e, const Vec3L& r);

EarthModel MakeEarthModel(const EarthSpec& spec) {
  EarthModel e;
  e.spec = spec;
  if (spec.shape == EarthShape::kFlat) return e;
  const Geodetic& A = spec.anchor;
  Require(std::isfinite(A.lat_rad) && std::fabs(A.lat_rad) <= kPi / 2 + 1e-15, "anchor latitude outside [-90, 90] deg");
  Require(std::isfinite(A.lon_rad) && std::isfinite(A.h_m) && std::isfinite(spec.azimuth_rad),
          "anchor longitude, height and azimuth must be finite");
  Require(std::isfinite(spec.omega_radps), "Earth rate must be finite");
  Require(std::isfinite(spec.gm_m3ps2) && spec.gm_m3ps2 >= 0, "GM must be finite and >= 0");
  Require(std::isfinite(spec.j2), "J2 must be finite");
  e.on = true;
  if (spec.shape == EarthShape::kRound) {
    Require(std::isfinite(spec.round_radius_m) && spec.round_radius_m > 0, "round-Earth radius must be > 0");
    e.a_m = spec.round_radius_m;
  } else {
    Require(std::isfinite(spec.a_m) && spec.a_m > 0, "semi-major axis must be > 0");
    Require(spec.inv_f == 0 || std::isinf(spec.inv_f) || spec.inv_f > 1, "inverse flattening must be > 1 (0: a sphere)");
    e.a_m = spec.a_m;
  }
  const bool sphere = spec.shape == EarthShape::kRound || spec.inv_f == 0 || std::isinf(spec.inv_f);
  const LD f = sphere ? LD(0) : 1 / LD(spec.inv_f);
  e.b_m = double(LD(e.a_m) * (1 - f));
  const LD q = LD(e.b_m) / LD(e.a_m);
  e.e2 = double(1 - q * q);
  e.ep2 = double(1 / (q * q) - 1);
  e.gm_m3ps2 = spec.gm_m3ps2;
  e.j2 = spec.gravity == EarthGravity::kJ2 ? spec.j2 : 0.0;
  e.rotating = spec.rotating && spec.omega_radps != 0.0;
  e.omega_radps = e.rotating ? spec.omega_radps : 0.0;

  // anchor frame: R_EW columns x_W, y_W, z_W in E
  Vec3L x, y, z;
  AnchorAxes(spec, &x, &y, &z);
  e.R_EW = {{double(x.x), double(y.x), double(z.x), double(x.y), double(y.y), double(z.y), double(x.z), double(y.z),
             double(z.z)}};
  const Vec3L r0 = EcefL(e, A);
  e.p_EoWo_E = Round(r0);
  const Vec3L r0_W{x.x * r0.x + x.y * r0.y + x.z * r0.z, y.x * r0.x + y.y * r0.y + y.z * r0.z,
                   z.x * r0.x + z.y * r0.y + z.z * r0.z};
  e.p_EoWo_W = Round(r0_W);
  e.k_W = {double(x.z), double(y.z), double(z.z)};
  const LD w = e.omega_radps;
  const Vec3L w_W{w * x.z, w * y.z, w * z.z};
  e.w_IE_W = Round(w_W);
  const Vec3L wr = Cross(w_W, r0_W);
  const Vec3L wwr = Cross(w_W, wr);
  e.a_cf0_W = Round({-wwr.x, -wwr.y, -wwr.z});
  return e;
}

Vec3d EcefFromGeodetic(const EarthModel& e, const Geodetic& g) { return Round(EcefL(e, g)); }

Geodetic GeodeticFromEcef(const EarthModel& e, const Vec3d& r) { return GeodeticFromEcefL(e, {r.x, r.y, r.z}); }

static Geodetic GeodeticFromEcefL(const EarthModel& e, const Vec3L& r) {
  const LD a = e.a_m, b = e.b_m, e2 = E2L(e), ep2 = (a / b) * (a / b) - 1;
  const LD x = r.x, y = r.y, z = r.z;
  const LD p = std::sqrt(x * x + y * y);
  // Bowring, four iterations: converged far below the long double's ulp
  LD cb = b * p, sb = a * z;
  LD n = std::sqrt(cb * cb + sb * sb);
  cb /= n, sb /= n;
  for (int it = 0; it < 4; ++it) {
    const LD num = z + ep2 * b * sb * sb * sb;
    const LD den = p - e2 * a * cb * cb * cb;
    cb = a * den, sb = b * num;
    n = std::sqrt(cb * cb + sb * sb);
    cb /= n, sb /= n;
  }
  LD cphi = b * cb, sphi = a * sb;
  n = std::sqrt(cphi * cphi + sphi * sphi);
  cphi /= n, sphi /= n;
  Geodetic g;
  g.lat_rad = double(std::atan2(sphi, cphi));
  g.lon_rad = p == 0 ? 0.0 : double(std::atan2(y, x));
  g.h_m = double((p - a * cb) * cphi + (z - b * sb) * sphi);
  return g;
}

Geodetic GeodeticFromWorld(const EarthModel& e, const Vec3d& p_W) {
  const double* m = e.R_EW.m;
  const Vec3L r{LD(e.p_EoWo_E.x) + (LD(m[0]) * p_W.x + LD(m[1]) * p_W.y + LD(m[2]) * p_W.z),
                LD(e.p_EoWo_E.y) + (LD(m[3]) * p_W.x + LD(m[4]) * p_W.y + LD(m[5]) * p_W.z),
                LD(e.p_EoWo_E.z) + (LD(m[6]) * p_W.x + LD(m[7]) * p_W.y + LD(m[8]) * p_W.z)};
  return GeodeticFromEcefL(e, r);
}

Vec3d WorldFromGeodetic(const EarthModel& e, const Geodetic& g) {
  const Vec3L r = EcefL(e, g);
  const Vec3L d{r.x - LD(e.p_EoWo_E.x), r.y - LD(e.p_EoWo_E.y), r.z - LD(e.p_EoWo_E.z)};
  const double* m = e.R_EW.m;
  return Round({LD(m[0]) * d.x + LD(m[3]) * d.y + LD(m[6]) * d.z, LD(m[1]) * d.x + LD(m[4]) * d.y + LD(m[7]) * d.z,
                LD(m[2]) * d.x + LD(m[5]) * d.y + LD(m[8]) * d.z});
}

Quatd NedFrameAt(const EarthModel& e, const Vec3d& p_W) {
  return QuatFromMatrix(NedAxesW(e, GeodeticPointFromWorld(e, p_W)));
}

Vec3d ApparentGravityW(const EarthModel& e, const Vec3d& p_W) {
  return EarthGravitationW(e, p_W) + Splat<double>(e.a_cf0_W) - Cross(e.w_IE_W, Cross(e.w_IE_W, p_W));
}

InertialState InertialFromWorld(const EarthModel& e, double t_s, const Vec3d& p_W, const Vec3d& v_W) {
  const double* m = e.R_EW.m;
  const LD w = e.omega_radps;
  const Vec3L r{LD(e.p_EoWo_E.x) + (LD(m[0]) * p_W.x + LD(m[1]) * p_W.y + LD(m[2]) * p_W.z),
                LD(e.p_EoWo_E.y) + (LD(m[3]) * p_W.x + LD(m[4]) * p_W.y + LD(m[5]) * p_W.z),
                LD(e.p_EoWo_E.z) + (LD(m[6]) * p_W.x + LD(m[7]) * p_W.y + LD(m[8]) * p_W.z)};
  const Vec3L v{LD(m[0]) * v_W.x + LD(m[1]) * v_W.y + LD(m[2]) * v_W.z - w * r.y,
                LD(m[3]) * v_W.x + LD(m[4]) * v_W.y + LD(m[5]) * v_W.z + w * r.x,
                LD(m[6]) * v_W.x + LD(m[7]) * v_W.y + LD(m[8]) * v_W.z};
  const LD c = std::cos(w * LD(t_s)), s = std::sin(w * LD(t_s));
  InertialState out;
  out.p_I = Round({c * r.x - s * r.y, s * r.x + c * r.y, r.z});
  out.v_I = Round({c * v.x - s * v.y, s * v.x + c * v.y, v.z});
  return out;
}

double SomiglianaGravity(double lat_rad, double h_m) {
  const LD f = 1 / LD(kWgs84InvF), e2 = f * (2 - f), a = kWgs84A_m;
  const LD s2 = std::sin(LD(lat_rad)) * std::sin(LD(lat_rad));
  const LD g0 = LD(kWgs84GammaE_mps2) * (1 + LD(kWgs84SomiglianaK) * s2) / std::sqrt(1 - e2 * s2);
  const LD h = h_m;
  return double(g0 * (1 - (2 / a) * (1 + f + LD(kWgs84M) - 2 * f * s2) * h + 3 * h * h / (a * a)));
}

}  // namespace dtraj
