// Embedding dtraj in a C++ program: a Monte Carlo ensemble built in code as a
// Scenario (no input files), checked by BuildModel, flown with RunScenario,
// its samples streamed to a sink. 200 spheres (10 cm, 0.5 kg) are released
// 12 m up in a 4 m/s wind with dispersed position, vertical velocity, attitude, body rates and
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
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dtraj/geometry/facility.hpp"     // Facility: surfaces and what they do to debris
#include "dtraj/kernel/aero_sphere.hpp"    // MakeSphereDatabase: an aero table from a drag curve
#include "dtraj/model/sample_source.hpp"   // CaseSampleSource: sample k of a model, replayable alone
#include "dtraj/model/scenario.hpp"        // Scenario, BuildModel: the run's input, checked
#include "dtraj/run/run_scenario.hpp"      // RunScenario: the ensemble in batches to a SampleSink
#include "dtraj/version.hpp"

namespace {

using namespace dtraj;

// The scenario, filled in code (SI units throughout); BuildModel checks it
// and applies the documented defaults, as the case reader does for case.toml.
Scenario MakeScenario() {
  Scenario s;
  s.name = "embed";

  // Aero: a sphere with CD = 0.47 on S = pi (5 cm)^2, L = 0.1 m, nodes every 30 deg.
  s.databases.push_back(MakeSphereDatabase({0.0}, {0.47}, 0.007853981633974483, 0.1, 30.0, 30.0, "embed example"));

  // Environment: US 1976 atmosphere, a constant wind, flat Earth with standard gravity (the default).
  s.env.atmosphere = AtmosphereKind::kUs76;
  s.env.wind.kind = WindKind::kConstant;
  s.env.wind.v_ref_W = {4.0, 1.0, 0.0};

  // RK4 with a fixed 5 ms step, 10 s at most, ground at z = 0 (the default).
  s.integrator.method = Method::kRk4;
  s.integrator.dt_s = 0.005;
  s.end.t_max_s = 10.0;

  // The debris class: S and L default to the table's; the inertia is about the CM.
  DebrisClass ball;
  ball.name = "debris";
  ball.aero = 0;  // s.databases[0]
  ball.mass_kg = 0.5;
  ball.I_B = {{5e-4, 0, 0, 0, 5e-4, 0, 0, 0, 5e-4}};
  s.debris.push_back(ball);

  // The nominal release: 12 m up, moving at (2, 0, 3) m/s, level, pitching at 30 deg/s.
  Release r;
  r.id = "tower";
  r.debris = 0;
  r.position_W = {0.0, 0.0, 12.0};
  r.velocity = {2.0, 0.0, 3.0};
  r.euler_deg = {0.0, 0.0, 0.0};  // psi, theta, phi from the level frame
  r.rates_degps = {0.0, 30.0, 0.0};
  s.releases.push_back(r);

  // Monte Carlo: 200 samples, each a pure function of (seed, sample number).
  s.monte_carlo = {true, 200, 15};
  DispersionSpec& dsp = s.dispersions;
  dsp.position_m[0] = Distribution::Normal(0.0, 2.0);
  dsp.position_m[1] = Distribution::Normal(0.0, 2.0);
  dsp.velocity_mps[2] = Distribution::Uniform(-1.0, 1.0);
  dsp.attitude = AttitudeDispersion::kUniform;
  dsp.rate_magnitude_degps = Distribution::TruncatedNormal(90.0, 45.0, 0.0, 360.0);  // |w_B| [deg/s]
  dsp.rate_direction_given = true;
  dsp.rate_direction = RateDirection::kUniform;
  dsp.inertia_scale = Distribution::Uniform(0.9, 1.1);

  // The facility: one square plate, two triangles counter-clockwise seen from above.
  TriangleMesh plate{"plate", {{-1, -4, 3}, {7, -4, 3}, {7, 4, 3}, {-1, 4, 3}}, {{{0, 1, 2}}, {{0, 2, 3}}}};
  SurfaceBehaviour bounce;
  bounce.role = SurfaceRole::kRebound;
  bounce.rebound = MakeGenericRebound(0.6);
  s.facility = std::make_shared<Facility>(std::vector<TriangleMesh>{plate}, std::vector<SurfaceBehaviour>{bounce});
  return s;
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
  // throws InputError naming the offending field ("debris[1].inertia: ...")
  const Case model = BuildModel(MakeScenario());
  const CaseSampleSource samples(model);  // sample k of the ensemble, replayable alone

  std::ofstream csv;
  if (argc == 3 && std::string(argv[1]) == "--csv") csv.open(argv[2]);
  Tally tally(csv.is_open() ? &csv : nullptr);
  RunScenarioOptions options;  // all cores; any thread count or batch size gives the same outcomes
  options.batch_samples = 64;
  options.sink = &tally;
  const RunReport report = RunScenario(model, samples, options);

  std::printf("dtraj %s %s: %zu of %zu samples flown in %.3f s\n", kVersionString, kGitDescribe, report.finished,
              report.end - report.begin, report.seconds);
  for (const auto& [reason, n] : tally.reasons()) std::printf("  %s: %d\n", reason.c_str(), n);
  std::printf("  %zu contacts with the plate\n", tally.contacts());
  return report.finished == report.end - report.begin ? 0 : 1;
}
