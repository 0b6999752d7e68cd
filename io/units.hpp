// Unit systems of case files and their outputs (docs/case_format.md,
// "Units"). The engine is SI throughout; a case declared in US customary
// units is converted to SI when it is read, and its outputs are converted
// back when they are written, with these exact factors:
//   1 ft   = 0.3048 m                       (international foot, exact)
//   1 slug = 14.59390293720636 kg           (1 lbf s^2/ft; lbf / g0 per ft)
//   1 lbf  = 4.4482216152605 N              (0.45359237 kg * 9.80665 m/s^2, exact)
//   1 slug ft^2 = 14.59390293720636 * 0.3048^2 kg m^2
//   1 degree Rankine = 5/9 K
// Every other unit is a product of these (ft/s, ft^2, slug/ft^3, lbf/ft^2,
// ft lbf, lbf s/ft^2). Angles are degrees in both systems.
#pragma once

namespace dtraj {

// The unit system of a case's files and outputs (the engine is SI).
enum class UnitSystem { kSI, kUS };

// SI value of one unit of each quantity, and the unit's name in column
// headers (x_ft, vx_ftps, ...). With kSI every factor is exactly 1.
struct Units {
  UnitSystem system = UnitSystem::kSI;
  double length = 1.0;       // [m] per ft
  double mass = 1.0;         // [kg] per slug
  double force = 1.0;        // [N] per lbf
  double velocity = 1.0;     // [m/s] per ft/s
  double acceleration = 1.0; // [m/s^2] per ft/s^2
  double area = 1.0;         // [m^2] per ft^2
  double inertia = 1.0;      // [kg m^2] per slug ft^2
  double moment = 1.0;       // [N m] per ft lbf
  double density = 1.0;      // [kg/m^3] per slug/ft^3
  double pressure = 1.0;     // [Pa] per lbf/ft^2
  double temperature = 1.0;  // [K] per degree Rankine
  double viscosity = 1.0;    // [Pa s] per lbf s/ft^2
  // names in column headers
  const char* length_name = "m";
  const char* mass_name = "kg";
  const char* velocity_name = "mps";
  const char* acceleration_name = "mps2";
  const char* force_name = "N";
  const char* moment_name = "Nm";
  const char* pressure_name = "Pa";
  const char* density_name = "kgpm3";
  const char* temperature_name = "K";
  // names in messages ("[ft/s]")
  const char* length_text = "m";
  const char* velocity_text = "m/s";
};

inline constexpr double kFoot_m = 0.3048;
inline constexpr double kSlug_kg = 14.59390293720636;
inline constexpr double kPoundForce_N = 4.4482216152605;
inline constexpr double kRankine_K = 5.0 / 9.0;

inline Units UnitsOf(UnitSystem s) {
  Units u;
  u.system = s;
  if (s == UnitSystem::kSI) return u;
  constexpr double ft = kFoot_m;
  u.length = ft;
  u.mass = kSlug_kg;
  u.force = kPoundForce_N;
  u.velocity = ft;
  u.acceleration = ft;
  u.area = ft * ft;
  u.inertia = kSlug_kg * (ft * ft);
  u.moment = kPoundForce_N * ft;
  u.density = kSlug_kg / (ft * ft * ft);
  u.pressure = kPoundForce_N / (ft * ft);
  u.temperature = kRankine_K;
  u.viscosity = kPoundForce_N / (ft * ft);
  u.length_name = "ft";
  u.mass_name = "slug";
  u.velocity_name = "ftps";
  u.acceleration_name = "ftps2";
  u.force_name = "lbf";
  u.moment_name = "ftlbf";
  u.pressure_name = "psf";
  u.density_name = "slugpft3";
  u.temperature_name = "R";
  u.length_text = "ft";
  u.velocity_text = "ft/s";
  return u;
}

}  // namespace dtraj
