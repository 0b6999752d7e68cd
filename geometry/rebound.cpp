// Set-up of the rebound models: input checks and Thornton's yield velocity.
#include "geometry/rebound.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace dtraj {
namespace {

[[noreturn]] void Fail(const char* where, const std::string& why) {
  throw std::invalid_argument(std::string(where) + ": " + why);
}

std::string Num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

void RequireInUnit(const char* where, const char* name, double x) {
  if (!(x >= 0.0 && x <= 1.0)) Fail(where, std::string(name) + " = " + Num(x) + " is outside [0, 1]");
}

void RequirePositive(const char* where, const char* name, double x) {
  if (!(std::isfinite(x) && x > 0.0)) Fail(where, std::string(name) + " = " + Num(x) + " must be finite and > 0");
}

void RequirePoisson(const char* where, const char* name, double x) {
  if (!(x > -1.0 && x <= 0.5)) Fail(where, std::string(name) + " = " + Num(x) + " is outside (-1, 0.5]");
}

void ApplyOptions(const char* where, const ReboundOptions& o, ReboundModel* m) {
  switch (o.tangential.rule) {
    case TangentialRule::kKeep:
      break;
    case TangentialRule::kRestitution:
      RequireInUnit(where, "tangential restitution e_t", o.tangential.e_t);
      break;
    case TangentialRule::kCoulomb:
      if (!(std::isfinite(o.tangential.mu) && o.tangential.mu >= 0.0))
        Fail(where, "friction coefficient mu = " + Num(o.tangential.mu) + " must be finite and >= 0");
      break;
    default:
      Fail(where, "unknown tangential rule");
  }
  if (!(std::isfinite(o.v_rest_m_s) && o.v_rest_m_s >= 0.0))
    Fail(where, "rest threshold v_rest = " + Num(o.v_rest_m_s) + " m/s must be finite and >= 0");
  switch (o.rates.rule) {
    case RateRule::kKeep:
    case RateRule::kZero:
      break;
    case RateRule::kScale:
      if (!std::isfinite(o.rates.factor)) Fail(where, "rate factor = " + Num(o.rates.factor) + " must be finite");
      break;
    default:
      Fail(where, "unknown rate rule");
  }
  m->tangential = o.tangential;
  m->v_rest_m_s = o.v_rest_m_s;
  m->rates = o.rates;
}

}  // namespace

double ThorntonYieldVelocity(double E1_Pa, double nu1, double E2_Pa, double nu2, double rho_star_kg_m3,
                             double p_y_Pa) {
  const char* where = "ThorntonYieldVelocity";
  RequirePositive(where, "E1 [Pa]", E1_Pa);
  RequirePoisson(where, "nu1", nu1);
  RequirePositive(where, "E2 [Pa]", E2_Pa);
  RequirePoisson(where, "nu2", nu2);
  RequirePositive(where, "rho* [kg/m^3]", rho_star_kg_m3);
  RequirePositive(where, "p_y [Pa]", p_y_Pa);
  // 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2
  const double E_star = 1.0 / ((1.0 - nu1 * nu1) / E1_Pa + (1.0 - nu2 * nu2) / E2_Pa);
  // V_y = sqrt(pi^4/40) sqrt(p_y^5/(E*^4 rho*)) = (pi^2/sqrt(40)) (p_y/E*)^2 sqrt(p_y/rho*)
  const double ratio = p_y_Pa / E_star;
  const double v_y = kPi * kPi / std::sqrt(40.0) * (ratio * ratio) * std::sqrt(p_y_Pa / rho_star_kg_m3);
  if (!(std::isfinite(v_y) && v_y > 0.0)) Fail(where, "yield velocity " + Num(v_y) + " m/s is not finite and > 0");
  return v_y;
}

ReboundModel MakeGenericRebound(double e_n, const ReboundOptions& options) {
  const char* where = "MakeGenericRebound";
  RequireInUnit(where, "normal restitution e_n", e_n);
  ReboundModel m;
  m.kind = ReboundKind::kGeneric;
  m.e_n = e_n;
  ApplyOptions(where, options, &m);
  return m;
}

ReboundModel MakeThorntonRebound(const ThorntonMaterials& materials, const ReboundOptions& options) {
  const char* where = "MakeThorntonRebound";
  ReboundModel m;
  m.kind = ReboundKind::kThornton;
  m.thornton = materials;
  if (materials.p_y_Pa != 0.0) {
    RequirePositive(where, "yield pressure p_y [Pa]", materials.p_y_Pa);
    m.p_y_Pa = materials.p_y_Pa;
  } else {
    if (materials.yield_stress_Pa == 0.0) Fail(where, "give the yield stress Y or the yield pressure p_y");
    RequirePositive(where, "yield stress Y [Pa]", materials.yield_stress_Pa);
    m.p_y_Pa = 1.6 * materials.yield_stress_Pa;  // first yield under Hertz contact (von Mises, nu ~ 0.3)
  }
  // sphere on a massive flat: rho* = rho of the body
  m.v_yield_m_s = ThorntonYieldVelocity(materials.E_body_Pa, materials.nu_body, materials.E_surface_Pa,
                                        materials.nu_surface, materials.rho_body_kg_m3, m.p_y_Pa);
  m.e_n = 1.0;  // not used by this kind
  ApplyOptions(where, options, &m);
  return m;
}

}  // namespace dtraj
