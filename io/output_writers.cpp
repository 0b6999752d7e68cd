#include "io/output_writers.hpp"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <stdexcept>
#include <system_error>

#include "kernel/euler.hpp"

namespace dtraj {
namespace fs = std::filesystem;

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

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const std::string tmp = path + ".tmp";
  auto fail = [&](const std::string& why) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error(path + ": " + why);
  };
  {
    std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
    if (!os) fail("cannot create " + tmp);
    try {
      write(os);
    } catch (...) {
      os.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw;
    }
    os.flush();
    if (!os) fail("write error (disk full?)");
    os.close();
    if (os.fail()) fail("write error on close");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) fail("cannot rename " + tmp + " onto it: " + ec.message());
}

const std::vector<std::string>& HistoryColumns() {
  static const std::vector<std::string> cols = {
      "t_s",     "x_m",     "y_m",       "z_m",       "vx_mps",    "vy_mps",  "vz_mps",  "q0",   "q1",      "q2",
      "q3",      "psi_deg", "theta_deg", "phi_deg",   "p_degps",   "q_degps", "r_degps", "alpha_deg", "beta_deg",
      "mach",    "qbar_Pa", "Fx_N",      "Fy_N",      "Fz_N",      "Mx_Nm",   "My_Nm",   "Mz_Nm", "altitude_m",
      "wall_distance_m"};
  return cols;
}

void WriteHistoryCsv(std::ostream& os, const Environment& env, const std::vector<HistoryRow>& rows) {
  WriteHeader(os, HistoryColumns());
  // Euler angles of B relative to the level frame: q_LB = conj(q_WL) (x) q_WB
  const Quatd q_LW = Conj(LevelFrameFromGravity(env.gravity.g_W));
  Line line;
  for (const HistoryRow& r : rows) {
    line.Clear();
    const BodyState<double>& x = r.x;
    Append(&line, r.t_s);
    for (int i = 0; i < 10; ++i) Append(&line, x.s[i]);
    const Euler321 e = Euler321FromQuat(q_LW * x.q_WB());
    Append(&line, e.psi * kRadToDeg);
    Append(&line, e.theta * kRadToDeg);
    Append(&line, e.phi * kRadToDeg);
    for (int i = BodyState<double>::kRate; i < BodyState<double>::kSize; ++i) Append(&line, x.s[i] * kRadToDeg);
    const AeroEval<double>& a = r.aero;
    Append(&line, a.alpha_rad * kRadToDeg);
    Append(&line, a.beta_rad * kRadToDeg);
    Append(&line, a.mach);
    Append(&line, a.qbar_Pa);
    Append(&line, a.F_B.x);
    Append(&line, a.F_B.y);
    Append(&line, a.F_B.z);
    Append(&line, a.M_B.x);
    Append(&line, a.M_B.y);
    Append(&line, a.M_B.z);
    Append(&line, r.altitude_m);
    Append(&line, r.wall_distance_m);
    line.text.push_back('\n');
    os << line.text;
  }
}

void WriteHistoryFile(const std::string& path, const Environment& env, const std::vector<HistoryRow>& rows) {
  WriteFileAtomically(path, [&](std::ostream& os) { WriteHistoryCsv(os, env, rows); });
}

}  // namespace dtraj
