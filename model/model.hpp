// The built model of a run: everything the engine and the outputs need,
// validated, in SI, with every default applied. BuildModel
// (model/scenario.hpp) makes it from a Scenario filled in code or read from
// a case file (io/case_reader.hpp); it is not changed afterwards (the CLI's
// overrides of the output folder and the sample count aside).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/units.hpp"
#include "kernel/aero_database.hpp"
#include "kernel/flow_field.hpp"
#include "kernel/motion.hpp"
#include "kernel/trajectory.hpp"
#include "model/body.hpp"
#include "model/dispersion_spec.hpp"
#include "model/surface_spec.hpp"

namespace dtraj {

struct FieldSpec;  // io/field_loader.hpp: the files a field was loaded from

// One debris class: its shape database and mass properties, as in [debris].
struct DebrisSpec : BodySpec {
  std::string name;
  std::string aero_path;  // the database file, as resolved against the case file's folder ("" when built in code)
};

// One trajectory to fly: where it starts and the body it flies.
struct ReleaseSpec {
  std::string id;        // unique in the case; names the history file
  int debris_index = 0;  // into Case::debris (per-row overrides are already in init.params)
  FileLoc where;         // the case line or CSV row that defined it (for messages)
  Vec3d euler_deg{0, 0, 0};  // the attitude as given: psi, theta, phi [deg] (init.x0 holds q_WB)
  Quatd q_W_euler{1, 0, 0, 0};  // the frame euler_deg is relative to: the level frame at the release,
                                // or the release's moving frame at its time (dispersed Euler offsets too)
  BodyInit init;
  // A release in a moving frame (ice on the vehicle's skin): the state as
  // given in it, so that each sample places it at its own (dispersed)
  // release time, its position and velocity dispersed in the frame's axes.
  int frame = -1;              // >= 0: an index into Case::motions
  Vec3d p_F{0, 0, 0};          // position in the frame [m]
  Vec3d v_F{0, 0, 0};          // velocity relative to the frame, its axes [m/s]
  Vec3d w_rel_B{0, 0, 0};      // body rates relative to the frame [rad/s]
};

// The state in W of a body given in a moving frame at pose P: position
// P.PointW(p_F), velocity the frame point's plus R v_F, attitude the Euler
// angles relative to the frame, rates w_rel_B plus the frame's rotation.
BodyState<double> StateInFrame(const FramePose& P, const Vec3d& p_F, const Vec3d& v_F, const Vec3d& euler_deg,
                               const Vec3d& w_rel_B);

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
  double release_time_bin_s = 0.0;  // release-time bins of the probabilities [s]; 0: about 10 of a 1-2-5 width
  double energy_threshold_J = 0.0;  // > 0: a damage criterion, P(a contact above it) per surface [J]
  std::vector<ZoneSpec> zones;
  // each sample also flown as a 3-DOF point mass from the same release (a
  // paired shadow run): statistics/shadow.csv compares the events (only with [monte_carlo])
  bool shadow_3dof = false;
};

// (named Case as it always was: app/ and the tests forward-declare it)
struct Case {
  std::string path;  // the case file as given ("" when built in code)
  std::string name;  // the case name (default: the file's stem)
  UnitSystem units = UnitSystem::kSI;  // of the case file and its histories (the engine is SI)
  SimulationModel model;
  std::vector<AeroDatabase> databases;  // index = table id
  std::vector<DebrisSpec> debris;
  std::vector<ReleaseSpec> releases;
  MonteCarloSpec monte_carlo;  // [monte_carlo]; enabled = false without the section
  std::vector<PrecisionTargetSpec> targets;  // [monte_carlo] target: a precision-driven run (empty: a fixed size)
  std::optional<AutoProposalSpec> auto_proposal;  // [monte_carlo] auto_proposal: proposals by cross-entropy
  DispersionSpec dispersions;  // [dispersions] (only with [monte_carlo])
  OutputSpec output;
  StatisticsSpec statistics;  // [statistics]
  std::shared_ptr<const FlowField> field;      // model.env.field points here
  std::shared_ptr<const FieldSpec> field_spec; // what it was loaded from ([field]); none when built in code
  std::vector<SurfaceSpec> surface_specs;      // [[surfaces]]
  std::shared_ptr<const Facility> facility;    // model.env.surfaces points here
  std::vector<std::string> warnings;           // load-time findings for the user (not errors)
  std::vector<Motion> motions;  // prescribed rigid motions, by name (kernel/motion.hpp)
  // the case file's text and every file (or folder: a Loci output/) it names:
  // what a shard's manifest hashes (run/shards.hpp); empty when built in code
  std::string text;
  std::vector<std::string> inputs;
};

}  // namespace dtraj
