// The case reader's bodies (io/case_parser.hpp): the debris classes of
// [debris] / [[debris]] with their aero databases, and the releases of
// [initial] or of its release CSV file (one trajectory per row, per-row
// overrides of the body).
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "io/aero_db_io.hpp"
#include "io/case_parser.hpp"
#include "io/case_reader.hpp"
#include "io/csv_table.hpp"

namespace dtraj::case_io {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

// [debris] or [[debris]]
void CaseParser::ReadDebris(const Section& top, const toml::table& root) {
  const toml::node* n = root.get("debris");
  if (!n) top.FailTable("missing required section [debris]");
  if (const toml::table* t = n->as_table()) {
    ReadOneDebris(Section(src_, *t, "debris", DebrisKeys()), "debris");
  } else if (const toml::array* a = n->as_array(); a && a->is_array_of_tables() && !a->empty()) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      ReadOneDebris(Section(src_, *a->get(i)->as_table(), "debris[" + std::to_string(i + 1) + "]", DebrisKeys()),
                    "debris" + std::to_string(i + 1));
    }
  } else {
    top.Fail("debris", std::string("expected a [debris] table or [[debris]] tables, got ") + Shown(*n));
  }
}

std::vector<std::string> CaseParser::DebrisKeys() {
  return {"name", "aero", "mass", "inertia", "products", "ref_area", "ref_length", "ref_lengths", "cm_offset",
          "cd_3dof"};
}

void CaseParser::ReadOneDebris(const Section& s, const std::string& default_name) {
  DebrisClass d;
  const std::string f = "debris[" + std::to_string(sc_.debris.size() + 1) + "].";
  d.name = s.String("name").value_or(default_name);
  Locate(f + "name", s.At("name"));  // safe and unique: BuildModel

  // the aero database, loaded once per distinct file
  s.Require("aero");
  const std::string aero_name = *s.String("aero");
  const auto held = inputs_ ? inputs_->aero.find(aero_name) : std::map<std::string, AeroDatabase>::const_iterator{};
  const bool in_memory = inputs_ && held != inputs_->aero.end();
  std::string key;
  if (in_memory) {
    d.aero_path = aero_name;  // reported only
    key = "\n" + aero_name;  // apart from every path
  } else {
    d.aero_path = ExistingFile(s, "aero", aero_name);
    std::error_code ec;
    const std::string canon = std::filesystem::weakly_canonical(d.aero_path, ec).string();
    key = ec ? d.aero_path : canon;
  }
  if (auto it = aero_ids_.find(key); it != aero_ids_.end()) {
    d.aero = it->second;
  } else {
    sc_.databases.push_back(in_memory ? held->second : ReadAeroDatabase(d.aero_path));
    d.aero = static_cast<int>(sc_.databases.size()) - 1;
    aero_ids_.emplace(key, d.aero);
  }

  d.mass_kg = u_.mass * s.RequiredPositive("mass");
  s.Require("inertia");
  d.I_B = ReadInertia(s);
  for (double& e : d.I_B.m) e *= u_.inertia;
  Locate(f + "inertia", s.At(s.Has("products") ? "products" : "inertia"));  // physical: BuildModel
  if (s.Has("ref_area")) d.ref_area_m2 = u_.area * s.Positive("ref_area", 0.0);
  if (s.Has("ref_length")) d.ref_length_m = u_.length * s.Positive("ref_length", 0.0);
  // per-axis lengths (roll, pitch, yaw): moments and damping of each axis use its own
  if (const std::optional<Vec3d> l = s.Vector3("ref_lengths", "[roll, pitch, yaw] (e.g. [span, chord, span])")) {
    s.Forbid("ref_length", "give one reference length (ref_length) or one per axis (ref_lengths), not both");
    for (int k = 0; k < 3; ++k) {
      const double v = k == 0 ? l->x : k == 1 ? l->y : l->z;
      if (!(v > 0.0)) s.Fail("ref_lengths", "expected lengths > 0, got " + Num(v) + " (element " + std::to_string(k + 1) + ")");
    }
    d.ref_lengths_m = u_.length * *l;
  }
  d.cm_offset_B_m = u_.length * s.Vector3("cm_offset", "[x, y, z] (m)").value_or(Vec3d{0, 0, 0});
  if (s.Has("cd_3dof")) d.cd_3dof = s.NonNegative("cd_3dof", 0.0);
  sc_.debris.push_back(std::move(d));
}

// The 3x3 tensor as given: [Ixx, Iyy, Izz] with optional products, or a full
// array (whether it is physical is BuildModel's check).
Mat3d CaseParser::ReadInertia(const Section& s) {
  const toml::node* n = s.Get("inertia");
  const toml::array* a = n->as_array();
  const char* expected = "expected [Ixx, Iyy, Izz] or a 3x3 array [[Ixx, Ixy, Ixz], [..], [..]] (kg m^2)";
  if (!a || a->size() != 3) s.Fail("inertia", expected + (", got " + s.Shown(*n)));
  Mat3d I{{0, 0, 0, 0, 0, 0, 0, 0, 0}};
  if (a->get(0)->is_array()) {
    s.Forbid("products", "give products of inertia either in a 3x3 inertia or in products, not both");
    const std::vector<Vec3d> rows = *s.Vector3Rows("inertia", 3, expected);
    for (std::size_t i = 0; i < 3; ++i) {
      I.m[3 * i] = rows[i].x;
      I.m[3 * i + 1] = rows[i].y;
      I.m[3 * i + 2] = rows[i].z;
    }
  } else {
    const std::vector<double> v = *s.NumberArray("inertia");
    I.m[0] = v[0];
    I.m[4] = v[1];
    I.m[8] = v[2];
    if (const std::optional<Vec3d> p = s.Vector3("products", "[Ixy, Ixz, Iyz] (kg m^2)")) {
      SetProducts(&I, p->x, p->y, p->z);
    }
  }
  return I;
}

// [initial]
void CaseParser::ReadInitial(const Section& top) {
  const toml::table* t = top.Table("initial");
  if (!t) top.FailTable("missing required section [initial]");
  const Section s(src_, *t, "initial",
                  {"id", "debris", "position", "latitude_deg", "longitude_deg", "altitude", "velocity",
                   "velocity_ned", "euler_deg", "body_rates_deg", "body_rates_frame", "releases", "time", "frame"});
  InitialDefaults d;
  if (const std::optional<std::string> name = s.String("debris")) {
    d.debris_index = DebrisIndex(*name);
    if (d.debris_index < 0) s.Fail("debris", "no debris class named " + Quoted(*name) + "; defined: " + DebrisNames());
  }
  const bool geodetic = s.Has("latitude_deg") || s.Has("longitude_deg") || s.Has("altitude");
  if (geodetic || s.Has("velocity_ned") || s.Has("body_rates_frame")) {
    const char* key = geodetic ? (s.Has("latitude_deg") ? "latitude_deg" : s.Has("longitude_deg") ? "longitude_deg" : "altitude")
                               : s.Has("velocity_ned") ? "velocity_ned" : "body_rates_frame";
    if (!EarthOn()) s.Fail(key, "needs the Earth model ([earth] with model = \"wgs84\" or \"round\")");
  }
  if (geodetic) {
    s.Forbid("position", "give the position in W (position) or geodetic (latitude_deg, longitude_deg, altitude), not both");
    s.Forbid("releases", "a geodetic position is for a single release (a release CSV gives x, y, z in W)");
    if (!s.Has("altitude")) s.FailTable("missing required key \"initial.altitude\" (the height of the geodetic position)");
    Geodetic g = sc_.earth->anchor;
    if (s.Has("latitude_deg")) {
      const double lat = *s.Number("latitude_deg");
      if (!(std::fabs(lat) <= 90.0)) s.Fail("latitude_deg", "expected a latitude in [-90, 90] deg, got " + Num(lat));
      g.lat_rad = lat * kDegToRad;
    }
    if (s.Has("longitude_deg")) g.lon_rad = std::remainder(*s.Number("longitude_deg"), 360.0) * kDegToRad;
    g.h_m = u_.length * *s.Number("altitude");
    d.geodetic = g;  // placed in W by BuildModel
  } else if (const std::optional<Vec3d> p = s.Vector3("position", "[x, y, z] (m)")) {
    d.position = u_.length * *p;
  }
  d.velocity = u_.velocity * s.Vector3("velocity", "[vx, vy, vz] (m/s)").value_or(d.velocity);
  if (const std::optional<Vec3d> v = s.Vector3("velocity_ned", "[north, east, down] (velocity relative to the Earth)")) {
    s.Forbid("velocity", "give the velocity in W (velocity) or in local NED (velocity_ned), not both");
    s.Forbid("releases", "velocity_ned is for a single release (a release CSV gives vx, vy, vz in W)");
    d.velocity_ned = true;
    d.velocity = u_.velocity * *v;
  }
  d.euler_deg = s.Vector3("euler_deg", "[psi, theta, phi] (deg)").value_or(d.euler_deg);
  d.rates_deg = s.Vector3("body_rates_deg", "[p, q, r] (deg/s)").value_or(d.rates_deg);
  d.rates_relative_to_earth = s.Choice("body_rates_frame", {"inertial", "earth"}, 0) == 1;
  d.time_s = s.Number("time").value_or(0.0);  // seconds in either unit system
  Locate("releases[1].time", s.At("time"));
  d.frame = MotionKey(s, "frame");
  if (d.frame >= 0) {
    if (geodetic || d.velocity_ned || d.rates_relative_to_earth)
      s.Fail("frame", "a release in a moving frame gives its position, velocity and rates in that frame (not geodetic, "
                      "NED or Earth-relative)");
  }

  if (s.Has("releases")) {
    s.Forbid("id", "not used with releases (give ids in the CSV file's id column)");
    ReadReleaseCsv(d, ExistingFile(s, "releases", *s.String("releases")));
    return;
  }
  if (!d.position && !d.geodetic) s.FailTable("missing required key \"initial.position\" (or initial.releases, a CSV file)");
  const std::string id = s.String("id").value_or("1");
  Locate("releases[1].id", s.At("id"));  // a safe name: BuildModel
  sc_.releases.push_back(MakeRelease(id, d.debris_index, FileLoc{file_, s.TableLine()}, d));
}

void CaseParser::ReadReleaseCsv(const InitialDefaults& d, const std::string& path) {
  const CsvTable csv = CsvTable::Read(path);
  const std::vector<std::string> state_cols = {"x", "y", "z", "vx", "vy", "vz", "psi", "theta", "phi", "p", "q", "r", "t"};
  const std::vector<std::string> override_cols = {"mass", "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz", "ref_area",
                                                  "ref_length", "cm_x", "cm_y", "cm_z", "cd_3dof"};
  std::vector<std::string> allowed = {"id", "debris", "frame"};
  allowed.insert(allowed.end(), state_cols.begin(), state_cols.end());
  allowed.insert(allowed.end(), override_cols.begin(), override_cols.end());
  csv.CheckColumns(allowed);
  if (!d.position) {
    for (const char* k : {"x", "y", "z"}) {
      if (csv.Find(k) < 0) {
        csv.Fail(csv.header_line(), std::string("missing column '") + k +
                                        "' (and no initial.position to fall back on in " + file_ + ")");
      }
    }
  }
  if (csv.rows().empty()) csv.Fail(0, "no releases: expected at least one row after the header");
  auto col = [&](const char* name) { return csv.Find(name); };
  const int c_id = col("id"), c_debris = col("debris"), c_frame = col("frame");
  std::map<std::string, int> id_lines;
  for (std::size_t r = 0; r < csv.rows().size(); ++r) {
    const CsvTable::Row& row = csv.rows()[r];
    auto num = [&](const char* name) { return csv.Number(row, col(name)); };
    auto fail = [&](const std::string& m) { csv.Fail(row.line, m); };

    std::string id = c_id >= 0 ? row.fields[static_cast<std::size_t>(c_id)] : "";
    if (id.empty()) id = std::to_string(r + 1);
    if (!IsSafeName(id)) fail("invalid id '" + id + "': " + kSafeNameRule);
    if (const auto [it, fresh] = id_lines.emplace(id, row.line); !fresh) {
      fail("duplicate id '" + id + "' (first used on line " + std::to_string(it->second) + ")");
    }

    int deb_index = d.debris_index;
    if (c_debris >= 0 && !row.fields[static_cast<std::size_t>(c_debris)].empty()) {
      const std::string& name = row.fields[static_cast<std::size_t>(c_debris)];
      deb_index = DebrisIndex(name);
      if (deb_index < 0) fail("column 'debris': no debris class named '" + name + "'; defined: " + DebrisNames());
    }
    const DebrisClass& deb = sc_.debris[static_cast<std::size_t>(deb_index)];

    // state: the row's value, else [initial]'s
    const Vec3d p0 = d.position.value_or(Vec3d{kNaN, kNaN, kNaN});
    const double ul = u_.length, uv = u_.velocity;
    const Vec3d position{num("x") ? ul * *num("x") : p0.x, num("y") ? ul * *num("y") : p0.y,
                         num("z") ? ul * *num("z") : p0.z};
    if (!std::isfinite(position.x) || !std::isfinite(position.y) || !std::isfinite(position.z)) {
      fail("empty position field (and no initial.position to fall back on)");
    }
    InitialDefaults row_d = d;
    row_d.velocity = {num("vx") ? uv * *num("vx") : d.velocity.x, num("vy") ? uv * *num("vy") : d.velocity.y,
                      num("vz") ? uv * *num("vz") : d.velocity.z};
    row_d.euler_deg = {num("psi").value_or(d.euler_deg.x), num("theta").value_or(d.euler_deg.y),
                       num("phi").value_or(d.euler_deg.z)};
    row_d.rates_deg = {num("p").value_or(d.rates_deg.x), num("q").value_or(d.rates_deg.y),
                       num("r").value_or(d.rates_deg.z)};
    row_d.time_s = num("t").value_or(d.time_s);
    // frame: a [[motions]] name (the row's state is given in that moving frame), "world", or [initial]'s
    if (c_frame >= 0 && !row.fields[static_cast<std::size_t>(c_frame)].empty()) {
      const std::string& name = row.fields[static_cast<std::size_t>(c_frame)];
      row_d.frame = name == "world" ? -1 : MotionIndex(name);
      if (row_d.frame < 0 && name != "world") fail("column 'frame': no motion named '" + name + "' ([[motions]]), nor \"world\"");
    }

    row_d.position = position;
    Release rel = MakeRelease(id, deb_index, FileLoc{path, row.line}, row_d);
    // body: the row's overrides of the debris class's values (checked by BuildModel, at this row)
    const std::string f = "releases[" + std::to_string(sc_.releases.size() + 1) + "].";
    auto positive_in = [&](const char* name, double unit) {
      const std::optional<double> v = num(name);
      if (v && !(*v > 0.0)) fail(std::string("column '") + name + "': expected a number > 0, got " + Num(*v));
      return v ? std::optional<double>(unit * *v) : v;
    };
    rel.mass_kg = positive_in("mass", u_.mass);
    const double ui = u_.inertia;
    auto scaled = [](std::optional<double> v, double unit) { return v ? std::optional<double>(unit * *v) : v; };
    if (num("Ixx") || num("Iyy") || num("Izz") || num("Ixy") || num("Ixz") || num("Iyz")) {
      Mat3d I = deb.I_B;
      if (auto v = num("Ixx")) I.m[0] = ui * *v;
      if (auto v = num("Iyy")) I.m[4] = ui * *v;
      if (auto v = num("Izz")) I.m[8] = ui * *v;
      SetProducts(&I, scaled(num("Ixy"), ui), scaled(num("Ixz"), ui), scaled(num("Iyz"), ui));
      rel.I_B = I;
    }
    rel.ref_area_m2 = positive_in("ref_area", u_.area);
    rel.ref_length_m = positive_in("ref_length", u_.length);
    Locate(f + "ref_length", Origin{FileLoc{path, row.line}, "column 'ref_length'"});
    if (num("cm_x") || num("cm_y") || num("cm_z")) {
      rel.cm_offset_B_m = Vec3d{num("cm_x") ? ul * *num("cm_x") : deb.cm_offset_B_m.x,
                                num("cm_y") ? ul * *num("cm_y") : deb.cm_offset_B_m.y,
                                num("cm_z") ? ul * *num("cm_z") : deb.cm_offset_B_m.z};
    }
    Locate(f + "time", Origin{FileLoc{path, row.line}, "column 't'"});
    rel.cd_3dof = num("cd_3dof");
    if (rel.cd_3dof && !(*rel.cd_3dof >= 0.0)) fail("column 'cd_3dof': expected a number >= 0, got " + Num(*rel.cd_3dof));
    sc_.releases.push_back(std::move(rel));
  }
}

// One release of [initial] or of a CSV row (the body overrides of a row are set by the caller).
Release CaseParser::MakeRelease(const std::string& id, int debris_index, const FileLoc& where,
                                const InitialDefaults& d) const {
  Release r;
  r.id = id;
  r.debris = debris_index;
  r.where = where;
  if (d.position) r.position_W = *d.position;
  r.geodetic = d.geodetic;
  r.velocity = d.velocity;
  r.velocity_ned = d.velocity_ned;
  r.euler_deg = d.euler_deg;
  r.rates_degps = d.rates_deg;
  r.rates_relative_to_earth = d.rates_relative_to_earth;
  r.time_s = d.time_s;
  r.frame = d.frame;
  return r;
}

int CaseParser::DebrisIndex(const std::string& name) const {
  for (std::size_t i = 0; i < sc_.debris.size(); ++i) {
    if (sc_.debris[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::string CaseParser::DebrisNames() const {
  std::vector<std::string> names;
  for (const DebrisClass& d : sc_.debris) names.push_back(d.name);
  return JoinQuoted(names);
}

}  // namespace dtraj::case_io
