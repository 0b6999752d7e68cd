// A Scenario: the input of a run as a program fills it in code (or as the
// case reader, io/case_reader.hpp, translates a case file into it), and
// BuildModel, which validates it and applies the documented defaults
// (docs/case_format.md, docs/embedding.md) to make the built model (Case,
// model/model.hpp). Everything is SI; no file is read here: aero tables,
// fields and facilities come already loaded.
//
// BuildModel refuses a scenario that would run wrong rather than fail:
// zero or negative tolerances, a singular or unphysical inertia tensor, a
// table that does not cover its grid, a release below the ground, ... It
// throws InputError naming the offending field, e.g. FileLoc{"debris[1].inertia", 0}
// ("debris[1].inertia: the inertia tensor is not positive definite (...)"),
// or, where `origins` knows where the field came from, that file and line
// with the name the file gives it (what the case reader records).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kernel/earth.hpp"
#include "kernel/motion.hpp"
#include "model/model.hpp"

namespace dtraj {

// One debris class. Field names in messages: debris[K].mass, ... (K from 1).
struct DebrisClass {
  std::string name;               // unique; names summary columns (letters, digits, _ - . +)
  int aero = 0;                   // index into Scenario::databases
  std::string aero_path;          // where the database was read from (reported only; "" in code)
  double mass_kg = 0.0;           // > 0
  Mat3d I_B{};                    // full inertia tensor about the CM, body axes [kg m^2]: symmetric positive definite
  std::optional<double> ref_area_m2;    // S; default: the database's
  std::optional<double> ref_length_m;   // L; default: the database's
  std::optional<Vec3d> ref_lengths_m;   // per-axis lengths (roll, pitch, yaw) instead of ref_length_m
  Vec3d cm_offset_B_m{0, 0, 0};         // CM relative to the aero reference point, body axes [m]
  std::optional<double> cd_3dof;        // 3-DOF drag coefficient; default: -CX(0, 0, M) of the table
};

// One release: the initial state and the body it flies (debris class and
// optional per-release overrides, as the columns of a release CSV give them).
struct Release {
  std::string id;                       // unique; names the history file
  int debris = 0;                       // index into Scenario::debris
  FileLoc where;                        // where it was defined (messages name releases[K] without it)
  Vec3d position_W{0, 0, 0};            // [m] (unless geodetic)
  std::optional<Geodetic> geodetic;     // instead of position_W: a geodetic position (Earth model only)
  Vec3d velocity{0, 0, 0};              // [m/s], world axes (or local NED at the release with velocity_ned)
  bool velocity_ned = false;            // Earth model only
  Vec3d euler_deg{0, 0, 0};             // psi, theta, phi relative to the level frame [deg]
  Vec3d rates_degps{0, 0, 0};           // body rates p, q, r [deg/s]
  bool rates_relative_to_earth = false; // else relative to inertial space (Earth model only)
  double time_s = 0;                    // release time [s], absolute (fields, surfaces and end.t_max are at
                                        // absolute times); before end.t_max
  // >= 0: an index into Scenario::motions. The position, velocity, Euler
  // angles and body rates are then in that frame at the release time
  // (relative to it: the body moves with the frame plus `velocity`).
  int frame = -1;
  // overrides of the class's body (a release CSV's columns)
  std::optional<double> mass_kg, ref_area_m2, ref_length_m, cd_3dof;
  std::optional<Mat3d> I_B;
  std::optional<Vec3d> cm_offset_B_m;
};

// Adaptive tolerances per group of state components (position, velocity,
// attitude quaternion, body rate). Defaults 1e-6 (docs/case_format.md).
struct ToleranceGroups {
  double position = 1e-6, velocity = 1e-6, attitude = 1e-6, rate = 1e-6;
};

struct IntegratorSpec {
  Method method = Method::kRk4;
  Dof dof = Dof::k6;
  double dt_s = 0.01;       // the fixed step, or the first adaptive one [s]
  double dt_min_s = 1e-6, dt_max_s = 1.0;   // adaptive step bounds [s]
  double safety = 0.9, min_factor = 0.2, max_factor = 5.0;
  ToleranceGroups abs_tol;  // > 0 (a zero absolute tolerance is refused)
  ToleranceGroups rel_tol;  // >= 0
  double steps_per_cell = 0, wall_steps = 0;  // 0 (off) or >= 1
};

// [output] as given: history_samples has no value until BuildModel resolves it.
struct OutputSettings {
  std::string dir;                      // "" : out/<name>
  bool history = true;
  int history_every = 1;                // >= 1
  double history_dt_s = 0;              // > 0: rows at fixed times instead of every n-th step
  bool history_coefficients = false;
  std::optional<std::uint64_t> history_samples;  // default: every release without Monte Carlo, none with it
  bool paraview = true;
  double animation_dt_s = 0.1;          // > 0
};

// Where a field of the Scenario came from and how a message names it there
// (a case file's line and dotted key, a CSV row and its column).
struct Origin {
  FileLoc loc;
  std::string key;  // prefixed to the message as "KEY: "; "" for none
};

struct Scenario {
  std::string name = "scenario";        // names the output folder and files
  std::string path;                     // the case file it was read from ("" in code)
  UnitSystem units = UnitSystem::kSI;   // how the outputs are written (the values here are SI)
  std::vector<AeroDatabase> databases;  // the aero tables, loaded or built
  std::vector<DebrisClass> debris;      // at least one
  std::optional<EarthSpec> earth;       // none (or shape kFlat): the flat Earth of env
  Environment env;                      // atmosphere, wind, gravity, origin altitude; earth, field and
                                        // surfaces must stay unset (they come from earth, field, facility)
  AeroSettings aero;                    // axis_lengths is derived from the debris classes
  IntegratorSpec integrator;
  EndConditions end;
  std::vector<Motion> motions;          // prescribed rigid motions, by name (kernel/motion.hpp)
  std::vector<Release> releases;        // at least one
  MonteCarloSpec monte_carlo;
  std::vector<PrecisionTargetSpec> targets;  // [monte_carlo] target: a precision-driven run (empty: a fixed size)
  std::optional<AutoProposalSpec> auto_proposal;  // [monte_carlo] auto_proposal: proposals by cross-entropy
  DispersionSpec dispersions;           // only with monte_carlo.enabled
  std::optional<Vec3d> downrange_W;     // default: x_W (made horizontal)
  OutputSettings output;
  StatisticsSpec statistics;
  std::shared_ptr<const FlowField> field;      // an already loaded CFD field, or none
  std::shared_ptr<const FieldSpec> field_spec; // what it was loaded from (reported only), or none
  std::vector<SurfaceSpec> surface_specs;      // the facility's surfaces (names, roles)
  std::shared_ptr<const Facility> facility;    // built from them (io/facility_loader.hpp), or none
  std::vector<std::string> warnings;           // passed on to the built model
  std::string text;                            // the case file's text (Case::text)
  std::vector<std::string> inputs;             // the files it names (Case::inputs)

  // field name ("debris[1].inertia", "integrator.abs_tol", ...) -> where it came from
  std::map<std::string, Origin> origins;
};

// Validates `s` and returns the built model (see the header comment).
Case BuildModel(const Scenario& s);

}  // namespace dtraj
