#include "io/output_writers.hpp"

#include <charconv>
#include <ostream>
#include <utility>

#include "io/atomic_file.hpp"
#include "io/units.hpp"
#include "kernel/euler.hpp"

namespace dtraj {

namespace {

// One CSV line under construction: fields joined by commas.
struct Line {
  std::string text;
  bool empty = true;  // no field yet (a field may itself be empty text)

  void Clear() {
    text.clear();
    empty = true;
  }
  void Sep() {
    if (!empty) text.push_back(',');
    empty = false;
  }
};

void Append(Line* line, double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  line->Sep();
  line->text.append(buf, r.ptr);
}

void AppendText(Line* line, const std::string& s) {
  line->Sep();
  line->text.append(s);
}

void WriteHeader(std::ostream& os, const std::vector<std::string>& cols) {
  Line line;
  for (const std::string& c : cols) AppendText(&line, c);
  line.text.push_back('\n');
  os << line.text;
}

}  // namespace

std::string FormatNumber(double x) {
  Line s;
  Append(&s, x);
  return s.text;
}

const std::vector<std::string>& HistoryColumns() {
  static const std::vector<std::string> cols = HistoryColumns(Environment{});
  return cols;
}

std::vector<std::string> HistoryColumns(const Environment& env, UnitSystem units, bool coefficients) {
  const Units u = UnitsOf(units);
  const std::string L = u.length_name, V = u.velocity_name, A = u.acceleration_name;
  std::vector<std::string> cols = {"t_s", "x_" + L, "y_" + L, "z_" + L, "vx_" + V, "vy_" + V, "vz_" + V,
                                   "q0", "q1", "q2", "q3", "psi_deg", "theta_deg", "phi_deg", "p_degps", "q_degps",
                                   "r_degps", "alpha_deg", "beta_deg", "mach", std::string("qbar_") + u.pressure_name,
                                   std::string("Fx_") + u.force_name, std::string("Fy_") + u.force_name,
                                   std::string("Fz_") + u.force_name, std::string("Mx_") + u.moment_name,
                                   std::string("My_") + u.moment_name, std::string("Mz_") + u.moment_name,
                                   "altitude_" + L, "wall_distance_" + L};
  if (env.earth.on) {
    for (const std::string& c :
         {std::string("lat_deg"), std::string("lon_deg"), "vn_" + V, "ve_" + V, "vd_" + V, "eci_x_" + L,
          "eci_y_" + L, "eci_z_" + L, "eci_vx_" + V, "eci_vy_" + V, "eci_vz_" + V, "gn_" + A, "ge_" + A, "gd_" + A,
          "g_" + A, "tas_" + V, std::string("density_") + u.density_name, std::string("pressure_") + u.pressure_name,
          std::string("temperature_") + u.temperature_name, "sound_speed_" + V}) {
      cols.push_back(c);
    }
  }
  if (coefficients) {
    for (const char* c : {"CX", "CY", "CZ", "Cl", "Cm", "Cn", "CD", "CYw", "CL"}) cols.push_back(c);
  }
  return cols;
}

namespace {

// One history row's values in the order of HistoryColumns(env, units,
// coefficients), appended to `out`. q_LW_flat: the level frame of the flat Earth.
void AppendHistoryValues(const Environment& env, const Quatd& q_LW_flat, const HistoryRow& r, UnitSystem units,
                         bool coefficients, std::vector<double>* out) {
  const Units u = UnitsOf(units);
  const bool earth = env.earth.on;
  auto put = [out](double x) { out->push_back(x); };
  auto vec = [&](const Vec3d& v, double unit) {
    put(v.x / unit);
    put(v.y / unit);
    put(v.z / unit);
  };
  const BodyState<double>& x = r.x;
  const Vec3d p_W = x.p_W(), v_W = x.v_W();
  const Quatd q_LW = earth ? Conj(NedFrameAt(env.earth, p_W)) : q_LW_flat;
  put(r.t_s);
  vec(p_W, u.length);
  vec(v_W, u.velocity);
  for (int i = BodyState<double>::kQuat; i < BodyState<double>::kQuat + 4; ++i) put(x.s[i]);
  const Euler321 e = Euler321FromQuat(q_LW * x.q_WB());
  put(e.psi * kRadToDeg);
  put(e.theta * kRadToDeg);
  put(e.phi * kRadToDeg);
  for (int i = BodyState<double>::kRate; i < BodyState<double>::kSize; ++i) put(x.s[i] * kRadToDeg);
  const AeroEval<double>& a = r.aero;
  put(a.alpha_rad * kRadToDeg);
  put(a.beta_rad * kRadToDeg);
  put(a.mach);
  put(a.qbar_Pa / u.pressure);
  vec(a.F_B, u.force);
  vec(a.M_B, u.moment);
  put(r.altitude_m / u.length);
  put(r.wall_distance_m / u.length);
  if (earth) {
    const Geodetic g = GeodeticFromWorld(env.earth, p_W);
    put(g.lat_rad * kRadToDeg);
    put(g.lon_rad * kRadToDeg);
    // W is Earth-fixed: v_W is the Earth-relative velocity; its NED components
    const Mat3d R_WN = ToMatrix(Conj(q_LW));
    vec(RotateInv(R_WN, v_W), u.velocity);
    const InertialState in = InertialFromWorld(env.earth, r.t_s, p_W, v_W);
    vec(in.p_I, u.length);
    vec(in.v_I, u.velocity);
    const Vec3d g_W = GravityAt(env, p_W);  // the gravitation the equations use (no centrifugal term)
    vec(RotateInv(R_WN, g_W), u.acceleration);
    put(Norm(g_W) / u.acceleration);
    put(a.airspeed_mps / u.velocity);
    const Ambient<double> amb = SampleAmbient(env, p_W);
    put(amb.air.rho / u.density);
    put(amb.air.p / u.pressure);
    put(amb.air.T / u.temperature);
    put(amb.air.a / u.velocity);
  }
  if (coefficients) {
    const AeroCoefficients& c = r.coefficients;
    for (double v : {c.CX, c.CY, c.CZ, c.Cl, c.Cm, c.Cn, c.CD, c.CYw, c.CL}) put(v);
  }
}

}  // namespace

void WriteHistoryCsv(std::ostream& os, const Environment& env, const std::vector<HistoryRow>& rows,
                     UnitSystem units, bool coefficients) {
  WriteHeader(os, HistoryColumns(env, units, coefficients));
  // Euler angles of B relative to the level frame: q_LB = conj(q_WL) (x) q_WB; on
  // the flat Earth L is the same everywhere, with the Earth model it is local NED
  const Quatd q_LW_flat = Conj(LevelFrameFromGravity(env.gravity.g_W));
  Line line;
  std::vector<double> values;
  for (const HistoryRow& r : rows) {
    line.Clear();
    values.clear();
    AppendHistoryValues(env, q_LW_flat, r, units, coefficients, &values);
    for (const double v : values) Append(&line, v);
    line.text.push_back('\n');
    os << line.text;
  }
}

ColumnTable HistoryTable(const Environment& env, const std::vector<HistoryRow>& rows, UnitSystem units,
                         bool coefficients) {
  const std::vector<std::string> names = HistoryColumns(env, units, coefficients);
  const Quatd q_LW_flat = Conj(LevelFrameFromGravity(env.gravity.g_W));
  std::vector<std::vector<double>> cols(names.size());
  for (std::vector<double>& c : cols) c.reserve(rows.size());
  std::vector<double> values;
  for (const HistoryRow& r : rows) {
    values.clear();
    AppendHistoryValues(env, q_LW_flat, r, units, coefficients, &values);
    for (std::size_t j = 0; j < cols.size(); ++j) cols[j].push_back(values[j]);
  }
  ColumnTable t;
  for (std::size_t j = 0; j < cols.size(); ++j) t.AddNumbers(names[j], std::move(cols[j]));
  return t;
}

void WriteHistoryFile(const std::string& path, const Environment& env, const std::vector<HistoryRow>& rows,
                      UnitSystem units, bool coefficients) {
  WriteFileAtomically(path, [&](std::ostream& os) { WriteHistoryCsv(os, env, rows, units, coefficients); });
}

}  // namespace dtraj
