// The case reader's translator: one TOML case file into a Scenario
// (model/scenario.hpp), section by section, loading the files it names
// (aero tables, CSVs, fields, meshes) and recording where each value came
// from (Scenario::origins) so that BuildModel's messages point into the file.
// Its member functions are defined by group of sections:
//   io/case_reader.cpp    the top level, [output], [statistics]
//   io/case_physics.cpp   [earth], [environment], [integrator], [aero], [end]
//   io/case_bodies.cpp    [debris], [initial] and release CSV files
//   io/case_ensemble.cpp  [monte_carlo], [dispersions]
//   io/case_field.cpp     [field], [[surfaces]]
// Internal to io/.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "io/case_schema.hpp"
#include "io/field_loader.hpp"
#include "io/units.hpp"
#include "model/scenario.hpp"

namespace dtraj {
struct ScenarioInputs;  // io/case_reader.hpp
}

namespace dtraj::case_io {

// Per-release values of [initial]: the one release it defines, or the
// fallbacks of a release CSV's rows.
struct InitialDefaults {
  std::optional<Vec3d> position;     // W [m]
  std::optional<Geodetic> geodetic;  // instead of position (a single release)
  Vec3d velocity{0, 0, 0};
  Vec3d euler_deg{0, 0, 0};  // psi, theta, phi
  Vec3d rates_deg{0, 0, 0};  // p, q, r
  double time_s = 0;         // release time
  int frame = -1;            // index into Scenario::motions: the state is given in that frame
  int debris_index = 0;
  bool velocity_ned = false;             // velocity is Earth-relative NED at the position (Earth model)
  bool rates_relative_to_earth = false;  // rates_deg are of B relative to the Earth (else to inertial space)
};

class CaseParser {
 public:
  CaseParser(const std::string& path, std::string_view text, const ScenarioInputs* inputs);

  Scenario Run(const toml::table& root);

 private:
  std::string Shown(const toml::node& n) const { return Got(src_, n); }
  std::filesystem::path Resolve(const std::string& rel) const;
  // A file named by `key`, resolved against the case folder; must exist.
  // Recorded in Scenario::inputs.
  std::string ExistingFile(const Section& s, std::string_view key, const std::string& rel);
  void Locate(const std::string& field, Origin origin) { sc_.origins[field] = std::move(origin); }

  // A dimensional value in the case's units, as SI: `unit` times the file's
  // value, or the SI default `def` itself when the key is absent.
  static double PositiveIn(const Section& s, std::string_view key, double def, double unit);
  static double NonNegativeIn(const Section& s, std::string_view key, double def, double unit);
  static double NumberIn(const Section& s, std::string_view key, double def, double unit);

  void ReadUnits(const Section& top);
  void ReadOutput(const Section& top);
  void ReadStatistics(const Section& top);
  void ReadTargets(const Section& monte_carlo);
  void ReadAutoProposal(const Section& monte_carlo);

  void ReadEarth(const Section& top);
  void ReadEnvironment(const Section& top);
  void ReadGravity(const Section& env_s);
  void ReadWind(const Section& env_s);
  void ReadWindTable(const Section& s, WindModel* w);
  void ReadIntegrator(const Section& top);
  void ReadTolerances(const Section& s, std::string_view key, bool zero_ok, ToleranceGroups* out);
  void ReadAero(const Section& top);
  void ReadEnd(const Section& top);

  void ReadMotions(const Section& top, const toml::table& root);
  Motion ReadMotionTable(const std::string& name, const std::string& path);
  void ReadDebris(const Section& top, const toml::table& root);
  static std::vector<std::string> DebrisKeys();
  void ReadOneDebris(const Section& s, const std::string& default_name);
  Mat3d ReadInertia(const Section& s);
  void ReadInitial(const Section& top);
  void ReadReleaseCsv(const InitialDefaults& d, const std::string& path);
  Release MakeRelease(const std::string& id, int debris_index, const FileLoc& where, const InitialDefaults& d) const;
  int DebrisIndex(const std::string& name) const;
  // The [[motions]] entry named `name`, or -1; MotionKey reads a key that
  // names one (-1 without the key; an unknown name fails at the key).
  int MotionIndex(const std::string& name) const;
  int MotionKey(const Section& s, std::string_view key) const;
  std::string DebrisNames() const;

  void ReadMonteCarlo(const Section& top);
  void ReadDispersions(const Section& top);
  void ReadAxes(const Section& s, std::string_view key, const char* unit_text, double unit,
                std::optional<Distribution> (&out)[3]);
  void ReadDebrisChoice(const Section& s);
  std::vector<double> ReadWeights(const Section& s, std::string_view key, std::size_t count, const char* of) const;
  Distribution ReadDistribution(const Section& parent, std::string_view key) const;

  void ReadField(const Section& top);
  void ReadPlot3dLayout(const Section& field, Plot3dHints* h);
  void ReadReference(const Section& field, ReferenceState* r);
  void ReadFreeStreamBox(const Section& s, ReferenceState* r);
  void ReadSurfaces(const Section& top, const toml::table& root);
  ReboundModel ReadRebound(const Section& surface);

  bool EarthOn() const { return sc_.earth && sc_.earth->shape != EarthShape::kFlat; }

  CaseSource src_;
  const std::string& file_;  // src_.path
  std::filesystem::path dir_;
  Scenario sc_;
  Units u_;  // the case's units (ReadUnits); SI factors of 1 by default
  const ScenarioInputs* inputs_;         // in-memory tables and meshes by name, or null
  std::shared_ptr<const Motion> field_motion_;  // the [field] grid's motion (its grid surfaces move with it), or null
  std::map<std::string, int> aero_ids_;  // canonical aero path (or in-memory name) -> database index
};

}  // namespace dtraj::case_io
