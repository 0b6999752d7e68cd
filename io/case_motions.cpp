// [[motions]] of a case file (docs/case_format.md): named prescribed rigid
// motions (kernel/motion.hpp), a lift-off law or a time table (a CSV file),
// that releases (and, later, surfaces and fields) move with.
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/case_parser.hpp"
#include "io/case_reader.hpp"
#include "io/csv_table.hpp"
#include "kernel/euler.hpp"

namespace dtraj::case_io {

namespace {

Quatd FromEulerDeg(const Vec3d& deg) {
  return Normalized(QuatFromEuler321({deg.x * kDegToRad, deg.y * kDegToRad, deg.z * kDegToRad}));
}

}  // namespace

int CaseParser::MotionIndex(const std::string& name) const {
  for (std::size_t i = 0; i < sc_.motions.size(); ++i)
    if (sc_.motions[i].name() == name) return static_cast<int>(i);
  return -1;
}

int CaseParser::MotionKey(const Section& s, std::string_view key) const {
  const std::optional<std::string> name = s.String(key);
  if (!name) return -1;
  const int i = MotionIndex(*name);
  if (i < 0) s.Fail(key, "no motion named " + Quoted(*name) + " ([[motions]])");
  return i;
}

void CaseParser::ReadMotions(const Section& top, const toml::table& root) {
  const toml::node* n = root.get("motions");
  if (!n) return;
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables() || a->empty())
    top.Fail("motions", std::string("expected [[motions]] tables, got ") + Shown(*n));
  for (std::size_t i = 0; i < a->size(); ++i) {
    const Section s(src_, *a->get(i)->as_table(), "motions[" + std::to_string(i + 1) + "]",
                    {"name", "liftoff", "table", "position", "euler_deg"});
    s.Require("name");
    const std::string name = *s.String("name");
    if (!IsSafeName(name)) s.Fail("name", "invalid motion name " + Quoted(name) + ": " + kSafeNameRule);
    for (const Motion& m : sc_.motions)
      if (m.name() == name) s.Fail("name", "motion name " + Quoted(name) + " is used twice");
    if (s.Has("liftoff") == s.Has("table")) s.FailTable("expected exactly one of liftoff (a law) or table (a CSV file)");
    if (s.Has("table")) {
      s.Forbid("position", "a table gives the positions");
      s.Forbid("euler_deg", "a table gives the attitudes");
      const std::string path = ExistingFile(s, "table", *s.String("table"));
      try {
        sc_.motions.push_back(ReadMotionTable(name, path));
      } catch (const std::invalid_argument& e) {  // what the row checks cannot see (values out of range once in SI)
        throw InputError(FileLoc{path, 0}, e.what());
      }
      continue;
    }
    // the law: at rest at `position`, `euler_deg` (3-2-1 from W's axes) until its release time
    const Vec3d p0 = u_.length * s.Vector3("position", "[x, y, z] (m)").value_or(Vec3d{0, 0, 0});
    const Quatd q0 = FromEulerDeg(s.Vector3("euler_deg", "[psi, theta, phi] (deg)").value_or(Vec3d{0, 0, 0}));
    const toml::table* t = s.Table("liftoff");
    if (!t) s.Fail("liftoff", "expected a table { release_time = ..., acceleration = ..., ... }");
    const Section l(src_, *t, s.Key("liftoff"),
                    {"release_time", "acceleration", "direction", "drift", "roll_rate_deg", "roll_axis"});
    LiftoffLaw law;
    law.release_time_s = l.Number("release_time", 0.0);  // [s] in either unit system
    l.Require("acceleration");
    law.acceleration_mps2 = u_.length * *l.Number("acceleration");
    const auto unit = [&](std::string_view key, const Vec3d& def) {
      const Vec3d v = l.Vector3(key, "[x, y, z]").value_or(def);
      if (!(Norm(v) > 0.0) || !std::isfinite(Norm(v))) l.Fail(key, "expected a nonzero, finite direction");
      return v;
    };
    law.direction_W = unit("direction", {0, 0, 1});
    law.drift_mps2_W = u_.length * l.Vector3("drift", "[ax, ay, az] (m/s^2)").value_or(Vec3d{0, 0, 0});
    law.roll_rate_radps = kDegToRad * l.Number("roll_rate_deg", 0.0);
    law.roll_axis_F = unit("roll_axis", {0, 0, 1});
    if (!std::isfinite(law.release_time_s) || !std::isfinite(law.acceleration_mps2) || !std::isfinite(law.roll_rate_radps))
      l.FailTable("expected finite numbers");
    try {
      sc_.motions.push_back(Motion::Liftoff(name, p0, q0, law));
    } catch (const std::invalid_argument& e) {  // e.g. a position beyond the range of doubles once in SI
      s.FailTable(e.what());
    }
  }
}

// The CSV of a motion table: t, x, y, z (required), vx, vy, vz (all or
// none: else estimated), and psi, theta, phi [deg] or qw, qx, qy, qz (one
// set, or none: W's axes), in the case's units.
Motion CaseParser::ReadMotionTable(const std::string& name, const std::string& path) {
  const CsvTable csv = CsvTable::Read(path);
  csv.CheckColumns({"t", "x", "y", "z", "vx", "vy", "vz", "psi", "theta", "phi", "qw", "qx", "qy", "qz"});
  auto need_all = [&](std::vector<const char*> cols, const char* what) {
    int present = 0;
    for (const char* c : cols) present += csv.Find(c) >= 0;
    if (present != 0 && present != static_cast<int>(cols.size()))
      csv.Fail(csv.header_line(), std::string("give all of the columns ") + what + " or none");
    return present > 0;
  };
  for (const char* c : {"t", "x", "y", "z"})
    if (csv.Find(c) < 0) csv.Fail(csv.header_line(), std::string("missing column '") + c + "'");
  const bool velocities = need_all({"vx", "vy", "vz"}, "vx, vy, vz");
  const bool euler = need_all({"psi", "theta", "phi"}, "psi, theta, phi");
  const bool quats = need_all({"qw", "qx", "qy", "qz"}, "qw, qx, qy, qz");
  if (euler && quats) csv.Fail(csv.header_line(), "give the attitude as psi, theta, phi or as qw, qx, qy, qz, not both");
  if (csv.rows().empty()) csv.Fail(0, "no rows: expected at least one time after the header");
  std::vector<double> t;
  std::vector<Vec3d> p, v;
  std::vector<Quatd> q;
  for (const CsvTable::Row& row : csv.rows()) {
    auto num = [&](const char* col) {
      const std::optional<double> x = csv.Number(row, csv.Find(col));
      if (!x || !std::isfinite(*x)) csv.Fail(row.line, std::string("column '") + col + "': expected a number");
      return *x;
    };
    const double ti = num("t");
    if (!t.empty() && !(ti > t.back()))
      csv.Fail(row.line, "column 't': times must increase (" + Num(ti) + " is not after " + Num(t.back()) + ")");
    t.push_back(ti);
    p.push_back(u_.length * Vec3d{num("x"), num("y"), num("z")});
    if (velocities) v.push_back(u_.velocity * Vec3d{num("vx"), num("vy"), num("vz")});
    if (quats) {
      const Quatd qi{num("qw"), num("qx"), num("qy"), num("qz")};
      if (!(NormSq(qi) > 1e-24)) csv.Fail(row.line, "the attitude quaternion is zero");
      q.push_back(qi);
    } else if (euler) {
      q.push_back(FromEulerDeg({num("psi"), num("theta"), num("phi")}));
    } else {
      q.push_back(Quatd{1, 0, 0, 0});
    }
  }
  return Motion::Table(name, std::move(t), std::move(p), std::move(q), std::move(v));
}

}  // namespace dtraj::case_io
