// The case reader's physics sections (io/case_parser.hpp): [earth],
// [environment] with its wind and gravity, [integrator], [aero] and [end].
#include <algorithm>
#include <cmath>
#include <map>

#include "io/case_parser.hpp"
#include "io/csv_table.hpp"

namespace dtraj::case_io {

// [earth]: the optional Earth model (kernel/earth.hpp), default the flat Earth.
void CaseParser::ReadEarth(const Section& top) {
  const toml::table* t = top.Table("earth");
  if (!t) return;
  const Section s(src_, *t, "earth",
                  {"model", "rotating", "gravity", "latitude_deg", "longitude_deg", "height", "azimuth_deg",
                   "radius"});
  EarthSpec spec;
  const int model = s.Choice("model", {"flat", "wgs84", "round"}, 0);
  spec.shape = model == 0 ? EarthShape::kFlat : model == 1 ? EarthShape::kWgs84 : EarthShape::kRound;
  if (spec.shape == EarthShape::kFlat) {
    for (const char* k : {"rotating", "gravity", "latitude_deg", "longitude_deg", "height", "azimuth_deg", "radius"})
      s.Forbid(k, "not used with model = \"flat\" (the flat Earth of [environment])");
    return;
  }
  if (spec.shape != EarthShape::kRound) s.Forbid("radius", "only used with model = \"round\"");
  spec.rotating = s.Bool("rotating", true);
  spec.gravity = s.Choice("gravity", {"j2", "inverse_square"}, 0) == 0 ? EarthGravity::kJ2 : EarthGravity::kInverseSquare;
  const double lat = s.Number("latitude_deg", 0.0);
  if (!(std::fabs(lat) <= 90.0)) s.Fail("latitude_deg", "expected a latitude in [-90, 90] deg, got " + Num(lat));
  const double lon = s.Number("longitude_deg", 0.0);
  if (!(std::fabs(lon) <= 360.0)) s.Fail("longitude_deg", "expected a longitude in [-360, 360] deg, got " + Num(lon));
  spec.anchor.lat_rad = lat * kDegToRad;
  spec.anchor.lon_rad = std::remainder(lon, 360.0) * kDegToRad;
  spec.anchor.h_m = u_.length * s.Number("height", 0.0);
  spec.azimuth_rad = s.Number("azimuth_deg", 0.0) * kDegToRad;
  spec.round_radius_m = PositiveIn(s, "radius", spec.round_radius_m, u_.length);
  sc_.earth = spec;  // made into the Earth model by BuildModel
  Locate("earth", s.AtTable());
}

// [environment], [environment.wind], [environment.gravity]
void CaseParser::ReadEnvironment(const Section& top) {
  Environment& env = sc_.env;
  const toml::table* t = top.Table("environment");
  const toml::table empty;
  const Section s(src_, t ? *t : empty, "environment",
                  {"atmosphere", "density", "pressure", "temperature", "speed_of_sound", "viscosity",
                   "origin_altitude", "wind", "gravity"});
  env.atmosphere = s.Choice("atmosphere", {"us76", "uniform"}, 0) == 0 ? AtmosphereKind::kUs76
                                                                       : AtmosphereKind::kUniform;
  if (env.atmosphere == AtmosphereKind::kUniform) {
    env.uniform.rho_kgpm3 = PositiveIn(s, "density", env.uniform.rho_kgpm3, u_.density);
    env.uniform.p_Pa = PositiveIn(s, "pressure", env.uniform.p_Pa, u_.pressure);
    env.uniform.T_K = PositiveIn(s, "temperature", env.uniform.T_K, u_.temperature);
    env.uniform.a_mps = PositiveIn(s, "speed_of_sound", env.uniform.a_mps, u_.velocity);
    env.uniform.mu_Pas = PositiveIn(s, "viscosity", env.uniform.mu_Pas, u_.viscosity);
  } else {
    for (const char* k : {"density", "pressure", "temperature", "speed_of_sound", "viscosity"}) {
      s.Forbid(k, "only used with atmosphere = \"uniform\" (the atmosphere is \"us76\")");
    }
  }
  if (EarthOn()) {
    s.Forbid("origin_altitude", "not used with the Earth model (the world origin is [earth]'s anchor: height)");
    s.Forbid("gravity", "not used with the Earth model ([earth] gravity = \"j2\" or \"inverse_square\")");
  }
  env.origin_altitude_m = u_.length * s.Number("origin_altitude", 0.0);
  ReadGravity(s);
  ReadWind(s);
}

void CaseParser::ReadGravity(const Section& env_s) {
  GravityModel& g = sc_.env.gravity;
  const toml::table* t = env_s.Table("gravity");
  const toml::table empty;
  const Section s(src_, t ? *t : empty, "environment.gravity", {"model", "vector", "radius"});
  g.kind = s.Choice("model", {"constant", "inverse_square"}, 0) == 0 ? GravityKind::kConstant
                                                                     : GravityKind::kInverseSquare;
  if (const std::optional<Vec3d> v = s.Vector3("vector", "[gx, gy, gz] (m/s^2, or ft/s^2 in US units)"))
    g.g_W = u_.acceleration * *v;
  if (g.kind == GravityKind::kInverseSquare) {
    g.r0_m = PositiveIn(s, "radius", g.r0_m, u_.length);
    if (!(Norm(g.g_W) > 0.0)) s.Fail("vector", "inverse_square gravity needs a nonzero vector");
  } else {
    s.Forbid("radius", "only used with model = \"inverse_square\"");
  }
}

void CaseParser::ReadWind(const Section& env_s) {
  WindModel& w = sc_.env.wind;
  const toml::table* t = env_s.Table("wind");
  const toml::table empty;
  const std::vector<std::string> kinds = {"none", "constant", "power_law", "linear_shear", "table"};
  const Section s(src_, t ? *t : empty, "environment.wind",
                  {"model", "frame", "velocity", "ref_height", "exponent", "surface_altitude", "shear", "altitude",
                   "vx", "vy", "vz", "file"});
  const int kind = s.Choice("model", kinds, 0);
  // frame = "world" (default) | "ned": the wind vectors' axes; NED needs the Earth model
  w.frame = s.Choice("frame", {"world", "ned"}, 0) == 0 ? WindFrame::kWorld : WindFrame::kNed;
  const bool ned = w.frame == WindFrame::kNed;
  if (ned && !EarthOn()) {
    s.Fail("frame", "\"ned\" winds need the Earth model ([earth] with model = \"wgs84\" or \"round\"); with "
                    "the flat Earth give the wind in world axes (frame = \"world\")");
  }
  if (ned && kind == 0) s.Fail("frame", "not used with model = \"none\"");
  const std::string vel_text = std::string(ned ? "[north, east, down]" : "[vx, vy, vz]") + " (" + u_.velocity_text + ")";
  const char* vel = vel_text.c_str();
  w.kind = static_cast<WindKind>(kind);  // the list follows the enum's order
  // which keys each model uses; any other given key is a mistake
  const std::map<std::string, std::vector<int>> users = {
      {"velocity", {1, 2, 3}}, {"ref_height", {2, 3}}, {"exponent", {2}}, {"surface_altitude", {2, 3}},
      {"shear", {3}},          {"altitude", {4}},      {"vx", {4}},       {"vy", {4}},
      {"vz", {4}},             {"file", {4}}};
  for (const auto& [key, models] : users) {
    if (s.Has(key) && std::find(models.begin(), models.end(), kind) == models.end()) {
      std::vector<std::string> names;
      for (int m : models) names.push_back(kinds[static_cast<std::size_t>(m)]);
      s.Fail(key, "not used with model = " + Quoted(kinds[static_cast<std::size_t>(kind)]) + " (it applies to " +
                      JoinQuoted(names) + ")");
    }
  }
  switch (w.kind) {
    case WindKind::kNone: break;
    case WindKind::kConstant:
      s.Require("velocity");
      w.v_ref_W = u_.velocity * *s.Vector3("velocity", vel);
      break;
    case WindKind::kPowerLaw:
      s.Require("velocity");
      w.v_ref_W = u_.velocity * *s.Vector3("velocity", vel);
      w.ref_height_m = PositiveIn(s, "ref_height", w.ref_height_m, u_.length);
      w.exponent = s.Positive("exponent", w.exponent);
      w.surface_altitude_m = u_.length * s.Number("surface_altitude", 0.0);
      break;
    case WindKind::kLinearShear:
      s.Require("velocity");
      s.Require("shear");
      w.v_ref_W = u_.velocity * *s.Vector3("velocity", vel);
      w.shear_W = *s.Vector3("shear", ned ? "[dv_north/dh, dv_east/dh, dv_down/dh] (1/s)"
                                          : "[dvx/dh, dvy/dh, dvz/dh] (1/s)");
      w.ref_height_m = NumberIn(s, "ref_height", w.ref_height_m, u_.length);
      w.surface_altitude_m = u_.length * s.Number("surface_altitude", 0.0);
      break;
    case WindKind::kTable: ReadWindTable(s, &w); break;
  }
}

void CaseParser::ReadWindTable(const Section& s, WindModel* w) {
  FileLoc where{file_, s.TableLine()};
  std::string what;  // for messages: where the table came from
  if (s.Has("file")) {
    for (const char* k : {"altitude", "vx", "vy", "vz"}) s.Forbid(k, "give the wind table inline or in a file, not both");
    const std::string path = ExistingFile(s, "file", *s.String("file"));
    const CsvTable csv = CsvTable::Read(path);
    csv.CheckColumns({"altitude", "vx", "vy", "vz"});
    const int c_h = csv.Find("altitude");
    if (c_h < 0) csv.Fail(csv.header_line(), "missing column 'altitude'");
    const int cols[3] = {csv.Find("vx"), csv.Find("vy"), csv.Find("vz")};
    std::vector<double>* outs[3] = {&w->table_vx_W, &w->table_vy_W, &w->table_vz_W};
    for (const CsvTable::Row& row : csv.rows()) {
      const std::optional<double> h = csv.Number(row, c_h);
      if (!h) csv.Fail(row.line, "column 'altitude': empty field");
      if (!w->table_h_m.empty() && !(*h > w->table_h_m.back())) {
        csv.Fail(row.line, "altitudes must be strictly increasing, but " + Num(*h) + " follows " +
                               Num(w->table_h_m.back()));
      }
      w->table_h_m.push_back(*h);
      for (int k = 0; k < 3; ++k) {
        const std::optional<double> v = csv.Number(row, cols[k]);
        if (cols[k] >= 0 && !v) csv.Fail(row.line, "column '" + csv.columns()[static_cast<std::size_t>(cols[k])] + "': empty field");
        outs[k]->push_back(u_.velocity * v.value_or(0.0));
      }
    }
    if (w->table_h_m.size() < 2) csv.Fail(0, "a wind table needs at least 2 rows, got " + std::to_string(w->table_h_m.size()));
    for (double& h : w->table_h_m) h *= u_.length;
    return;
  }
  s.Require("altitude");
  w->table_h_m = *s.NumberArray("altitude");
  const std::size_t n = w->table_h_m.size();
  if (n < 2) s.Fail("altitude", "a wind table needs at least 2 altitudes, got " + std::to_string(n));
  for (std::size_t i = 1; i < n; ++i) {
    if (!(w->table_h_m[i] > w->table_h_m[i - 1])) {
      s.Fail("altitude", "altitudes must be strictly increasing, but " + Num(w->table_h_m[i]) + " follows " +
                             Num(w->table_h_m[i - 1]));
    }
  }
  const char* keys[3] = {"vx", "vy", "vz"};
  std::vector<double>* outs[3] = {&w->table_vx_W, &w->table_vy_W, &w->table_vz_W};
  for (int k = 0; k < 3; ++k) {
    *outs[k] = s.NumberArray(keys[k]).value_or(std::vector<double>(n, 0.0));
    if (outs[k]->size() != n) {
      s.Fail(keys[k], "expected " + std::to_string(n) + " values (one per altitude), got " +
                          std::to_string(outs[k]->size()));
    }
    for (double& v : *outs[k]) v *= u_.velocity;
  }
  for (double& h : w->table_h_m) h *= u_.length;
}

// [integrator]
void CaseParser::ReadIntegrator(const Section& top) {
  IntegratorSpec& in = sc_.integrator;
  const toml::table* t = top.Table("integrator");
  const toml::table empty;
  const Section s(src_, t ? *t : empty, "integrator",
                  {"method", "dof", "dt", "dt_min", "dt_max", "safety", "min_factor", "max_factor", "abs_tol",
                   "rel_tol", "steps_per_cell", "wall_steps"});
  in.method = static_cast<Method>(s.Choice("method", {"rk4", "rk4_doubling", "dopri54"}, 0));
  const std::optional<long long> dof = s.Integer("dof");
  if (dof && *dof != 6 && *dof != 3) s.Fail("dof", "expected 6 or 3, got " + std::to_string(*dof));
  in.dof = dof.value_or(6) == 3 ? Dof::k3 : Dof::k6;
  in.dt_s = s.Positive("dt", in.dt_s);

  const bool adaptive = in.method != Method::kRk4;
  if (!adaptive) {
    for (const char* k : {"dt_min", "dt_max", "safety", "min_factor", "max_factor", "abs_tol", "rel_tol"}) {
      s.Forbid(k, "has no effect with method = \"rk4\" (fixed step); use \"rk4_doubling\" or \"dopri54\"");
    }
  }
  in.dt_min_s = s.Positive("dt_min", in.dt_min_s);
  in.dt_max_s = s.Positive("dt_max", in.dt_max_s);
  Locate("integrator.dt_min", s.At(s.Has("dt_min") ? "dt_min" : "dt_max"));  // dt_min <= dt_max: BuildModel
  in.safety = s.Positive("safety", in.safety);
  if (in.safety > 1.0) s.Fail("safety", "expected a number in (0, 1], got " + Num(in.safety));
  in.min_factor = s.Positive("min_factor", in.min_factor);
  if (in.min_factor > 1.0) s.Fail("min_factor", "expected a number in (0, 1], got " + Num(in.min_factor));
  in.max_factor = s.Positive("max_factor", in.max_factor);
  if (in.max_factor < 1.0) s.Fail("max_factor", "expected a number >= 1, got " + Num(in.max_factor));
  ReadTolerances(s, "abs_tol", false, &in.abs_tol);
  ReadTolerances(s, "rel_tol", true, &in.rel_tol);
  // absolute tolerances of positions and velocities are in the case's units (given ones only)
  if (s.Has("abs_tol")) {
    in.abs_tol.position *= u_.length;
    in.abs_tol.velocity *= u_.velocity;
  }
  in.steps_per_cell = s.NonNegative("steps_per_cell", 0.0);
  in.wall_steps = s.NonNegative("wall_steps", 0.0);
  if (in.wall_steps > 0.0 && in.wall_steps < 1.0)
    s.Fail("wall_steps", "expected 0 (off) or a number >= 1, got " + Num(in.wall_steps));
  if (in.steps_per_cell > 0.0 && in.steps_per_cell < 1.0) {
    s.Fail("steps_per_cell", "expected 0 (off) or a number >= 1, got " + Num(in.steps_per_cell));
  }
}

// A tolerance: one number for all 13 state components, or a table of the
// groups position, velocity, attitude (quaternion) and rate.
void CaseParser::ReadTolerances(const Section& s, std::string_view key, bool zero_ok, ToleranceGroups* out) {
  const toml::node* n = s.Get(key);
  if (!n) return;  // the defaults of ToleranceGroups
  const std::string rule = zero_ok ? ">= 0" : "> 0";
  auto check = [&](const Section& where, std::string_view k, double v) {
    if (!(zero_ok ? v >= 0.0 : v > 0.0)) where.Fail(k, "expected a number " + rule + ", got " + Num(v));
    return v;
  };
  if (const toml::table* t = n->as_table()) {
    const Section g(src_, *t, s.Key(key), {"position", "velocity", "attitude", "rate"});
    out->position = check(g, "position", g.Number("position", out->position));
    out->velocity = check(g, "velocity", g.Number("velocity", out->velocity));
    out->attitude = check(g, "attitude", g.Number("attitude", out->attitude));
    out->rate = check(g, "rate", g.Number("rate", out->rate));
    return;
  }
  if (!AsDouble(*n)) {
    s.Fail(key, std::string("expected a number or a table {position, velocity, attitude, rate}, got ") +
                    Shown(*n));
  }
  const double v = check(s, key, *s.Number(key));
  *out = ToleranceGroups{v, v, v, v};
}

// [aero]
void CaseParser::ReadAero(const Section& top) {
  AeroSettings& a = sc_.aero;
  const toml::table* t = top.Table("aero");
  const toml::table empty;
  const Section s(src_, t ? *t : empty, "aero", {"out_of_table", "v_min_damping", "v_zero", "forces"});
  a.out_of_table = s.Choice("out_of_table", {"clamp", "stop"}, 0) == 0 ? OutOfTablePolicy::kClamp
                                                                       : OutOfTablePolicy::kStop;
  a.v_min_damping_mps = NonNegativeIn(s, "v_min_damping", a.v_min_damping_mps, u_.velocity);
  a.v_zero_mps = NonNegativeIn(s, "v_zero", a.v_zero_mps, u_.velocity);
  a.drag_along_wind = s.Choice("forces", {"table", "drag"}, 0) == 1;
}

// [end]
void CaseParser::ReadEnd(const Section& top) {
  EndConditions& e = sc_.end;
  const toml::table* t = top.Table("end");
  const toml::table empty;
  const Section s(src_, t ? *t : empty, "end",
                  {"t_max", "ground", "ground_altitude", "box_min", "box_max", "max_steps", "event_tolerance"});
  e.t_max_s = s.Positive("t_max", e.t_max_s);
  e.ground = s.Bool("ground", e.ground);
  if (!e.ground) s.Forbid("ground_altitude", "has no effect with ground = false");
  e.ground_altitude_m = NumberIn(s, "ground_altitude", e.ground_altitude_m, u_.length);
  if (s.Has("box_min") != s.Has("box_max")) {
    s.FailTable("box_min and box_max must be given together (the box is [box_min, box_max])");
  }
  if (s.Has("box_min")) {
    e.box = true;
    e.box_min_W = u_.length * *s.Vector3("box_min", "[x, y, z] (m)");
    e.box_max_W = u_.length * *s.Vector3("box_max", "[x, y, z] (m)");
    Locate("end.box_max", s.At("box_max"));  // box_min < box_max: BuildModel
  }
  // a whole number, also as a float (people write 1e8)
  if (const std::optional<double> m = s.Number("max_steps")) {
    if (!(*m >= 1.0) || std::floor(*m) != *m) s.Fail("max_steps", "expected a whole number >= 1, got " + Num(*m));
    e.max_steps = *m;
  }
  e.event_tolerance_m = PositiveIn(s, "event_tolerance", e.event_tolerance_m, u_.length);
}

}  // namespace dtraj::case_io
