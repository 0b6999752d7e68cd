// Embedding dtraj in a C++ program: a Monte Carlo ensemble built in code (no
// input files), flown with RunScenario, its samples streamed to a sink. 200 spheres (10 cm, 0.5 kg) are released 12 m up in a 4 m/s
// wind with dispersed position, vertical velocity, attitude, body rates and
// inertia; an 8 m x 8 m plate 3 m above the ground rebounds them (e = 0.6).
// case.toml in this folder is the same scenario for the CLI (`dtraj run
// case.toml` gives the same outcomes, bit for bit: tests/package checks it).
//
//   embed              prints the end reasons and the plate hits
//   embed --csv FILE   also writes one row per sample (the columns of the
//                      CLI's summary.csv it shares, and the contact count)
//
// Build against an installed dtraj (README, "Embedding (C++)"):
//   cmake -S examples/embed -B build-embed -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-embed
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dtraj/geometry/facility.hpp"    // Facility: surfaces and what they do to debris
#include "dtraj/io/case_reader.hpp"       // Case: the model, debris classes, releases, dispersions
#include "dtraj/io/dispersions.hpp"       // CaseSampleSource: sample k of a Case, replayable alone
#include "dtraj/kernel/aero_sphere.hpp"   // MakeSphereDatabase: an aero table from a drag curve
#include "dtraj/kernel/euler.hpp"
#include "dtraj/run/run_scenario.hpp"     // RunScenario: the ensemble in batches to a SampleSink
#include "dtraj/version.hpp"

namespace {

using namespace dtraj;

Distribution Normal(double mean, double sd) {
  Distribution d;
  d.kind = DistKind::kNormal;
  d.mean = mean;
  d.sd = sd;
  return d;
}

Distribution Uniform(double min, double max) {
  Distribution d;
  d.kind = DistKind::kUniform;
  d.min = min;
  d.max = max;
  return d;
}

// The scenario. Everything is SI; the Case must outlive the sample source and
// owns the facility that model.env.surfaces points at.
Case MakeScenario() {
  Case c;
  c.name = "embed";
  SimulationModel& m = c.model;

  // Aero: a sphere with CD = 0.47 on S = pi (5 cm)^2, L = 0.1 m, nodes every 30 deg.
  c.databases.push_back(MakeSphereDatabase({0.0}, {0.47}, 0.007853981633974483, 0.1, 30.0, 30.0, "embed example"));
  const int aero_id = m.tables.Add(c.databases.back());

  // Environment: US 1976 atmosphere, constant wind, flat Earth with standard gravity.
  m.env.atmosphere = AtmosphereKind::kUs76;
  m.env.wind.kind = WindKind::kConstant;
  m.env.wind.v_ref_W = {4.0, 1.0, 0.0};

  // RK4 with a fixed 5 ms step, 10 s at most, ground at z = 0 (the defaults).
  m.integrator.method = Method::kRk4;
  m.integrator.dt_s = 0.005;
  m.end.t_max_s = 10.0;
  m.dynamics.inertia_diagonal = true;  // every body's inertia tensor is diagonal (the fast path)

  // The debris class.
  DebrisSpec d;
  d.name = "debris";
  d.aero_id = aero_id;
  d.mass_kg = 0.5;
  d.I_B = {{5e-4, 0, 0, 0, 5e-4, 0, 0, 0, 5e-4}};
  d.ref_area_m2 = c.databases.back().ref_area_m2;
  d.ref_length_m = c.databases.back().ref_length_m;
  d.ref_lengths_m = {d.ref_length_m, d.ref_length_m, d.ref_length_m};
  d.cd_3dof = std::numeric_limits<double>::quiet_NaN();  // 3-DOF drag from the table
  c.debris.push_back(d);

  // The nominal release: 12 m up, moving at (2, 0, 3) m/s, level, pitching at 30 deg/s.
  ReleaseSpec r;
  r.id = "tower";
  BodyState<double>& x = r.init.x0;
  x.set_p_W({0.0, 0.0, 12.0});
  x.set_v_W({2.0, 0.0, 3.0});
  x.set_q_WB(Normalized(LevelFrameAt(m.env, x.p_W()) * QuatFromEuler321({0.0, 0.0, 0.0})));
  x.set_w_B(kDegToRad * Vec3d{0.0, 30.0, 0.0});
  // BodyParams holds the aero reference point seen from the CM (here the CM itself)
  r.init.params = MakeBodyParams(d.mass_kg, d.I_B, d.ref_area_m2, d.ref_length_m, -d.cm_offset_B_m, aero_id, d.cd_3dof);
  r.init.params.ref_lengths_B = d.ref_lengths_m;
  c.releases.push_back(r);

  // Monte Carlo: 200 samples, each a pure function of (seed, sample number).
  c.monte_carlo = {true, 200, 15};
  DispersionSpec& dsp = c.dispersions;
  dsp.position_m[0] = Normal(0.0, 2.0);
  dsp.position_m[1] = Normal(0.0, 2.0);
  dsp.velocity_mps[2] = Uniform(-1.0, 1.0);
  dsp.attitude = AttitudeDispersion::kUniform;
  Distribution rate;  // |w_B| [deg/s], truncated normal
  rate.kind = DistKind::kTruncatedNormal;
  rate.mean = 90.0;
  rate.sd = 45.0;
  rate.min = 0.0;
  rate.max = 360.0;
  dsp.rate_magnitude_degps = rate;
  dsp.rate_direction_given = true;
  dsp.rate_direction = RateDirection::kUniform;
  dsp.inertia_scale = Uniform(0.9, 1.1);

  // The facility: one square plate, two triangles counter-clockwise seen from above.
  TriangleMesh plate{"plate", {{-1, -4, 3}, {7, -4, 3}, {7, 4, 3}, {-1, 4, 3}}, {{{0, 1, 2}}, {{0, 2, 3}}}};
  SurfaceBehaviour bounce;
  bounce.role = SurfaceRole::kRebound;
  bounce.rebound = MakeGenericRebound(0.6);
  c.facility = std::make_shared<Facility>(std::vector<TriangleMesh>{plate}, std::vector<SurfaceBehaviour>{bounce});
  m.env.surfaces = c.facility.get();
  return c;
}

// Shortest text that reads back to exactly v (as the CLI writes its CSV files).
std::string Text(double v) {
  char buf[64];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  return std::string(buf, end);
}

// Receives the finished samples in batches, in sample order, on the calling
// thread (so memory stays bounded by a batch): counts the end reasons and
// contacts, and writes one CSV row per sample when given a stream.
class Tally final : public SampleSink {
 public:
  explicit Tally(std::ostream* csv) : csv_(csv) {
    if (csv_) *csv_ << "sample,end_reason,t_end_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,steps,max_cross_range_m,contacts\n";
  }

  void Consume(const SampleBatch& batch) override {
    std::vector<int> contacts(batch.size(), 0);
    for (const SampleContact& sc : batch.contacts) ++contacts[static_cast<std::size_t>(sc.sample) - batch.begin];
    contacts_ += batch.contacts.size();
    for (std::size_t k = batch.begin; k < batch.end; ++k) {
      const SampleOutcome& o = batch.outcome(k);
      ++reasons_[LaneStatusName(o.status)];
      if (!csv_) continue;
      *csv_ << k << ',' << LaneStatusName(o.status) << ',' << Text(o.t_s);
      for (int i = 0; i < 6; ++i) *csv_ << ',' << Text(o.x.s[i]);  // p_W, v_W
      *csv_ << ',' << Text(o.steps) << ',' << Text(o.max_cross_range_m) << ',' << contacts[k - batch.begin] << '\n';
    }
  }

  const std::map<std::string, int>& reasons() const { return reasons_; }
  std::size_t contacts() const { return contacts_; }

 private:
  std::ostream* csv_;
  std::map<std::string, int> reasons_;
  std::size_t contacts_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  const Case scenario = MakeScenario();
  const CaseSampleSource samples(scenario);

  std::ofstream csv;
  if (argc == 3 && std::string(argv[1]) == "--csv") csv.open(argv[2]);
  Tally tally(csv.is_open() ? &csv : nullptr);
  RunScenarioOptions options;  // all cores; any thread count or batch size gives the same outcomes
  options.batch_samples = 64;
  options.sink = &tally;
  const RunReport report = RunScenario(scenario, samples, options);

  std::printf("dtraj %s %s: %zu of %zu samples flown in %.3f s\n", kVersionString, kGitDescribe, report.finished,
              report.end - report.begin, report.seconds);
  for (const auto& [reason, n] : tally.reasons()) std::printf("  %s: %d\n", reason.c_str(), n);
  std::printf("  %zu contacts with the plate\n", tally.contacts());
  return report.finished == report.end - report.begin ? 0 : 1;
}
