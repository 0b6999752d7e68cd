// Case file reader (docs/case_format.md): TOML in, a validated Case out.
//
// Every key is looked up through a Section that knows the keys its table may
// hold, so that a typo is an error at its line instead of a silently ignored
// setting, and every value error names the dotted key and the line.
#include "io/case_reader.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>

#include <toml++/toml.h>

#include "io/aero_db_io.hpp"
#include "io/csv_table.hpp"
#include "io/input_file.hpp"
#include "io/units.hpp"
#include "io/vtk_writers.hpp"
#include "kernel/euler.hpp"

namespace dtraj {
namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Defaults of the adaptive tolerances (docs/case_format.md, [integrator]).
constexpr double kDefaultAbsTol = 1e-6;
constexpr double kDefaultRelTol = 1e-6;

// Inertia checks: relative slack for symmetry of a given 3x3 tensor and for
// the triangle inequality of the principal moments. A flat plate satisfies
// the latter with equality, and inputs rounded to a few digits can miss it by
// round-off, so the slack is far above 1 ulp but far below any real error.
constexpr double kSymmetrySlack = 1e-9;
constexpr double kTriangleSlack = 1e-6;

// Largest ensemble: sample numbers stay exact in the summary's doubles.
constexpr double kMaxSamples = 9007199254740992.0;  // 2^53

std::string Num(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string Quoted(std::string_view s) { return "\"" + std::string(s) + "\""; }

// Why the corners lo, hi of a box are out of order ("y: 3 >= 1"), or "" when
// they are not: lo < hi on every axis, or lo <= hi when `allow_flat`.
std::string BoxCornersOutOfOrder(const Vec3d& lo, const Vec3d& hi, bool allow_flat) {
  const double l[3] = {lo.x, lo.y, lo.z}, h[3] = {hi.x, hi.y, hi.z};
  for (int k = 0; k < 3; ++k) {
    if (allow_flat ? !(l[k] <= h[k]) : !(l[k] < h[k])) {
      return std::string(1, "xyz"[k]) + ": " + Num(l[k]) + (allow_flat ? " > " : " >= ") + Num(h[k]);
    }
  }
  return "";
}

std::string JoinQuoted(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + Quoted(n);
  return s;
}

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

int LineOf(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

// The case file's path and text, by line: messages quote values as written.
struct CaseSource {
  std::string path;
  std::vector<std::string> lines;
  CaseSource(std::string p, std::string_view text) : path(std::move(p)) {
    for (std::size_t at = 0; at <= text.size();) {
      const std::size_t end = std::min(text.find('\n', at), text.size());
      lines.emplace_back(text.substr(at, end - at));
      at = end + 1;
    }
  }
};

// Longest value quoted in a message; longer ones are cut to this with "...".
constexpr std::size_t kShownChars = 40;

std::string Shortened(std::string s) {
  if (s.size() > kShownChars) s = s.substr(0, kShownChars - 3) + "...";
  return s;
}

// A string as a message quotes it: in double quotes, control bytes escaped, long ones cut.
std::string QuotedValue(std::string_view v) {
  std::string out;
  for (char ch : v) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return "\"" + Shortened(out) + "\"";
}

// What the file holds at `n`, for "expected X, got ...": a number, boolean or
// date as written (1e8 stays 1e8), a string quoted, an array as TOML prints
// it, shortened; a table by its kind.
std::string Got(const CaseSource& src, const toml::node& n) {
  if (n.is_table()) return "a table";
  if (const auto* str = n.as_string()) return QuotedValue(str->get());
  const toml::source_region& r = n.source();
  if (!n.is_array() && r.begin.line == r.end.line && r.begin.line >= 1 && r.begin.line <= src.lines.size() &&
      r.begin.column >= 1 && r.end.column > r.begin.column) {
    const std::string& line = src.lines[r.begin.line - 1];
    const std::size_t from = r.begin.column - 1, to = r.end.column - 1;
    if (to <= line.size()) return Shortened(line.substr(from, to - from));
  }
  std::ostringstream os;
  n.visit([&](const auto& v) { os << v; });
  return Shortened(os.str());
}

// Ids and case names become file names: keep them portable and harmless.
bool IsSafeName(std::string_view s) {
  if (s.empty() || s.size() > 100 || s.front() == '.' || s.front() == '-') return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == '.' || c == '+';
  });
}
constexpr const char* kSafeNameRule =
    "use 1 to 100 letters, digits, '_', '-', '.' or '+', not starting with '.' or '-' (it names output files)";

// A TOML number (integer or float) as a double, if it is one.
std::optional<double> AsDouble(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) return f->get();
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

// --- inertia ---------------------------------------------------------------

double At(const Mat3d& A, int i, int j) { return A.m[3 * i + j]; }

// Eigenvalues of a symmetric 3x3 matrix, ascending (closed form, Smith 1961).
std::array<double, 3> SymmetricEigenvalues(const Mat3d& A) {
  const double p1 = At(A, 0, 1) * At(A, 0, 1) + At(A, 0, 2) * At(A, 0, 2) + At(A, 1, 2) * At(A, 1, 2);
  std::array<double, 3> e{};
  if (p1 == 0.0) {
    e = {At(A, 0, 0), At(A, 1, 1), At(A, 2, 2)};
  } else {
    const double q = (At(A, 0, 0) + At(A, 1, 1) + At(A, 2, 2)) / 3.0;
    const double d0 = At(A, 0, 0) - q, d1 = At(A, 1, 1) - q, d2 = At(A, 2, 2) - q;
    const double p = std::sqrt((d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * p1) / 6.0);
    // B = (A - q I) / p; r = det(B) / 2
    const double b00 = d0 / p, b11 = d1 / p, b22 = d2 / p;
    const double b01 = At(A, 0, 1) / p, b02 = At(A, 0, 2) / p, b12 = At(A, 1, 2) / p;
    const double det = b00 * (b11 * b22 - b12 * b12) - b01 * (b01 * b22 - b12 * b02) + b02 * (b01 * b12 - b11 * b02);
    const double r = std::clamp(det / 2.0, -1.0, 1.0);
    const double phi = std::acos(r) / 3.0;
    const double big = q + 2.0 * p * std::cos(phi);
    const double small = q + 2.0 * p * std::cos(phi + 2.0 * kPi / 3.0);
    e = {small, 3.0 * q - big - small, big};
  }
  std::sort(e.begin(), e.end());
  return e;
}

// Empty if I is a physical inertia tensor, else what is wrong with it.
// Symmetrises I in place (within the slack).
std::string CheckInertia(Mat3d* I) {
  double scale = 0.0;
  for (double v : I->m) scale = std::max(scale, std::fabs(v));
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      const double a = At(*I, i, j), b = At(*I, j, i);
      if (std::fabs(a - b) > kSymmetrySlack * scale) {
        return "the inertia tensor is not symmetric (I[" + std::to_string(i + 1) + "][" + std::to_string(j + 1) +
               "] = " + Num(a) + " but I[" + std::to_string(j + 1) + "][" + std::to_string(i + 1) + "] = " + Num(b) +
               ")";
      }
      const double mean = 0.5 * (a + b);
      I->m[3 * i + j] = I->m[3 * j + i] = mean;
    }
  }
  const std::array<double, 3> e = SymmetricEigenvalues(*I);
  const std::string moments = "principal moments " + Num(e[0]) + ", " + Num(e[1]) + ", " + Num(e[2]) + " kg m^2";
  if (!(e[0] > 0.0)) return "the inertia tensor is not positive definite (" + moments + ")";
  if (e[2] > (e[0] + e[1]) * (1.0 + kTriangleSlack)) {
    return "the inertia tensor violates the triangle inequality (" + moments +
           ": the largest exceeds the sum of the other two, which no rigid body can have)";
  }
  return "";
}

bool IsDiagonal(const Mat3d& I) {
  return I.m[1] == 0.0 && I.m[2] == 0.0 && I.m[3] == 0.0 && I.m[5] == 0.0 && I.m[6] == 0.0 && I.m[7] == 0.0;
}

// Products of inertia Ixy = int x y dm etc. enter the tensor negated.
void SetProducts(Mat3d* I, std::optional<double> ixy, std::optional<double> ixz, std::optional<double> iyz) {
  if (ixy) I->m[1] = I->m[3] = -*ixy;
  if (ixz) I->m[2] = I->m[6] = -*ixz;
  if (iyz) I->m[5] = I->m[7] = -*iyz;
}

// --- one TOML table ---------------------------------------------------------

// A table of the case with the keys it may hold. Construction rejects keys
// outside the list; the accessors check types and values.
class Section {
 public:
  Section(const CaseSource& src, const toml::table& t, std::string name, std::vector<std::string> allowed)
      : src_(src), file_(src.path), t_(t), name_(std::move(name)), allowed_(std::move(allowed)) {
    for (auto&& [k, v] : t_) {
      const std::string key(k.str());
      if (std::find(allowed_.begin(), allowed_.end(), key) == allowed_.end()) {
        const int line = k.source().begin.line > 0 ? static_cast<int>(k.source().begin.line) : LineOf(v);
        throw InputError(FileLoc{file_, line}, "unknown key " + Quoted(key) + " in " + Where() +
                                                   "; expected one of: " + Join(allowed_));
      }
    }
  }

  const std::string& name() const { return name_; }
  std::string Where() const { return name_.empty() ? std::string("the top level") : "[" + name_ + "]"; }
  std::string Key(std::string_view key) const {
    return name_.empty() ? std::string(key) : name_ + "." + std::string(key);
  }
  int TableLine() const { return LineOf(t_); }
  bool Has(std::string_view key) const { return t_.get(key) != nullptr; }
  const toml::node* Get(std::string_view key) const { return t_.get(key); }

  int Line(std::string_view key) const {
    if (const toml::node* n = t_.get(key)) return LineOf(*n);
    return TableLine();
  }
  [[noreturn]] void Fail(std::string_view key, const std::string& message) const {
    throw InputError(FileLoc{file_, Line(key)}, Key(key) + ": " + message);
  }
  [[noreturn]] void FailTable(const std::string& message) const {
    // the top level is the file as a whole
    if (name_.empty()) throw InputError(FileLoc{file_, 0}, message);
    throw InputError(FileLoc{file_, TableLine()}, Where() + ": " + message);
  }
  void Forbid(std::string_view key, const std::string& why) const {
    if (Has(key)) Fail(key, why);
  }
  void Require(std::string_view key) const {
    if (!Has(key)) FailTable("missing required key " + Quoted(Key(key)));
  }

  std::optional<double> Number(std::string_view key) const {
    const toml::node* n = Get(key);
    if (!n) return std::nullopt;
    return NumberOf(*n, key, "a number");
  }
  double Number(std::string_view key, double def) const { return Number(key).value_or(def); }
  double Positive(std::string_view key, double def) const {
    const double v = Number(key, def);
    if (!(v > 0.0)) Fail(key, "expected a number > 0, got " + Num(v));
    return v;
  }
  double NonNegative(std::string_view key, double def) const {
    const double v = Number(key, def);
    if (!(v >= 0.0)) Fail(key, "expected a number >= 0, got " + Num(v));
    return v;
  }
  double RequiredPositive(std::string_view key) const {
    Require(key);
    return Positive(key, 0.0);
  }

  std::optional<long long> Integer(std::string_view key) const {
    const toml::node* n = Get(key);
    if (!n) return std::nullopt;
    if (const auto* i = n->as_integer()) return i->get();
    Fail(key, std::string("expected an integer, got ") + Shown(*n));
  }

  bool Bool(std::string_view key, bool def) const {
    const toml::node* n = Get(key);
    if (!n) return def;
    if (const auto* b = n->as_boolean()) return b->get();
    Fail(key, std::string("expected true or false, got ") + Shown(*n));
  }

  std::optional<std::string> String(std::string_view key) const {
    const toml::node* n = Get(key);
    if (!n) return std::nullopt;
    if (const auto* s = n->as_string()) return s->get();
    Fail(key, std::string("expected a string, got ") + Shown(*n));
  }

  // Index of the value among `choices`, or `def` when the key is absent.
  int Choice(std::string_view key, const std::vector<std::string>& choices, int def) const {
    const std::optional<std::string> s = String(key);
    if (!s) return def;
    for (std::size_t i = 0; i < choices.size(); ++i) {
      if (*s == choices[i]) return static_cast<int>(i);
    }
    Fail(key, "unknown value " + QuotedValue(*s) + "; expected one of " + JoinQuoted(choices));
  }

  std::optional<std::vector<double>> NumberArray(std::string_view key) const {
    const toml::node* n = Get(key);
    if (!n) return std::nullopt;
    const toml::array* a = n->as_array();
    if (!a) Fail(key, std::string("expected an array of numbers, got ") + Shown(*n));
    std::vector<double> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      out.push_back(NumberOf(*a->get(i), key, "a number", static_cast<int>(i) + 1));
    }
    return out;
  }

  std::optional<Vec3d> Vector3(std::string_view key, const char* what = "[x, y, z]") const {
    const std::optional<std::vector<double>> v = NumberArray(key);
    if (!v) return std::nullopt;
    if (v->size() != 3) {
      Fail(key, std::string("expected an array of 3 numbers ") + what + ", got " + std::to_string(v->size()) + ": " +
                    Shown(*Get(key)));
    }
    return Vec3d{(*v)[0], (*v)[1], (*v)[2]};
  }

  // `rows` arrays of 3 numbers, [[x, y, z], ...]; `expected` is the whole message of a wrong shape.
  std::optional<std::vector<Vec3d>> Vector3Rows(std::string_view key, std::size_t rows, const std::string& expected) const {
    const toml::node* n = Get(key);
    if (!n) return std::nullopt;
    const toml::array* a = n->as_array();
    if (!a || a->size() != rows) Fail(key, expected + ", got " + Shown(*n));
    std::vector<Vec3d> out;
    for (std::size_t i = 0; i < rows; ++i) {
      const toml::array* row = a->get(i)->as_array();
      if (!row || row->size() != 3) Fail(key, expected + ", got " + Shown(*n));
      double v[3];
      for (std::size_t j = 0; j < 3; ++j) v[j] = NumberOf(*row->get(j), key, "a number", static_cast<int>(3 * i + j + 1));
      out.push_back({v[0], v[1], v[2]});
    }
    return out;
  }

  const toml::table* Table(std::string_view key) const {
    const toml::node* n = Get(key);
    if (!n) return nullptr;
    if (const toml::table* t = n->as_table()) return t;
    Fail(key, std::string("expected a table, got ") + Shown(*n));
  }

  // A finite number at `n` (element `index` of the key's array when > 0).
  double NumberOf(const toml::node& n, std::string_view key, const char* what, int index = 0) const {
    const std::string elem = index > 0 ? " (element " + std::to_string(index) + ")" : "";
    const std::optional<double> v = AsDouble(n);
    if (!v) {
      throw InputError(FileLoc{file_, LineOf(n)},
                       Key(key) + elem + ": expected " + what + ", got " + Shown(n));
    }
    if (!std::isfinite(*v)) {
      throw InputError(FileLoc{file_, LineOf(n)},
                       Key(key) + elem + ": expected a finite number, got " + Num(*v));
    }
    return *v;
  }

  // the value at `n` as a message quotes it
  std::string Shown(const toml::node& n) const { return Got(src_, n); }

 private:
  const CaseSource& src_;
  const std::string& file_;
  const toml::table& t_;
  std::string name_;
  std::vector<std::string> allowed_;
};

// --- the whole case ----------------------------------------------------------

// Per-release values before they become a BodyInit: the fallbacks of a CSV
// row and the values of a single [initial] release.
struct InitialDefaults {
  std::optional<Vec3d> position;
  Vec3d velocity{0, 0, 0};
  Vec3d euler_deg{0, 0, 0};  // psi, theta, phi
  Vec3d rates_deg{0, 0, 0};  // p, q, r
  int debris_index = 0;
  bool velocity_ned = false;             // velocity is Earth-relative NED at the position (Earth model)
  bool rates_relative_to_earth = false;  // rates_deg are of B relative to the Earth (else to inertial space)
};

class CaseParser {
 public:
  CaseParser(const std::string& path, std::string_view text) : src_(path, text), file_(src_.path) {
    const fs::path p(path);
    dir_ = p.parent_path();
    c_.path = path;
  }

  Case Run(const toml::table& root) {
    Section top(src_, root, "",
                {"units", "name", "description", "debris", "earth", "environment", "integrator", "aero", "initial",
                 "end", "monte_carlo", "dispersions", "output", "field", "surfaces", "statistics"});
    ReadUnits(top);
    c_.name = top.String("name").value_or(fs::path(file_).stem().string());
    if (!IsSafeName(c_.name)) {
      if (top.Has("name")) top.Fail("name", "invalid case name " + Quoted(c_.name) + ": " + kSafeNameRule);
      throw InputError(FileLoc{file_, 0}, "the file name gives the invalid case name " + Quoted(c_.name) +
                                              ": set a top-level name (" + kSafeNameRule + ")");
    }
    top.String("description");

    ReadEarth(top);
    ReadEnvironment(top);
    ReadIntegrator(top);
    ReadAero(top);
    ReadEnd(top);
    ReadDebris(top, root);
    ReadInitial(top);
    ReadMonteCarlo(top);
    ReadDispersions(top);
    ReadOutput(top);
    ReadField(top);
    ReadSurfaces(top, root);
    ReadStatistics(top);

    // the diagonal fast path only if every body a sample can fly has a diagonal tensor
    // (the dispersions' scale factors keep it so)
    bool diagonal = true;
    for (const ReleaseSpec& r : c_.releases) diagonal = diagonal && IsDiagonal(r.init.params.I_B);
    for (int d : c_.dispersions.debris_classes) {
      diagonal = diagonal && IsDiagonal(c_.debris[static_cast<std::size_t>(d)].I_B);
    }
    c_.model.dynamics.inertia_diagonal = diagonal;
    return std::move(c_);
  }

 private:
  std::string Shown(const toml::node& n) const { return Got(src_, n); }

  fs::path Resolve(const std::string& rel) const { return (dir_ / fs::path(rel)).lexically_normal(); }

  // A file named by `key`, resolved against the case folder; must exist.
  std::string ExistingFile(const Section& s, std::string_view key, const std::string& rel) const {
    if (rel.empty()) s.Fail(key, "expected a file name, got an empty string");
    const fs::path p = Resolve(rel);
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) {
      s.Fail(key, "file " + Quoted(rel) + " not found (looked for " + Quoted(p.string()) +
                      "; paths are relative to the case file's folder)");
    }
    return p.string();
  }

  // units = "SI" | "US": every dimensional value of the case (and of its
  // release and wind CSV files) is in these units, converted to SI here with
  // the factors of io/units.hpp; the outputs are written in them too.
  void ReadUnits(const Section& top) {
    const std::optional<std::string> units = top.String("units");
    if (!units || *units == "SI") return;
    if (*units != "US") top.Fail("units", "unknown value " + QuotedValue(*units) + "; expected \"SI\" or \"US\"");
    u_ = UnitsOf(UnitSystem::kUS);
    c_.units = UnitSystem::kUS;
  }

  // A dimensional value in the case's units, as SI: `unit` times the file's
  // value, or the SI default `def` itself when the key is absent.
  static double PositiveIn(const Section& s, std::string_view key, double def, double unit) {
    return s.Has(key) ? unit * s.Positive(key, def) : def;
  }
  static double NonNegativeIn(const Section& s, std::string_view key, double def, double unit) {
    return s.Has(key) ? unit * s.NonNegative(key, def) : def;
  }
  static double NumberIn(const Section& s, std::string_view key, double def, double unit) {
    return s.Has(key) ? unit * s.Number(key, def) : def;
  }

  // [earth]: the optional Earth model (kernel/earth.hpp), default the flat Earth.
  void ReadEarth(const Section& top) {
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
    try {
      c_.model.env.earth = MakeEarthModel(spec);
    } catch (const std::invalid_argument& e) {
      s.FailTable(e.what());
    }
  }

  // [environment], [environment.wind], [environment.gravity]
  void ReadEnvironment(const Section& top) {
    Environment& env = c_.model.env;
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
    if (env.earth.on) {
      s.Forbid("origin_altitude", "not used with the Earth model (the world origin is [earth]'s anchor: height)");
      s.Forbid("gravity", "not used with the Earth model ([earth] gravity = \"j2\" or \"inverse_square\")");
    }
    env.origin_altitude_m = u_.length * s.Number("origin_altitude", 0.0);
    ReadGravity(s);
    ReadWind(s);
  }

  void ReadGravity(const Section& env_s) {
    GravityModel& g = c_.model.env.gravity;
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

  void ReadWind(const Section& env_s) {
    WindModel& w = c_.model.env.wind;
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
    if (ned && !c_.model.env.earth.on) {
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

  void ReadWindTable(const Section& s, WindModel* w) {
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
  void ReadIntegrator(const Section& top) {
    IntegratorSettings& in = c_.model.integrator;
    const toml::table* t = top.Table("integrator");
    const toml::table empty;
    const Section s(src_, t ? *t : empty, "integrator",
                    {"method", "dof", "dt", "dt_min", "dt_max", "safety", "min_factor", "max_factor", "abs_tol",
                     "rel_tol", "steps_per_cell", "wall_steps"});
    in.method = static_cast<Method>(s.Choice("method", {"rk4", "rk4_doubling", "dopri54"}, 0));
    const std::optional<long long> dof = s.Integer("dof");
    if (dof && *dof != 6 && *dof != 3) s.Fail("dof", "expected 6 or 3, got " + std::to_string(*dof));
    c_.model.dynamics.dof = dof.value_or(6) == 3 ? Dof::k3 : Dof::k6;
    in.dt_s = s.Positive("dt", in.dt_s);

    const bool adaptive = in.method != Method::kRk4;
    if (!adaptive) {
      for (const char* k : {"dt_min", "dt_max", "safety", "min_factor", "max_factor", "abs_tol", "rel_tol"}) {
        s.Forbid(k, "has no effect with method = \"rk4\" (fixed step); use \"rk4_doubling\" or \"dopri54\"");
      }
    }
    in.dt_min_s = s.Positive("dt_min", in.dt_min_s);
    in.dt_max_s = s.Positive("dt_max", in.dt_max_s);
    if (!(in.dt_min_s <= in.dt_max_s)) {
      s.Fail(s.Has("dt_min") ? "dt_min" : "dt_max",
             "expected dt_min <= dt_max, got dt_min = " + Num(in.dt_min_s) + " and dt_max = " + Num(in.dt_max_s));
    }
    in.safety = s.Positive("safety", in.safety);
    if (in.safety > 1.0) s.Fail("safety", "expected a number in (0, 1], got " + Num(in.safety));
    in.min_factor = s.Positive("min_factor", in.min_factor);
    if (in.min_factor > 1.0) s.Fail("min_factor", "expected a number in (0, 1], got " + Num(in.min_factor));
    in.max_factor = s.Positive("max_factor", in.max_factor);
    if (in.max_factor < 1.0) s.Fail("max_factor", "expected a number >= 1, got " + Num(in.max_factor));
    ReadTolerances(s, "abs_tol", kDefaultAbsTol, false, in.tol.abs);
    ReadTolerances(s, "rel_tol", kDefaultRelTol, true, in.tol.rel);
    // absolute tolerances of positions and velocities are in the case's units (given ones only)
    if (s.Has("abs_tol")) {
      for (int i = BodyState<double>::kPos; i < BodyState<double>::kPos + 3; ++i) in.tol.abs[i] *= u_.length;
      for (int i = BodyState<double>::kVel; i < BodyState<double>::kVel + 3; ++i) in.tol.abs[i] *= u_.velocity;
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
  void ReadTolerances(const Section& s, std::string_view key, double def, bool zero_ok, double* out) {
    std::fill(out, out + BodyState<double>::kSize, def);
    const toml::node* n = s.Get(key);
    if (!n) return;
    const std::string rule = zero_ok ? ">= 0" : "> 0";
    auto check = [&](const Section& where, std::string_view k, double v) {
      if (!(zero_ok ? v >= 0.0 : v > 0.0)) where.Fail(k, "expected a number " + rule + ", got " + Num(v));
    };
    if (const toml::table* t = n->as_table()) {
      const Section g(src_, *t, s.Key(key), {"position", "velocity", "attitude", "rate"});
      const struct {
        const char* name;
        int first, count;
      } groups[] = {{"position", BodyState<double>::kPos, 3},
                    {"velocity", BodyState<double>::kVel, 3},
                    {"attitude", BodyState<double>::kQuat, 4},
                    {"rate", BodyState<double>::kRate, 3}};
      for (const auto& grp : groups) {
        const double v = g.Number(grp.name, def);
        check(g, grp.name, v);
        std::fill(out + grp.first, out + grp.first + grp.count, v);
      }
      return;
    }
    if (!AsDouble(*n)) {
      s.Fail(key, std::string("expected a number or a table {position, velocity, attitude, rate}, got ") +
                      Shown(*n));
    }
    const double v = s.Number(key, def);
    check(s, key, v);
    std::fill(out, out + BodyState<double>::kSize, v);
  }

  // [aero]
  void ReadAero(const Section& top) {
    AeroSettings& a = c_.model.dynamics.aero;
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
  void ReadEnd(const Section& top) {
    EndConditions& e = c_.model.end;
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
      const std::string why = BoxCornersOutOfOrder(e.box_min_W, e.box_max_W, false);
      if (!why.empty()) s.Fail("box_max", "expected box_min < box_max in every component, but " + why);
    }
    // a whole number, also as a float (people write 1e8)
    if (const std::optional<double> m = s.Number("max_steps")) {
      if (!(*m >= 1.0) || std::floor(*m) != *m) s.Fail("max_steps", "expected a whole number >= 1, got " + Num(*m));
      e.max_steps = *m;
    }
    e.event_tolerance_m = PositiveIn(s, "event_tolerance", e.event_tolerance_m, u_.length);
  }

  // [debris] or [[debris]]
  void ReadDebris(const Section& top, const toml::table& root) {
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

  static std::vector<std::string> DebrisKeys() {
    return {"name", "aero", "mass", "inertia", "products", "ref_area", "ref_length", "ref_lengths", "cm_offset",
            "cd_3dof"};
  }

  void ReadOneDebris(const Section& s, const std::string& default_name) {
    DebrisSpec d;
    d.name = s.String("name").value_or(default_name);
    if (!IsSafeName(d.name)) s.Fail("name", "invalid debris name " + Quoted(d.name) + ": " + kSafeNameRule);
    for (const DebrisSpec& o : c_.debris) {
      if (o.name == d.name) s.Fail("name", "a debris class named " + Quoted(d.name) + " already exists");
    }

    // the aero database, loaded once per distinct file
    s.Require("aero");
    d.aero_path = ExistingFile(s, "aero", *s.String("aero"));
    std::error_code ec;
    const std::string canon = fs::weakly_canonical(d.aero_path, ec).string();
    const std::string key = ec ? d.aero_path : canon;
    if (auto it = aero_ids_.find(key); it != aero_ids_.end()) {
      d.aero_id = it->second;
    } else {
      c_.databases.push_back(ReadAeroDatabase(d.aero_path));
      d.aero_id = c_.model.tables.Add(c_.databases.back());
      aero_ids_.emplace(key, d.aero_id);
    }
    const AeroDatabase& db = c_.databases[static_cast<std::size_t>(d.aero_id)];

    d.mass_kg = u_.mass * s.RequiredPositive("mass");
    s.Require("inertia");
    d.I_B = ReadInertia(s);
    for (double& e : d.I_B.m) e *= u_.inertia;
    d.ref_area_m2 = PositiveIn(s, "ref_area", db.ref_area_m2, u_.area);
    d.ref_length_m = PositiveIn(s, "ref_length", db.ref_length_m, u_.length);
    d.ref_lengths_m = {d.ref_length_m, d.ref_length_m, d.ref_length_m};
    // per-axis lengths (roll, pitch, yaw): moments and damping of each axis use its own
    if (const std::optional<Vec3d> l = s.Vector3("ref_lengths", "[roll, pitch, yaw] (e.g. [span, chord, span])")) {
      s.Forbid("ref_length", "give one reference length (ref_length) or one per axis (ref_lengths), not both");
      for (int k = 0; k < 3; ++k) {
        const double v = k == 0 ? l->x : k == 1 ? l->y : l->z;
        if (!(v > 0.0)) s.Fail("ref_lengths", "expected lengths > 0, got " + Num(v) + " (element " + std::to_string(k + 1) + ")");
      }
      d.ref_lengths_m = u_.length * *l;
      d.ref_length_m = d.ref_lengths_m.y;  // L: the pitch length (unused by the moments then)
      if (!(l->x == l->y && l->y == l->z)) c_.model.dynamics.aero.axis_lengths = true;
    }
    d.cm_offset_B_m = u_.length * s.Vector3("cm_offset", "[x, y, z] (m)").value_or(Vec3d{0, 0, 0});
    d.cd_3dof = s.Has("cd_3dof") ? s.NonNegative("cd_3dof", 0.0) : kNaN;
    c_.debris.push_back(std::move(d));
  }

  Mat3d ReadInertia(const Section& s) {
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
    const std::string why = CheckInertia(&I);
    if (!why.empty()) s.Fail(s.Has("products") ? "products" : "inertia", why);
    return I;
  }

  // [initial]
  void ReadInitial(const Section& top) {
    const toml::table* t = top.Table("initial");
    if (!t) top.FailTable("missing required section [initial]");
    const Section s(src_, *t, "initial",
                    {"id", "debris", "position", "latitude_deg", "longitude_deg", "altitude", "velocity",
                     "velocity_ned", "euler_deg", "body_rates_deg", "body_rates_frame", "releases"});
    InitialDefaults d;
    if (const std::optional<std::string> name = s.String("debris")) {
      d.debris_index = DebrisIndex(*name);
      if (d.debris_index < 0) s.Fail("debris", "no debris class named " + Quoted(*name) + "; defined: " + DebrisNames());
    }
    const EarthModel& earth = c_.model.env.earth;
    const bool geodetic = s.Has("latitude_deg") || s.Has("longitude_deg") || s.Has("altitude");
    if (geodetic || s.Has("velocity_ned") || s.Has("body_rates_frame")) {
      const char* key = geodetic ? (s.Has("latitude_deg") ? "latitude_deg" : s.Has("longitude_deg") ? "longitude_deg" : "altitude")
                                 : s.Has("velocity_ned") ? "velocity_ned" : "body_rates_frame";
      if (!earth.on) s.Fail(key, "needs the Earth model ([earth] with model = \"wgs84\" or \"round\")");
    }
    if (geodetic) {
      s.Forbid("position", "give the position in W (position) or geodetic (latitude_deg, longitude_deg, altitude), not both");
      s.Forbid("releases", "a geodetic position is for a single release (a release CSV gives x, y, z in W)");
      if (!s.Has("altitude")) s.FailTable("missing required key \"initial.altitude\" (the height of the geodetic position)");
      Geodetic g = earth.spec.anchor;
      if (s.Has("latitude_deg")) {
        const double lat = *s.Number("latitude_deg");
        if (!(std::fabs(lat) <= 90.0)) s.Fail("latitude_deg", "expected a latitude in [-90, 90] deg, got " + Num(lat));
        g.lat_rad = lat * kDegToRad;
      }
      if (s.Has("longitude_deg")) g.lon_rad = std::remainder(*s.Number("longitude_deg"), 360.0) * kDegToRad;
      g.h_m = u_.length * *s.Number("altitude");
      d.position = WorldFromGeodetic(earth, g);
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

    if (s.Has("releases")) {
      s.Forbid("id", "not used with releases (give ids in the CSV file's id column)");
      ReadReleaseCsv(d, ExistingFile(s, "releases", *s.String("releases")));
      return;
    }
    if (!d.position) s.FailTable("missing required key \"initial.position\" (or initial.releases, a CSV file)");
    const std::string id = s.String("id").value_or("1");
    if (!IsSafeName(id)) s.Fail("id", "invalid id " + Quoted(id) + ": " + kSafeNameRule);
    const DebrisSpec& deb = c_.debris[static_cast<std::size_t>(d.debris_index)];
    AddRelease(id, d.debris_index, FileLoc{file_, s.TableLine()}, *d.position, d, deb.mass_kg, deb.I_B,
               deb.ref_area_m2, deb.ref_length_m, deb.ref_lengths_m, deb.cm_offset_B_m, deb.cd_3dof);
  }

  void ReadReleaseCsv(const InitialDefaults& d, const std::string& path) {
    const CsvTable csv = CsvTable::Read(path);
    const std::vector<std::string> state_cols = {"x", "y", "z", "vx", "vy", "vz", "psi", "theta", "phi", "p", "q", "r"};
    const std::vector<std::string> override_cols = {"mass", "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz", "ref_area",
                                                    "ref_length", "cm_x", "cm_y", "cm_z", "cd_3dof"};
    std::vector<std::string> allowed = {"id", "debris"};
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
    const int c_id = col("id"), c_debris = col("debris");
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
      const DebrisSpec& deb = c_.debris[static_cast<std::size_t>(deb_index)];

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

      // body: the row's overrides, else the debris class's values
      auto positive = [&](const char* name, double def) {
        const std::optional<double> v = num(name);
        if (v && !(*v > 0.0)) fail(std::string("column '") + name + "': expected a number > 0, got " + Num(*v));
        return v.value_or(def);
      };
      auto positive_in = [&](const char* name, double def, double unit) {
        return num(name) ? unit * positive(name, def) : def;
      };
      const double mass = positive_in("mass", deb.mass_kg, u_.mass);
      Mat3d I = deb.I_B;
      const double ui = u_.inertia;
      auto scaled = [](std::optional<double> v, double unit) { return v ? std::optional<double>(unit * *v) : v; };
      if (auto v = num("Ixx")) I.m[0] = ui * *v;
      if (auto v = num("Iyy")) I.m[4] = ui * *v;
      if (auto v = num("Izz")) I.m[8] = ui * *v;
      SetProducts(&I, scaled(num("Ixy"), ui), scaled(num("Ixz"), ui), scaled(num("Iyz"), ui));
      if (const std::string why = CheckInertia(&I); !why.empty()) fail(why);
      const double area = positive_in("ref_area", deb.ref_area_m2, u_.area);
      if (num("ref_length") && deb.axis_lengths())
        fail("column 'ref_length': debris class '" + deb.name + "' has per-axis ref_lengths, which one length cannot override");
      const double length = positive_in("ref_length", deb.ref_length_m, u_.length);
      const Vec3d cm{num("cm_x") ? ul * *num("cm_x") : deb.cm_offset_B_m.x,
                     num("cm_y") ? ul * *num("cm_y") : deb.cm_offset_B_m.y,
                     num("cm_z") ? ul * *num("cm_z") : deb.cm_offset_B_m.z};
      const std::optional<double> cd = num("cd_3dof");
      if (cd && !(*cd >= 0.0)) fail("column 'cd_3dof': expected a number >= 0, got " + Num(*cd));
      const Vec3d lengths = deb.axis_lengths() ? deb.ref_lengths_m : Vec3d{length, length, length};
      AddRelease(id, deb_index, FileLoc{path, row.line}, position, row_d, mass, I, area, length, lengths, cm,
                 cd.value_or(deb.cd_3dof));
    }
  }

  void AddRelease(const std::string& id, int debris_index, const FileLoc& where, const Vec3d& position,
                  const InitialDefaults& d, double mass_kg, const Mat3d& I_B, double area_m2, double length_m,
                  const Vec3d& lengths_m, const Vec3d& cm_offset_B_m, double cd_3dof) {
    const Environment& env = c_.model.env;
    const EndConditions& end = c_.model.end;
    // a release that would end before it starts is a mistake in the input; one
    // on the ground within the event tolerance (the round-off of a geodetic
    // altitude of 0) may fly off it, as InitLane lets it
    if (end.ground) {
      const double h = Altitude(env, position);
      if (h < end.ground_altitude_m - end.event_tolerance_m) {
        throw InputError(where, "release '" + id + "' starts below the ground: altitude " + Num(h / u_.length) +
                                    " " + u_.length_text + " < end.ground_altitude = " +
                                    Num(end.ground_altitude_m / u_.length) + " " + u_.length_text);
      }
    }
    if (end.box) {
      const Vec3d& lo = end.box_min_W;
      const Vec3d& hi = end.box_max_W;
      if (position.x < lo.x || position.x > hi.x || position.y < lo.y || position.y > hi.y || position.z < lo.z ||
          position.z > hi.z) {
        throw InputError(where, "release '" + id + "' starts outside the box [end.box_min, end.box_max]");
      }
    }
    ReleaseSpec r;
    r.id = id;
    r.debris_index = debris_index;
    r.where = where;
    r.euler_deg = d.euler_deg;
    BodyState<double>& x = r.init.x0;
    x.set_p_W(position);
    // Euler angles relative to the level frame at the release: local NED with the Earth model
    const Quatd q_WL = LevelFrameAt(env, position);
    x.set_v_W(d.velocity_ned ? Rotate(ToMatrix(q_WL), d.velocity) : d.velocity);
    const Euler321 e{d.euler_deg.x * kDegToRad, d.euler_deg.y * kDegToRad, d.euler_deg.z * kDegToRad};
    x.set_q_WB(Normalized(q_WL * QuatFromEuler321(e)));
    // body rates of B relative to inertial space: w_B = w_rel + R_WB^T w_E for Earth-relative ones
    Vec3d w_B = kDegToRad * d.rates_deg;
    if (d.rates_relative_to_earth) w_B = w_B + RotateInv(ToMatrix(x.q_WB()), EarthRateW(env.earth));
    x.set_w_B(w_B);
    r.init.t0_s = 0.0;
    const int aero_id = c_.debris[static_cast<std::size_t>(debris_index)].aero_id;
    // BodyParams holds the reference point seen from the CM: the negated offset
    r.init.params = MakeBodyParams(mass_kg, I_B, area_m2, length_m, -cm_offset_B_m, aero_id, cd_3dof);
    r.init.params.ref_lengths_B = lengths_m;
    c_.releases.push_back(std::move(r));
  }

  // [output]
  // [[surfaces]]: the facility; built here so that its errors are load-time errors.
  void ReadSurfaces(const Section& top, const toml::table& root) {
    const toml::node* n = root.get("surfaces");
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a || !a->is_array_of_tables() || a->empty())
      top.Fail("surfaces", std::string("expected [[surfaces]] tables, got ") + Shown(*n));
    for (std::size_t i = 0; i < a->size(); ++i) {
      const Section s(src_, *a->get(i)->as_table(), "surfaces[" + std::to_string(i + 1) + "]",
                      {"name", "mesh", "grid_boundary", "grid_wall", "role", "target_ends", "scale", "rotate_deg",
                       "translate", "rebound"});
      SurfaceSpec spec;
      spec.where = FileLoc{file_, s.TableLine()};
      spec.name = s.String("name").value_or("surface" + std::to_string(i + 1));
      for (const SurfaceSpec& other : c_.surface_specs)
        if (other.name == spec.name) s.Fail("name", "surface name " + Quoted(spec.name) + " is used twice");
      const int sources = int(s.Has("mesh")) + int(s.Has("grid_boundary")) + int(s.Has("grid_wall"));
      if (sources != 1) s.FailTable("expected exactly one of mesh, grid_boundary, grid_wall");
      if (s.Has("mesh")) {
        spec.source = SurfaceSource::kMeshFile;
        spec.mesh = ExistingFile(s, "mesh", *s.String("mesh"));
        // mesh units -> the case's length unit -> m
        spec.scale = u_.length * s.Positive("scale", 1.0);
        spec.rotate_deg = s.Vector3("rotate_deg", "[yaw, pitch, roll] (deg)").value_or(Vec3d{0, 0, 0});
        spec.translate_W = u_.length * s.Vector3("translate", "[x, y, z] (m)").value_or(Vec3d{0, 0, 0});
      } else {
        for (const char* k : {"scale", "rotate_deg", "translate"})
          s.Forbid(k, "only used with mesh (grid surfaces are placed as the [field] is)");
        if (s.Has("grid_boundary")) {
          spec.source = SurfaceSource::kLociBoundary;
          spec.boundary = *s.String("grid_boundary");
        } else {
          spec.source = SurfaceSource::kPlot3dWall;
          const toml::table* w = s.Table("grid_wall");
          if (!w) s.Fail("grid_wall", "expected a table { block = B, axis = \"i\"|\"j\"|\"k\", index = N }");
          const Section g(src_, *w, s.Key("grid_wall"), {"block", "axis", "index"});
          const long long block = g.Integer("block").value_or(1);
          if (block < 1) g.Fail("block", "expected a block number >= 1, got " + std::to_string(block));
          spec.block = static_cast<int>(block - 1);
          spec.axis = "ijk"[g.Choice("axis", {"i", "j", "k"}, 2)];
          const long long index = g.Integer("index").value_or(0);
          if (index < -1 || index > std::numeric_limits<int>::max())
            g.Fail("index", "expected a plane index >= 0 (or -1: the last), got " + std::to_string(index));
          spec.index = static_cast<int>(index);
        }
      }
      const int role = s.Choice("role", {"rebound", "absorb", "target"}, 0);
      spec.behaviour.role = role == 0 ? SurfaceRole::kRebound : role == 1 ? SurfaceRole::kAbsorb : SurfaceRole::kTarget;
      if (spec.behaviour.role != SurfaceRole::kTarget) s.Forbid("target_ends", "only used with role = \"target\"");
      spec.behaviour.target_ends = s.Bool("target_ends", true);
      if (spec.behaviour.role != SurfaceRole::kRebound) s.Forbid("rebound", "only used with role = \"rebound\"");
      else spec.behaviour.rebound = ReadRebound(s);
      c_.surface_specs.push_back(std::move(spec));
    }
    LoadedFacility loaded = LoadFacility(c_.surface_specs, c_.field_spec ? &*c_.field_spec : nullptr);
    c_.facility = std::move(loaded.facility);
    c_.model.env.surfaces = c_.facility.get();
    c_.warnings.insert(c_.warnings.end(), loaded.warnings.begin(), loaded.warnings.end());
  }

  // [surfaces.rebound]: the rebound model of one surface (default: generic, e = 0.5).
  ReboundModel ReadRebound(const Section& surface) {
    const toml::table* t = surface.Table("rebound");
    const toml::table empty;
    const Section s(src_, t ? *t : empty, surface.Key("rebound"),
                    {"model", "e", "tangential", "e_t", "mu", "v_rest", "rates", "rate_scale", "body_modulus",
                     "body_poisson", "body_density", "surface_modulus", "surface_poisson", "yield_stress",
                     "yield_pressure"});
    ReboundOptions o;
    const int tang = s.Choice("tangential", {"keep", "restitution", "friction"}, 0);
    o.tangential.rule = tang == 0 ? TangentialRule::kKeep : tang == 1 ? TangentialRule::kRestitution : TangentialRule::kCoulomb;
    if (tang != 1) s.Forbid("e_t", "only used with tangential = \"restitution\"");
    if (tang != 2) s.Forbid("mu", "only used with tangential = \"friction\"");
    o.tangential.e_t = s.NonNegative("e_t", 1.0);
    o.tangential.mu = s.NonNegative("mu", 0.0);
    o.v_rest_m_s = NonNegativeIn(s, "v_rest", 0.05, u_.velocity);
    const int rates = s.Choice("rates", {"keep", "zero", "scale"}, 0);
    o.rates.rule = rates == 0 ? RateRule::kKeep : rates == 1 ? RateRule::kZero : RateRule::kScale;
    if (rates != 2) s.Forbid("rate_scale", "only used with rates = \"scale\"");
    o.rates.factor = s.Number("rate_scale", 1.0);
    const bool thornton = s.Choice("model", {"generic", "thornton"}, 0) == 1;
    const std::vector<std::string> materials = {"body_modulus", "body_poisson", "body_density", "surface_modulus",
                                                "surface_poisson", "yield_stress", "yield_pressure"};
    try {
      if (!thornton) {
        for (const std::string& k : materials) s.Forbid(k, "only used with model = \"thornton\"");
        return MakeGenericRebound(s.Number("e", 0.5), o);
      }
      s.Forbid("e", "not used with model = \"thornton\" (e follows from the materials and the impact speed)");
      ThorntonMaterials m;
      for (const char* k : {"body_modulus", "body_poisson", "body_density", "surface_modulus", "surface_poisson"}) s.Require(k);
      if (s.Has("yield_stress") == s.Has("yield_pressure")) s.FailTable("expected one of yield_stress, yield_pressure [Pa]");
      m.E_body_Pa = u_.pressure * s.Positive("body_modulus", 0.0);
      m.nu_body = s.Number("body_poisson", 0.3);
      m.rho_body_kg_m3 = u_.density * s.Positive("body_density", 0.0);
      m.E_surface_Pa = u_.pressure * s.Positive("surface_modulus", 0.0);
      m.nu_surface = s.Number("surface_poisson", 0.3);
      if (s.Has("yield_stress")) m.yield_stress_Pa = u_.pressure * s.Positive("yield_stress", 0.0);
      if (s.Has("yield_pressure")) m.p_y_Pa = u_.pressure * s.Positive("yield_pressure", 0.0);
      return MakeThorntonRebound(m, o);
    } catch (const std::invalid_argument& e) {
      s.FailTable(e.what());
    }
  }

  // [field]: a CFD flow field; loaded here so that its errors are load-time errors.
  void ReadField(const Section& top) {
    const toml::table* t = top.Table("field");
    if (!t) return;
    const Section s(src_, *t, "field",
                    {"format", "grid", "solutions", "meta", "times", "length_unit", "origin", "layout", "reference",
                     "output", "case_name", "iterations", "pambient"});
    FieldSpec f;
    f.where = FileLoc{file_, s.TableLine()};
    s.Require("format");
    f.format = s.Choice("format", {"plot3d", "loci"}, 0) == 1 ? FieldFormat::kLoci : FieldFormat::kPlot3d;
    // grid units -> the case's length unit (m, or ft with units = "US") -> m
    f.length_unit_m = u_.length * s.Positive("length_unit", 1.0);
    f.origin_W = u_.length * s.Vector3("origin").value_or(Vec3d{0, 0, 0});
    if (const auto times = s.NumberArray("times")) f.times_s = *times;
    auto strings = [&](std::string_view key) {
      std::vector<std::string> out;
      const toml::node* n = s.Get(key);
      if (!n) return out;
      const toml::array* a = n->as_array();
      if (!a) s.Fail(key, std::string("expected an array of strings, got ") + Shown(*n));
      for (std::size_t i = 0; i < a->size(); ++i) {
        const auto* str = a->get(i)->as_string();
        if (!str) s.Fail(key, "element " + std::to_string(i + 1) + ": expected a string, got " + Shown(*a->get(i)));
        out.push_back(str->get());
      }
      return out;
    };
    if (f.format == FieldFormat::kPlot3d) {
      for (const char* k : {"output", "case_name", "iterations", "pambient"})
        s.Forbid(k, "only used with format = \"loci\"");
      if (const auto meta = s.String("meta")) {
        for (const char* k : {"grid", "solutions"}) s.Forbid(k, "not used with field.meta (the meta file lists the files)");
        f.meta = ExistingFile(s, "meta", *meta);
      } else {
        s.Require("grid");
        s.Require("solutions");
        f.grid = ExistingFile(s, "grid", *s.String("grid"));
        for (const std::string& q : strings("solutions")) f.solutions.push_back(ExistingFile(s, "solutions", q));
        if (f.solutions.empty()) s.Fail("solutions", "expected at least one Q file, got an empty array");
      }
      ReadPlot3dLayout(s, &f.hints);
      ReadReference(s, &f.reference);
    } else {
      for (const char* k : {"solutions", "meta", "layout", "reference"})
        s.Forbid(k, "only used with format = \"plot3d\"");
      s.Require("grid");
      s.Require("output");
      f.grid = ExistingFile(s, "grid", *s.String("grid"));
      f.output_dir = Resolve(*s.String("output")).string();
      std::error_code ec;
      if (!fs::is_directory(f.output_dir, ec)) s.Fail("output", "directory " + Quoted(f.output_dir) + " not found");
      f.case_name = s.String("case_name").value_or("");
      f.iterations = strings("iterations");
      if (s.Has("pambient")) f.pambient_Pa = u_.pressure * s.Positive("pambient", 0.0);
    }
    LoadedField loaded = LoadField(f);
    c_.field = std::move(loaded.field);
    c_.model.env.field = c_.field.get();
    c_.warnings.insert(c_.warnings.end(), loaded.warnings.begin(), loaded.warnings.end());
    c_.field_spec = std::move(f);
  }

  // [field.layout]: Plot3D layout hints (any subset; the rest is detected).
  void ReadPlot3dLayout(const Section& field, Plot3dHints* h) {
    const toml::table* t = field.Table("layout");
    if (!t) return;
    const Section s(src_, *t, "field.layout",
                    {"encoding", "byte_order", "record_markers", "multi_grid", "dims", "precision", "iblank", "records"});
    if (s.Has("encoding"))
      h->encoding = std::array{Plot3dEncoding::kFortran, Plot3dEncoding::kC, Plot3dEncoding::kAscii}[static_cast<std::size_t>(
          s.Choice("encoding", {"fortran", "c", "ascii"}, 0))];
    if (s.Has("byte_order")) h->byte_order = s.Choice("byte_order", {"little", "big"}, 0) == 0 ? ByteOrder::kLittle : ByteOrder::kBig;
    if (const auto m = s.Integer("record_markers")) {
      if (*m != 4 && *m != 8) s.Fail("record_markers", "expected 4 or 8 (bytes), got " + std::to_string(*m));
      h->marker_bytes = static_cast<int>(*m);
    }
    if (s.Has("multi_grid")) h->multi = s.Bool("multi_grid", true);
    if (const auto d = s.Integer("dims")) {
      if (*d != 2 && *d != 3) s.Fail("dims", "expected 2 or 3, got " + std::to_string(*d));
      h->ndim = static_cast<int>(*d);
    }
    if (const auto p = s.Integer("precision")) {
      if (*p != 32 && *p != 64) s.Fail("precision", "expected 32 or 64 (bits), got " + std::to_string(*p));
      h->real_bytes = static_cast<int>(*p / 8);
    }
    if (s.Has("iblank")) h->iblank = s.Bool("iblank", false);
    if (s.Has("records")) h->planes = s.Choice("records", {"whole", "planes"}, 0) == 1;
  }

  // [field.reference]: the free-stream state that scales a nondimensional Q.
  void ReadReference(const Section& field, ReferenceState* r) {
    const toml::table* t = field.Table("reference");
    if (!t) field.FailTable("missing [field.reference]: the free-stream state that scales the Q files "
                            "(two of pressure, temperature, density, speed_of_sound)");
    const Section s(src_, *t, "field.reference",
                    {"pressure", "temperature", "density", "speed_of_sound", "gamma", "gas_constant", "mach",
                     "scaling", "allow_unnormalised", "freestream_box"});
    r->gamma = s.Positive("gamma", 1.4);
    if (!(r->gamma > 1.0)) s.Fail("gamma", "expected a ratio of specific heats > 1, got " + Num(r->gamma));
    // R in J/(kg K), or ft lbf/(slug R) = ft^2/(s^2 R) with units = "US"
    r->R_JpkgK = PositiveIn(s, "gas_constant", 287.05, u_.velocity * u_.velocity / u_.temperature);
    int given = 0;
    auto opt = [&](const char* key, double* dst, double unit) {
      if (!s.Has(key)) return;
      *dst = unit * s.Positive(key, 0.0);
      ++given;
    };
    opt("pressure", &r->p_inf_Pa, u_.pressure);
    opt("temperature", &r->T_inf_K, u_.temperature);
    opt("density", &r->rho_inf_kgpm3, u_.density);
    opt("speed_of_sound", &r->a_inf_mps, u_.velocity);
    if (given != 2)
      s.FailTable("expected exactly two of pressure, temperature, density, speed_of_sound, got " + std::to_string(given));
    if (s.Has("mach")) r->mach_inf = s.Positive("mach", 0.0);
    r->scaling = s.Choice("scaling", {"speed_of_sound", "freestream_velocity"}, 0) == 0 ? QScaling::kSpeedOfSound
                                                                                      : QScaling::kFreeStreamVelocity;
    if (r->scaling == QScaling::kFreeStreamVelocity && !s.Has("mach"))
      s.FailTable("scaling = \"freestream_velocity\" needs mach (U_inf = M a_inf)");
    r->allow_unnormalised = s.Bool("allow_unnormalised", false);
    ReadFreeStreamBox(s, r);
  }

  // field.reference.freestream_box: where the free-stream check takes its
  // medians instead of the outer faces; in grid units, as the grid file holds
  // them (length_unit and origin are not applied). A box holding no valid grid
  // point is an error when the field is loaded (CheckFreeStreamBox).
  void ReadFreeStreamBox(const Section& s, ReferenceState* r) {
    const char* key = "freestream_box";
    const std::optional<std::vector<Vec3d>> corners =
        s.Vector3Rows(key, 2, "expected two corners [[x0, y0, z0], [x1, y1, z1]] in grid units");
    if (!corners) return;
    FreeStreamBox box;
    box.lo_grid = (*corners)[0];
    box.hi_grid = (*corners)[1];
    // a flat box is allowed: a plane of grid points in the free stream
    const std::string why = BoxCornersOutOfOrder(box.lo_grid, box.hi_grid, true);
    if (!why.empty()) s.Fail(key, "expected the first corner <= the second in every component, but " + why);
    box.where = FileLoc{file_, s.Line(key)};
    box.name = s.Key(key);
    r->freestream_box = std::move(box);
  }

  void ReadOutput(const Section& top) {
    const toml::table* t = top.Table("output");
    const toml::table empty;
    const Section s(src_, t ? *t : empty, "output",
                    {"dir", "history", "history_every", "history_dt", "history_coefficients", "history_samples",
                     "paraview", "animation_dt"});
    if (const std::optional<std::string> dir = s.String("dir")) {
      if (dir->empty()) s.Fail("dir", "expected a folder name, got an empty string");
      c_.output.dir = Resolve(*dir).string();
    } else {
      c_.output.dir = (dir_ / "out" / c_.name).lexically_normal().string();
    }
    c_.output.history = s.Bool("history", true);
    if (const std::optional<long long> every = s.Integer("history_every")) {
      if (*every < 1 || *every > std::numeric_limits<int>::max()) {
        s.Fail("history_every", "expected an integer >= 1, got " + std::to_string(*every));
      }
      c_.output.history_every = static_cast<int>(*every);
    }
    // rows at fixed times: every step of every sample ends on them (the same
    // trajectories whether or not a history is written)
    if (s.Has("history_dt")) {
      if (s.Has("history_every")) s.Fail("history_dt", "expected either history_every or history_dt, not both");
      c_.output.history_dt_s = s.Positive("history_dt", 0.0);
      c_.model.integrator.output_dt_s = c_.output.history_dt_s;
    }
    c_.output.history_coefficients = s.Bool("history_coefficients", false);
    // histories are replays: by default every release of a plain case, none of an ensemble
    c_.output.history_samples = c_.monte_carlo.enabled ? 0 : c_.releases.size();
    if (const std::optional<long long> n = s.Integer("history_samples")) {
      if (*n < 0) s.Fail("history_samples", "expected an integer >= 0, got " + std::to_string(*n));
      c_.output.history_samples = static_cast<std::uint64_t>(*n);
    }
    c_.output.paraview = s.Bool("paraview", true);
    c_.output.animation_dt_s = s.Positive("animation_dt", 0.1);
    // a frame file per animation_dt over the flight: refuse, before the run, more than the series may have
    const double frames = std::floor(c_.model.end.t_max_s / c_.output.animation_dt_s + 1e-9) + 1;
    if (c_.output.paraview && c_.output.history && c_.output.history_samples > 0 && !(frames <= kMaxAnimationFrames)) {
      s.Fail(s.Has("animation_dt") ? "animation_dt" : "paraview",
             "a frame every " + Num(c_.output.animation_dt_s) + " s up to end.t_max = " + Num(c_.model.end.t_max_s) +
                 " s makes " + Num(frames) + " frame files of paraview/bodies/, more than the limit of " +
                 Num(kMaxAnimationFrames) + "; set animation_dt >= " +
                 Num(c_.model.end.t_max_s / (kMaxAnimationFrames - 1)) + " (or paraview = false)");
    }
  }

  // --- [statistics] ------------------------------------------------------------

  void ReadStatistics(const Section& top) {
    const toml::table* t = top.Table("statistics");
    if (!t) return;
    const Section s(src_, *t, "statistics", {"enabled", "bin", "envelope", "envelope_step", "envelope_stations", "zones"});
    StatisticsSpec& st = c_.statistics;
    st.enabled = s.Bool("enabled", true);
    st.bin_m = s.Has("bin") ? u_.length * s.Positive("bin", 1.0) : 0.0;
    st.envelope = s.Bool("envelope", true);
    st.envelope_step_m = s.Has("envelope_step") ? u_.length * s.Positive("envelope_step", 1.0) : 0.0;
    if (const std::optional<long long> n = s.Integer("envelope_stations")) {
      if (*n < 1 || *n > 100000) s.Fail("envelope_stations", "expected an integer from 1 to 100000, got " + std::to_string(*n));
      st.envelope_stations = static_cast<int>(*n);
    }
    const toml::node* z = t->get("zones");
    if (!z) return;
    const toml::array* a = z->as_array();
    if (!a || !a->is_array_of_tables())
      s.Fail("zones", std::string("expected [[statistics.zones]] tables, got ") + Shown(*z));
    for (std::size_t i = 0; i < a->size(); ++i) {
      const Section zs(src_, *a->get(i)->as_table(), "statistics.zones[" + std::to_string(i + 1) + "]",
                       {"name", "surface", "min", "max"});
      ZoneSpec zone;
      zs.Require("name");
      zone.name = *zs.String("name");
      if (zone.name.empty() || zone.name.find_first_of(",\"\r\n") != std::string::npos)
        zs.Fail("name", "expected a non-empty name without commas, quotes or line breaks, got " + QuotedValue(zone.name));
      for (const ZoneSpec& other : st.zones)
        if (other.name == zone.name) zs.Fail("name", "zone name " + Quoted(zone.name) + " is used twice");
      zs.Require("surface");
      const std::string surface = *zs.String("surface");
      std::vector<std::string> names = {"ground"};
      for (const SurfaceSpec& sp : c_.surface_specs) names.push_back(sp.name);
      const auto it = std::find(names.begin(), names.end(), surface);
      if (it == names.end()) zs.Fail("surface", "unknown surface " + Quoted(surface) + "; expected one of " + JoinQuoted(names));
      zone.surface = static_cast<int>(it - names.begin()) - 1;
      zs.Require("min");
      zs.Require("max");
      zone.min_W = *zs.Vector3("min", "[x, y, z] (m, or ft in US units)");
      zone.max_W = *zs.Vector3("max", "[x, y, z] (m, or ft in US units)");
      if (const std::string why = BoxCornersOutOfOrder(zone.min_W, zone.max_W, true); !why.empty())
        zs.Fail("max", "expected max >= min on every axis, but " + why);
      zone.min_W = u_.length * zone.min_W;
      zone.max_W = u_.length * zone.max_W;
      st.zones.push_back(std::move(zone));
    }
  }

  // --- [monte_carlo] and [dispersions] (io/dispersions.hpp) ------------------

  void ReadMonteCarlo(const Section& top) {
    const toml::table* t = top.Table("monte_carlo");
    if (!t) return;
    const Section s(src_, *t, "monte_carlo", {"samples", "seed", "downrange"});
    MonteCarloSpec& mc = c_.monte_carlo;
    mc.enabled = true;
    // a whole number, also as a float (people write 1e6)
    s.Require("samples");
    const double n = *s.Number("samples");
    if (!(n >= 1.0) || std::floor(n) != n || n > kMaxSamples) {
      s.Fail("samples", "expected a whole number from 1 to 2^53, got " + Num(n));
    }
    mc.samples = static_cast<std::uint64_t>(n);
    s.Require("seed");
    const long long seed = *s.Integer("seed");
    if (seed < 0) s.Fail("seed", "expected an integer >= 0, got " + std::to_string(seed));
    mc.seed = static_cast<std::uint64_t>(seed);
    if (const std::optional<Vec3d> d = s.Vector3("downrange", "[x, y, z] (a direction in world axes)")) {
      const Vec3d up = c_.model.env.up_W();
      const Vec3d horizontal = *d - Dot(*d, up) * up;
      if (!(Norm(horizontal) > 1e-9 * Norm(*d))) {
        s.Fail("downrange", "expected a direction with a horizontal component (it defines downrange and the "
                            "cross-range axis up x downrange), got [" + Num(d->x) + ", " + Num(d->y) + ", " +
                            Num(d->z) + "]");
      }
      c_.model.downrange_W = *d;
    }
  }

  void ReadDispersions(const Section& top) {
    const toml::table* t = top.Table("dispersions");
    if (!t) return;
    const Section s(src_, *t, "dispersions",
                    {"position", "velocity", "attitude", "rate_magnitude", "rate_direction", "mass_scale",
                     "inertia_scale", "cm_offset_scale", "debris"});
    if (!c_.monte_carlo.enabled) {
      s.FailTable("dispersions need a [monte_carlo] section (samples, seed) to draw them");
    }
    DispersionSpec& d = c_.dispersions;
    ReadAxes(s, "position", u_.length_text, u_.length, d.position_m);
    ReadAxes(s, "velocity", u_.velocity_text, u_.velocity, d.velocity_mps);

    if (const toml::node* n = s.Get("attitude")) {
      if (const toml::table* at = n->as_table()) {
        const Section a(src_, *at, s.Key("attitude"), {"psi", "theta", "phi"});
        if (at->empty()) a.FailTable("expected at least one of psi, theta, phi (offsets in degrees)");
        const char* angles[3] = {"psi", "theta", "phi"};
        for (int i = 0; i < 3; ++i) {
          if (a.Has(angles[i])) d.euler_deg[i] = ReadDistribution(a, angles[i]);
        }
        d.attitude = AttitudeDispersion::kEuler;
      } else {
        const std::optional<std::string> v = n->is_string() ? s.String("attitude") : std::nullopt;
        if (v != "uniform") {
          s.Fail("attitude", std::string("expected \"uniform\" or a table { psi = DIST, theta = DIST, phi = DIST }"
                                         " of Euler angle offsets [deg], got ") +
                                 Shown(*n));
        }
        d.attitude = AttitudeDispersion::kUniform;
      }
    }

    if (s.Has("rate_magnitude")) d.rate_magnitude_degps = ReadDistribution(s, "rate_magnitude");
    if (s.Has("rate_direction")) {
      d.rate_direction_given = true;
      d.rate_direction = s.Choice("rate_direction", {"nominal", "uniform"}, 0) == 0 ? RateDirection::kNominal
                                                                                 : RateDirection::kUniform;
      if (d.rate_direction == RateDirection::kNominal && !d.rate_magnitude_degps) {
        s.Fail("rate_direction", "\"nominal\" has no effect without rate_magnitude (the nominal body rates are "
                                 "the release's)");
      }
    }
    if (d.rate_magnitude_degps && d.rate_direction == RateDirection::kNominal) {
      for (const ReleaseSpec& r : c_.releases) {
        if (Norm(r.init.x0.w_B()) == 0.0) {
          s.Fail(d.rate_direction_given ? "rate_direction" : "rate_magnitude",
                 "release '" + r.id + "' has zero body rates, so the nominal rate direction is undefined; set "
                 "dispersions.rate_direction = \"uniform\" (or give every release nonzero body rates)");
        }
      }
    }

    if (s.Has("mass_scale")) d.mass_scale = ReadScale(s, "mass_scale");
    if (s.Has("inertia_scale")) d.inertia_scale = ReadScale(s, "inertia_scale");
    if (s.Has("cm_offset_scale")) d.cm_offset_scale = ReadScale(s, "cm_offset_scale");
    if (s.Has("debris")) ReadDebrisChoice(s);
  }

  // position = { x = DIST, y = DIST, z = DIST } (any of them)
  // (offsets in the case's units `unit_text`, drawn in SI: `unit` times the distribution)
  void ReadAxes(const Section& s, std::string_view key, const char* unit_text, double unit,
                std::optional<Distribution> (&out)[3]) {
    const toml::table* t = s.Table(key);
    if (!t) return;
    const Section a(src_, *t, s.Key(key), {"x", "y", "z"});
    if (t->empty()) a.FailTable(std::string("expected at least one of x, y, z (offsets in world axes [") + unit_text + "])");
    const char* axes[3] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
      if (a.Has(axes[i])) out[i] = Scaled(ReadDistribution(a, axes[i]), unit);
    }
  }

  // A multiplicative factor: its distribution may only draw values > 0.
  Distribution ReadScale(const Section& s, std::string_view key) const {
    const Distribution d = ReadDistribution(s, key);
    const std::string rule = "a scale factor must stay > 0";
    switch (d.kind) {
      case DistKind::kFixed:
        if (!(d.value > 0.0)) s.Fail(key, rule + ", got value = " + Num(d.value));
        break;
      case DistKind::kUniform:
      case DistKind::kTruncatedNormal:
        if (!(d.min > 0.0)) s.Fail(key, rule + ": expected min > 0, got min = " + Num(d.min));
        break;
      case DistKind::kNormal:
        s.Fail(key, rule + ", but a normal distribution draws values <= 0; use \"truncated_normal\" with min > 0, "
                    "or \"lognormal\"");
      case DistKind::kLognormal: break;
      case DistKind::kDiscrete:
        for (double v : d.values) {
          if (!(v > 0.0)) s.Fail(key, rule + ", got the value " + Num(v) + " in values");
        }
        break;
    }
    return d;
  }

  // debris = { names = ["a", "b"], weights = [0.7, 0.3] }
  void ReadDebrisChoice(const Section& s) {
    const toml::table* t = s.Table("debris");
    const Section a(src_, *t, s.Key("debris"), {"names", "weights"});
    a.Require("names");
    const toml::node* n = a.Get("names");
    const toml::array* names = n->as_array();
    if (!names || names->empty()) {
      a.Fail("names", std::string("expected a non-empty array of debris class names, got ") + Shown(*n));
    }
    DispersionSpec& d = c_.dispersions;
    for (std::size_t i = 0; i < names->size(); ++i) {
      const toml::node& e = *names->get(i);
      const std::string elem = " (element " + std::to_string(i + 1) + ")";
      const auto* str = e.as_string();
      if (!str) {
        throw InputError(FileLoc{file_, LineOf(e)},
                         a.Key("names") + elem + ": expected a debris class name, got " + Shown(e));
      }
      const int index = DebrisIndex(str->get());
      if (index < 0) {
        throw InputError(FileLoc{file_, LineOf(e)}, a.Key("names") + elem + ": no debris class named " +
                                                        Quoted(str->get()) + "; defined: " + DebrisNames());
      }
      if (std::find(d.debris_classes.begin(), d.debris_classes.end(), index) != d.debris_classes.end()) {
        throw InputError(FileLoc{file_, LineOf(e)},
                         a.Key("names") + elem + ": " + Quoted(str->get()) + " is listed twice");
      }
      d.debris_classes.push_back(index);
    }
    d.debris_cumulative = ReadWeights(a, "weights", d.debris_classes.size(), "names");
  }

  // Running sums of `key`'s weights, one per entry of `of` (equal weights when
  // the key is absent); each >= 0 and not all zero.
  std::vector<double> ReadWeights(const Section& s, std::string_view key, std::size_t count, const char* of) const {
    std::vector<double> w = s.NumberArray(key).value_or(std::vector<double>(count, 1.0));
    if (w.size() != count) {
      s.Fail(key, "expected " + std::to_string(count) + " weights (one per entry of " + of + "), got " +
                      std::to_string(w.size()));
    }
    double total = 0.0;
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (!(w[i] >= 0.0)) {
        s.Fail(key, "expected weights >= 0, got " + Num(w[i]) + " (element " + std::to_string(i + 1) + ")");
      }
      total += w[i];
      w[i] = total;
    }
    if (!(total > 0.0)) s.Fail(key, "expected at least one weight > 0, got all zero");
    if (!std::isfinite(total)) s.Fail(key, "the weights sum to infinity");
    return w;
  }

  // A distribution: an inline table { dist = "KIND", parameters... }.
  Distribution ReadDistribution(const Section& parent, std::string_view key) const {
    const toml::node* n = parent.Get(key);
    const toml::table* t = n->as_table();
    if (!t) {
      parent.Fail(key, std::string("expected a distribution table such as { dist = \"normal\", mean = 0, sd = 1 }, "
                                   "got ") + Shown(*n));
    }
    const Section s(src_, *t, parent.Key(key),
                    {"dist", "value", "min", "max", "mean", "sd", "mu", "sigma", "median", "gsd", "values", "weights"});
    const std::vector<std::string> kinds = {"fixed", "uniform", "normal", "truncated_normal", "lognormal", "discrete"};
    const int kind = s.Choice("dist", kinds, -1);
    if (kind < 0) s.FailTable("missing required key " + Quoted(s.Key("dist")) + " (one of " + JoinQuoted(kinds) + ")");
    // which keys each kind uses; any other given key is a mistake
    const std::map<std::string, std::vector<int>> users = {
        {"value", {0}}, {"min", {1, 3}},   {"max", {1, 3}},    {"mean", {2, 3}}, {"sd", {2, 3}},      {"mu", {4}},
        {"sigma", {4}}, {"median", {4}},   {"gsd", {4}},       {"values", {5}},  {"weights", {5}}};
    for (const auto& [k, users_of] : users) {
      if (s.Has(k) && std::find(users_of.begin(), users_of.end(), kind) == users_of.end()) {
        std::vector<std::string> names;
        for (int m : users_of) names.push_back(kinds[static_cast<std::size_t>(m)]);
        s.Fail(k, "not used with dist = " + Quoted(kinds[static_cast<std::size_t>(kind)]) + " (it applies to " +
                      JoinQuoted(names) + ")");
      }
    }
    auto required = [&](const char* k) {
      s.Require(k);
      return *s.Number(k);
    };
    Distribution d;
    d.kind = static_cast<DistKind>(kind);  // the list follows the enum's order
    switch (d.kind) {
      case DistKind::kFixed: d.value = required("value"); break;
      case DistKind::kUniform:
      case DistKind::kTruncatedNormal:
        if (d.kind == DistKind::kTruncatedNormal) {
          d.mean = required("mean");
          s.Require("sd");
          d.sd = s.Positive("sd", 0.0);
        }
        d.min = required("min");
        d.max = required("max");
        if (!(d.min < d.max)) {
          s.Fail("max", "expected min < max, got min = " + Num(d.min) + " and max = " + Num(d.max));
        }
        break;
      case DistKind::kNormal:
        d.mean = required("mean");
        s.Require("sd");
        d.sd = s.Positive("sd", 0.0);
        break;
      case DistKind::kLognormal:
        if (s.Has("mu") || s.Has("sigma")) {
          for (const char* k : {"median", "gsd"}) {
            s.Forbid(k, "give mu and sigma (of ln X), or median and gsd, not both");
          }
          d.mu = required("mu");
          s.Require("sigma");
          d.sigma = s.Positive("sigma", 0.0);
        } else if (s.Has("median") || s.Has("gsd")) {
          s.Require("median");
          d.mu = std::log(s.Positive("median", 0.0));
          const double gsd = required("gsd");
          if (!(gsd > 1.0)) s.Fail("gsd", "expected a geometric standard deviation > 1, got " + Num(gsd));
          d.sigma = std::log(gsd);
        } else {
          s.FailTable("expected mu and sigma (of ln X), or median and gsd");
        }
        break;
      case DistKind::kDiscrete:
        s.Require("values");
        d.values = *s.NumberArray("values");
        if (d.values.empty()) s.Fail("values", "expected at least one value, got an empty array");
        d.cumulative = ReadWeights(s, "weights", d.values.size(), "values");
        break;
    }
    return d;
  }

  int DebrisIndex(const std::string& name) const {
    for (std::size_t i = 0; i < c_.debris.size(); ++i) {
      if (c_.debris[i].name == name) return static_cast<int>(i);
    }
    return -1;
  }
  std::string DebrisNames() const {
    std::vector<std::string> names;
    for (const DebrisSpec& d : c_.debris) names.push_back(d.name);
    return JoinQuoted(names);
  }

  CaseSource src_;
  const std::string& file_;  // src_.path
  fs::path dir_;
  Case c_;
  Units u_;  // the case's units (ReadUnits); SI factors of 1 by default
  std::map<std::string, int> aero_ids_;  // canonical aero path -> table id
};

}  // namespace

const char* MethodName(Method m) {
  switch (m) {
    case Method::kRk4: return "rk4";
    case Method::kRk4Doubling: return "rk4_doubling";
    case Method::kDormandPrince54: return "dopri54";
  }
  return "unknown";
}

Case ParseCase(std::string_view toml_text, const std::string& path) {
  toml::table root;
  try {
    root = toml::parse(toml_text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(FileLoc{path, static_cast<int>(e.source().begin.line)},
                     "invalid TOML: " + std::string(e.description()));
  }
  return CaseParser(path, toml_text).Run(root);
}

Case ReadCase(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(FileLoc{path, 0}, "case file not found");
  return ParseCase(ReadInputFile(path), path);
}

}  // namespace dtraj
