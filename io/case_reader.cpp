// Case file reader (docs/case_format.md): TOML in, a Scenario (model/scenario.hpp)
// out, built into the validated Case by BuildModel. This file holds the top
// level and the output sections; io/case_parser.hpp lists the others.
//
// Every key is looked up through a Section (io/case_schema.hpp) that knows the
// keys its table may hold, so that a typo is an error at its line instead of
// a silently ignored setting, and every value error names the dotted key and the line.
#include "io/case_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "io/case_parser.hpp"
#include "io/input_file.hpp"

namespace dtraj {
namespace fs = std::filesystem;

namespace case_io {

CaseParser::CaseParser(const std::string& path, std::string_view text, const ScenarioInputs* inputs)
    : src_(path, text), file_(src_.path), inputs_(inputs) {
  dir_ = fs::path(path).parent_path();
  sc_.path = path;
  sc_.text = std::string(text);
}

Scenario CaseParser::Run(const toml::table& root) {
  Section top(src_, root, "",
              {"units", "name", "description", "debris", "earth", "environment", "integrator", "aero", "initial",
               "end", "monte_carlo", "dispersions", "output", "field", "surfaces", "statistics", "motions"});
  ReadUnits(top);
  sc_.name = top.String("name").value_or(fs::path(file_).stem().string());
  if (top.Has("name")) {
    Locate("name", top.At("name"));
  } else if (!IsSafeName(sc_.name)) {
    throw InputError(FileLoc{file_, 0}, "the file name gives the invalid case name " + Quoted(sc_.name) +
                                            ": set a top-level name (" + kSafeNameRule + ")");
  }
  top.String("description");

  ReadEarth(top);
  ReadEnvironment(top);
  ReadIntegrator(top);
  ReadAero(top);
  ReadEnd(top);
  ReadDebris(top, root);
  ReadMotions(top, root);
  ReadInitial(top);
  ReadMonteCarlo(top);
  ReadDispersions(top);
  ReadOutput(top);
  ReadField(top);
  ReadSurfaces(top, root);
  ReadStatistics(top);
  return std::move(sc_);
}

fs::path CaseParser::Resolve(const std::string& rel) const { return (dir_ / fs::path(rel)).lexically_normal(); }

std::string CaseParser::ExistingFile(const Section& s, std::string_view key, const std::string& rel) {
  if (rel.empty()) s.Fail(key, "expected a file name, got an empty string");
  const fs::path p = Resolve(rel);
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) {
    s.Fail(key, "file " + Quoted(rel) + " not found (looked for " + Quoted(p.string()) +
                    "; paths are relative to the case file's folder)");
  }
  if (std::find(sc_.inputs.begin(), sc_.inputs.end(), p.string()) == sc_.inputs.end()) sc_.inputs.push_back(p.string());
  return p.string();
}

// units = "SI" | "US": every dimensional value of the case (and of its
// release and wind CSV files) is in these units, converted to SI here with
// the factors of io/units.hpp; the outputs are written in them too.
void CaseParser::ReadUnits(const Section& top) {
  const std::optional<std::string> units = top.String("units");
  if (!units || *units == "SI") return;
  if (*units != "US") top.Fail("units", "unknown value " + QuotedValue(*units) + "; expected \"SI\" or \"US\"");
  u_ = UnitsOf(UnitSystem::kUS);
  sc_.units = UnitSystem::kUS;
}

double CaseParser::PositiveIn(const Section& s, std::string_view key, double def, double unit) {
  return s.Has(key) ? unit * s.Positive(key, def) : def;
}
double CaseParser::NonNegativeIn(const Section& s, std::string_view key, double def, double unit) {
  return s.Has(key) ? unit * s.NonNegative(key, def) : def;
}
double CaseParser::NumberIn(const Section& s, std::string_view key, double def, double unit) {
  return s.Has(key) ? unit * s.Number(key, def) : def;
}

void CaseParser::ReadOutput(const Section& top) {
  const toml::table* t = top.Table("output");
  const toml::table empty;
  const Section s(src_, t ? *t : empty, "output",
                  {"dir", "history", "history_every", "history_dt", "history_coefficients", "history_samples",
                   "paraview", "animation_dt"});
  if (const std::optional<std::string> dir = s.String("dir")) {
    if (dir->empty()) s.Fail("dir", "expected a folder name, got an empty string");
    sc_.output.dir = Resolve(*dir).string();
  } else {
    sc_.output.dir = (dir_ / "out" / sc_.name).lexically_normal().string();
  }
  sc_.output.history = s.Bool("history", true);
  if (const std::optional<long long> every = s.Integer("history_every")) {
    if (*every < 1 || *every > std::numeric_limits<int>::max()) {
      s.Fail("history_every", "expected an integer >= 1, got " + std::to_string(*every));
    }
    sc_.output.history_every = static_cast<int>(*every);
  }
  // rows at fixed times: every step of every sample ends on them (the same
  // trajectories whether or not a history is written)
  if (s.Has("history_dt")) {
    if (s.Has("history_every")) s.Fail("history_dt", "expected either history_every or history_dt, not both");
    sc_.output.history_dt_s = s.Positive("history_dt", 0.0);
  }
  sc_.output.history_coefficients = s.Bool("history_coefficients", false);
  if (const std::optional<long long> n = s.Integer("history_samples")) {
    if (*n < 0) s.Fail("history_samples", "expected an integer >= 0, got " + std::to_string(*n));
    sc_.output.history_samples = static_cast<std::uint64_t>(*n);
  }
  sc_.output.paraview = s.Bool("paraview", true);
  sc_.output.animation_dt_s = s.Positive("animation_dt", 0.1);
  Locate("output.animation_dt", s.At(s.Has("animation_dt") ? "animation_dt" : "paraview"));
}

// --- [statistics] ------------------------------------------------------------

void CaseParser::ReadStatistics(const Section& top) {
  const toml::table* t = top.Table("statistics");
  if (!t) return;
  const Section s(src_, *t, "statistics",
                  {"enabled", "bin", "envelope", "envelope_step", "envelope_stations", "zones", "release_time_bin",
                   "energy_threshold", "shadow_3dof"});
  StatisticsSpec& st = sc_.statistics;
  st.enabled = s.Bool("enabled", true);
  st.bin_m = s.Has("bin") ? u_.length * s.Positive("bin", 1.0) : 0.0;
  st.envelope = s.Bool("envelope", true);
  st.release_time_bin_s = s.Has("release_time_bin") ? s.Positive("release_time_bin", 1.0) : 0.0;  // [s]
  st.energy_threshold_J = s.Has("energy_threshold") ? u_.moment * s.Positive("energy_threshold", 1.0) : 0.0;  // J, ft lbf
  st.envelope_step_m = s.Has("envelope_step") ? u_.length * s.Positive("envelope_step", 1.0) : 0.0;
  if (const std::optional<long long> n = s.Integer("envelope_stations")) {
    if (*n < 1 || *n > 100000) s.Fail("envelope_stations", "expected an integer from 1 to 100000, got " + std::to_string(*n));
    st.envelope_stations = static_cast<int>(*n);
  }
  st.shadow_3dof = s.Bool("shadow_3dof", false);
  if (st.shadow_3dof && !sc_.monte_carlo.enabled)
    s.Fail("shadow_3dof", "expected a [monte_carlo] section: the paired 3-DOF shadow run compares the samples of an ensemble");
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
    for (const SurfaceSpec& sp : sc_.surface_specs) names.push_back(sp.name);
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

}  // namespace case_io

const char* MethodName(Method m) {
  switch (m) {
    case Method::kRk4: return "rk4";
    case Method::kRk4Doubling: return "rk4_doubling";
    case Method::kDormandPrince54: return "dopri54";
  }
  return "unknown";
}

Scenario ParseScenario(std::string_view toml_text, const std::string& path, const ScenarioInputs* inputs) {
  toml::table root;
  try {
    root = toml::parse(toml_text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(FileLoc{path, static_cast<int>(e.source().begin.line)},
                     "invalid TOML: " + std::string(e.description()));
  }
  return case_io::CaseParser(path, toml_text, inputs).Run(root);
}

Scenario ReadScenario(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(FileLoc{path, 0}, "case file not found");
  return ParseScenario(ReadInputFile(path), path);
}

Case ParseCase(std::string_view toml_text, const std::string& path, const ScenarioInputs* inputs) {
  return BuildModel(ParseScenario(toml_text, path, inputs));
}

Case ReadCase(const std::string& path) { return BuildModel(ReadScenario(path)); }

}  // namespace dtraj
