// The case file: one TOML file that describes a run (debris classes, the
// environment, integrator settings, end conditions, the releases, Monte Carlo
// dispersions and the outputs). The schema is specified in
// docs/case_format.md, with commented examples in examples/default/case.toml
// and examples/monte_carlo/case.toml; keep them in step.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/dispersions.hpp"
#include "io/facility_loader.hpp"
#include "io/field_loader.hpp"
#include "io/input_error.hpp"
#include "io/units.hpp"
#include "kernel/aero_database.hpp"
#include "kernel/trajectory.hpp"

namespace dtraj {

// One debris class: its shape database and mass properties, as in [debris].
struct DebrisSpec {
  std::string name;
  std::string aero_path;     // the database file, as resolved against the case file's folder
  int aero_id = 0;           // table id in Case::model.tables (= index into Case::databases)
  double mass_kg = 0.0;
  Mat3d I_B{};               // inertia tensor about the CM, body axes [kg m^2]
  double ref_area_m2 = 0.0;  // S [m^2]
  double ref_length_m = 0.0; // L [m]
  Vec3d ref_lengths_m{0, 0, 0};  // per-axis lengths (roll, pitch, yaw) [m]; all ref_length_m without `ref_lengths`
  Vec3d cm_offset_B_m{0, 0, 0};  // CM position relative to the aero reference point, body axes [m]
  double cd_3dof = 0.0;      // 3-DOF drag coefficient; NaN: -CX(0, 0, M) of the table
  // per-axis lengths that differ from one another ([debris] ref_lengths)
  bool axis_lengths() const { return !(ref_lengths_m.x == ref_lengths_m.y && ref_lengths_m.y == ref_lengths_m.z); }
};

// One trajectory to fly: where it starts and the body it flies.
struct ReleaseSpec {
  std::string id;        // unique in the case; names the history file
  int debris_index = 0;  // into Case::debris (per-row overrides are already in init.params)
  FileLoc where;         // the case line or CSV row that defined it (for messages)
  Vec3d euler_deg{0, 0, 0};  // the attitude as given: psi, theta, phi [deg] (init.x0 holds q_WB)
  BodyInit init;
};

struct OutputSpec {
  std::string dir;        // output folder (resolved; the CLI's --out replaces it)
  bool history = true;    // write trajectories/<id>.csv
  int history_every = 1;  // record every n-th accepted step (and always the first and last)
  double history_dt_s = 0;  // > 0: rows at t0 + k history_dt instead (model.integrator.output_dt_s) [s]
  bool history_coefficients = false;  // add the aero coefficient columns CX .. Cn, CD CYw CL
  std::uint64_t history_samples = 0;  // histories of samples 0 .. history_samples - 1 (resolved default:
                                      // every release without [monte_carlo], none with it)
  bool paraview = true;          // write paraview/: scene, impacts, trajectories, the bodies' time series
  double animation_dt_s = 0.1;   // frame interval of paraview/bodies.pvd [s]
};

// A named region for the statistics: contacts with `surface` (ground: the
// ends on the ground) inside an axis-aligned box of W, as in [[statistics.zones]].
struct ZoneSpec {
  std::string name;
  int surface = -1;  // index into Case::surface_specs; -1: the ground
  Vec3d min_W{0, 0, 0}, max_W{0, 0, 0};  // [m]
};

// [statistics]: what the run's statistics/ folder holds (analysis/statistics.hpp).
struct StatisticsSpec {
  bool enabled = true;
  double bin_m = 0.0;             // impact-density bin [m]; 0: from the spread of the points
  bool envelope = true;           // cross-range envelopes about 3-DOF reference trajectories
  double envelope_step_m = 0.0;   // station spacing [m]; 0: twice the longest reference's range over the stations
  int envelope_stations = 50;
  std::vector<ZoneSpec> zones;
};

struct Case {
  std::string path;  // the case file as given
  std::string name;  // the case name (default: the file's stem)
  UnitSystem units = UnitSystem::kSI;  // of the case file and its histories (the engine is SI)
  SimulationModel model;
  std::vector<AeroDatabase> databases;  // one per distinct aero file, index = table id
  std::vector<DebrisSpec> debris;
  std::vector<ReleaseSpec> releases;
  MonteCarloSpec monte_carlo;  // [monte_carlo]; enabled = false without the section
  DispersionSpec dispersions;  // [dispersions] (only with [monte_carlo])
  OutputSpec output;
  StatisticsSpec statistics;  // [statistics]
  std::optional<FieldSpec> field_spec;         // [field], when the case has a CFD field
  std::shared_ptr<const FlowField> field;      // loaded from it; model.env.field points here
  std::vector<SurfaceSpec> surface_specs;      // [[surfaces]]
  std::shared_ptr<const Facility> facility;    // built from them; model.env.surfaces points here
  std::vector<std::string> warnings;           // load-time findings for the user (not errors)
};

// Reads and validates a case file and everything it refers to (aero
// databases, release and wind CSV files). Throws InputError naming the file,
// the line and what was expected; nothing is written anywhere.
Case ReadCase(const std::string& path);

// Same, from TOML text in memory; `path` names the file in messages, and
// relative paths inside resolve against its folder.
Case ParseCase(std::string_view toml_text, const std::string& path);

// Names of the enum choices as they appear in case files.
const char* MethodName(Method m);

}  // namespace dtraj
