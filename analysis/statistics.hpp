// Ensemble statistics an analyst acts on: event probabilities with their
// confidence intervals, impact densities on each surface and on the ground,
// and cross-range envelopes about the nominal 3-DOF reference trajectory.
// Pure functions of the ensemble's records: no I/O, no engine state.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "analysis/paired.hpp"
#include "analysis/drivers.hpp"
#include "kernel/lane_status.hpp"
#include "kernel/surface_scene.hpp"

namespace dtraj {

// --- building blocks -------------------------------------------------------------

// k successes in n trials: the estimate k/n and the Wilson score interval
// (Wilson 1927) at normal quantile z (1.959963984540054: 95 %). Unlike the
// normal approximation it stays inside [0, 1] and is sound at k = 0 or n.
struct Proportion {
  std::uint64_t k = 0, n = 0;
  double p = 0, lo = 0, hi = 0;  // n = 0: all NaN
  double ess = 0;  // the effective sample size the interval stands on: n, or a weighted estimate's n_eff
};
inline constexpr double kZ95 = 1.959963984540054;
Proportion WilsonInterval(std::uint64_t k, std::uint64_t n, double z = kZ95);

// An importance-sampled probability (docs/physics.md, importance sampling):
// samples with likelihood ratios w[i] (nominal over proposal density), y[i]
// whether sample i had the event. With ratio = false (the whole ensemble)
// the unbiased estimate p = sum(w y) / n, of variance v = sum((w y - p)^2) / n^2;
// with ratio = true (a group: a class, a release, whose share is estimated
// too) the ratio estimate p = sum(w y) / sum(w), of delta-method variance
// v = sum(w^2 (y - p)^2) / sum(w)^2. The interval is Wilson's at the
// effective sample size n_eff = p (1 - p) / v (Korn and Graubard 1998), so
// it stays in [0, 1]; without the event (or with it in every sample) n_eff
// is Kish's (sum w)^2 / sum(w^2). Unit weights give Wilson(k, n) exactly
// in exact arithmetic (n_eff = n). k: the samples with the event. Without
// a positive total weight, or with an infinite one, p, lo, hi and ess are NaN.
Proportion WeightedProportion(const std::vector<double>& w, const std::vector<char>& y, bool ratio, double z = kZ95);

// Kish's effective sample size (sum w)^2 / sum(w^2) of weights (0 for none).
double KishEss(const std::vector<double>& w);

// The q-quantile of weighted values (value, weight >= 0) sorted by value:
// Quantile's rule (type 7) with weights: value i sits at the weight below it
// over the total but the last value's (the first at 0, the last at 1),
// linear between; unit weights give Quantile's values (to round-off). NaN
// for no values.
double WeightedQuantile(const std::vector<std::pair<double, double>>& sorted, double q);

// The q-quantile (q in [0, 1]) of sorted values by linear interpolation
// between order statistics (Hyndman and Fan type 7, numpy's default);
// NaN for no values.
double Quantile(const std::vector<double>& sorted, double q);

// The 1-2-5 number (1, 2 or 5 times a power of ten) at or above x > 0: bin
// sizes and station spacings people can read.
double NiceCeil(double x);

// --- what the statistics are computed from ----------------------------------------

// Index of the ground in ImpactRecord::surface and Zone::surface.
inline constexpr int kGroundSurface = -1;

// A named region of one surface (or of the ground): the contacts (ground:
// end points) inside the axis-aligned box of W.
struct Zone {
  std::string name;
  int surface = kGroundSurface;
  Vec3d min_W{0, 0, 0}, max_W{0, 0, 0};  // [m]
};

// One finished sample.
struct SampleRecord {
  std::int64_t sample = 0;
  int release = 0;  // index into StatisticsInput::release_names
  int debris = 0;   // index into StatisticsInput::debris_names
  double t_release_s = 0.0;  // release time (absolute) [s]
  LaneStatus status = LaneStatus::kTimeLimit;
  Vec3d p_end_W{0, 0, 0};
  bool out_of_table = false;  // spent a step outside its aero table's range
  const float* stations = nullptr;  // station_count signed cross-ranges (NaN where not reached) or null
  double weight = 1.0;  // importance sampling: its likelihood ratio (StatisticsInput::weighted)
};

// One point where a sample reached a surface (contacts and ground ends).
struct ImpactRecord {
  std::int64_t sample = 0;
  int surface = kGroundSurface;
  ContactKind kind = ContactKind::kImpact;
  Vec3d p_W{0, 0, 0};
  Vec3d n_W{0, 0, 1};  // surface normal on the body's side
  double kinetic_energy_J = std::numeric_limits<double>::quiet_NaN();  // before the contact (NaN: not known)
  Vec3d p_S{0, 0, 0};  // the point in the surface's own frame (a moving surface's; unused for a fixed one)
};

struct StatisticsInput {
  std::vector<std::string> release_names, debris_names, surface_names;
  std::uint64_t samples = 0;           // the ensemble's size (records may be fewer: an interrupted run)
  std::vector<SampleRecord> records;   // finished samples
  std::vector<ImpactRecord> contacts;  // facility-surface contacts of those samples (ground ends are added)
  std::vector<bool> surface_moves;     // per surface: it moves (its density is unrolled in its own frame); empty: none
  std::vector<Zone> zones;
  Vec3d up_W{0, 0, 1};                 // against gravity
  Vec3d downrange_W{1, 0, 0}, cross_W{0, 1, 0};  // horizontal axes (SimulationModel::Axes)
  // envelopes: station j at downrange (j + 1) station_step_m; the reference's
  // signed cross-range at each station for every release (NaN: not reached)
  double station_step_m = 0.0;
  int station_count = 0;
  std::vector<std::vector<double>> reference_stations;
  double bin_m = 0.0;                  // impact-density bin; 0: chosen from the spread of the points
  // release-time bins of the "release_time" groups [s]; 0: a 1-2-5 width giving about 10 bins
  double release_time_bin_s = 0.0;
  // > 0: a damage criterion: the "energy" events (a contact with a surface above it) [J]
  double energy_threshold_J = 0.0;
  // importance-sampled draws: every statistic is weighted by the records' weights
  // (probabilities by WeightedProportion, densities by summed weights, percentiles by WeightedQuantile)
  bool weighted = false;
};

// --- results ------------------------------------------------------------------------

// One probability: an event in a group of samples ("all", a debris class or
// a release).
struct ProbabilityRow {
  std::string group;       // "all", "debris", "release" or "release_time"
  std::string group_name;  // "all", the class name, the release id, or the release-time bin "T1:T2" [s) (only
                           // when release times differ)
  std::string event;       // "hit" (a surface or "ground"), "zone", "end" (an end reason, or "out_of_table"), or
                           // "energy" (a contact with the surface `name` above the energy threshold)
  std::string name;        // the surface, zone or end reason
  Proportion prob;
};

// Impacts on one surface binned on a plane: axes u, v in W (coordinates are
// u . p and v . p), nu x nv bins of bin_m from (u0, v0). A moving surface
// (a rising vehicle) is binned in its own frame S, unrolled about S's z
// axis: u = radius_m x azimuth (rad, atan2(y_S, x_S) in [0, 2 pi)), v = z_S
// (the station), radius_m the median distance of its impacts from the axis.
struct ImpactDensity {
  std::string surface;     // surface name or "ground"
  bool unrolled = false;   // a moving surface, binned unrolled in its own frame (u_W, v_W, normal_W unused)
  double radius_m = 0;     // unrolled: the radius that turns azimuth into arc length [m]
  Vec3d u_W{1, 0, 0}, v_W{0, 1, 0}, normal_W{0, 0, 1};
  double u0_m = 0, v0_m = 0, bin_m = 1;
  int nu = 0, nv = 0;
  std::vector<std::uint64_t> counts;  // [iv * nu + iu]
  std::vector<double> weights;        // weighted statistics: the summed likelihood ratios per bin (else empty)
  std::uint64_t impacts = 0;          // points binned
  std::uint64_t samples = 0;          // ensemble samples the density is per
  // expected impacts per m^2 per released body in bin (iu, iv) (weighted: the summed weights per m^2 per body)
  double Density(int iu, int iv) const;
};

// Percentiles of the deviation from the reference at one station.
struct EnvelopeRow {
  std::string release;     // release id, or "all" for the pooled deviations
  int station = 0;
  double downrange_m = 0;
  double reference_m = 0;  // reference cross-range (held at its last value past its end)
  std::uint64_t reached = 0;  // samples that reached the station
  // deviation percentiles 0.5, 5, 25, 50, 75, 95, 99.5: bands 50/90/99 %
  double q[7] = {0, 0, 0, 0, 0, 0, 0};
};
inline constexpr double kEnvelopeQuantiles[7] = {0.005, 0.05, 0.25, 0.5, 0.75, 0.95, 0.995};

// The kinetic energies of the contacts with one surface by one debris class
// ("all": every class): their count, percentiles and largest, and how many
// exceed the energy threshold.
struct EnergyRow {
  std::string surface, debris;
  std::uint64_t impacts = 0;
  std::uint64_t above = 0;  // contacts above the threshold (0 without one)
  // percentiles 5, 25, 50, 75, 95 and the largest [J]
  double q[6] = {0, 0, 0, 0, 0, 0};
};
inline constexpr double kEnergyQuantiles[5] = {0.05, 0.25, 0.5, 0.75, 0.95};

struct EnsembleStatistics {
  std::uint64_t samples = 0, finished = 0;
  bool weighted = false;  // importance-sampled: every estimate weighted (StatisticsInput::weighted)
  double ess = 0;         // weighted: Kish's effective sample size of the finished samples' weights
  std::vector<std::string> surface_names;  // of the input, for the zones' surfaces
  std::vector<Zone> zones;                 // as given
  std::vector<ProbabilityRow> probabilities;
  std::vector<ImpactDensity> densities;  // the ground first, then each surface with impacts
  std::vector<EnvelopeRow> envelopes;
  double energy_threshold_J = 0.0;    // as given (0: none)
  std::vector<EnergyRow> energies;    // per facility surface with contacts: every class, then each class
  ShadowComparison shadow;            // [statistics] shadow_3dof: each event in 6-DOF and 3-DOF (analysis/paired.hpp)
  // the run's id (run/provenance.hpp: its manifest.json holds it too); "" for none. The statistics
  // tables end with a run_id column of it, so that every file names the run it came from.
  std::string run_id;
  // what drives each event (analysis/drivers.hpp): filled by the run layer,
  // which knows the drawn parameters (ComputeStatistics leaves it empty)
  std::vector<DriverRow> drivers;
};

// Which events each finished sample had: one column per event a group's
// probability rows count, in their order (a hit on the ground, then on each
// surface; each zone; each end reason, then "out_of_table_excursion"; with
// an energy threshold, an energetic contact with each surface). What the
// probabilities, a stopping rule and the drivers of an event count.
struct EventMatrix {
  std::vector<std::string> event, name;  // per column: ProbabilityRow::event and ::name
  std::size_t records = 0;               // rows: StatisticsInput::records, in order
  std::vector<char> flags;               // [record * columns() + column]: 1 if the sample had the event

  std::size_t columns() const { return event.size(); }
  bool Has(std::size_t record, std::size_t column) const { return flags[record * columns() + column] != 0; }
  int Find(const std::string& event, const std::string& name) const;  // the column, or -1
};
// Throws std::invalid_argument as ComputeStatistics does.
EventMatrix SampleEvents(const StatisticsInput& in);

// The paired comparison of two modes' events of the same records (six: the
// 6-DOF flights, three: their 3-DOF shadows, row r the same sample in both;
// sample[r] its number, paired[r] whether both modes finished it). Throws
// std::invalid_argument when the matrices differ in columns or rows.
ShadowComparison CompareShadow(const EventMatrix& six, const EventMatrix& three, const std::vector<std::int64_t>& sample,
                               const std::vector<char>& paired);

// Computes every statistic. Throws std::invalid_argument for records that
// name releases, debris classes or surfaces out of range.
EnsembleStatistics ComputeStatistics(const StatisticsInput& in);

// Per facility surface that was hit: the release-time bin (group
// "release_time") with the highest hit probability, the earliest of equals,
// in the order of the surfaces. Empty when the releases share one time.
std::vector<ProbabilityRow> RiskiestReleaseTimes(const EnsembleStatistics& st);

// The reference values at each station, with values past the reference's
// end held at its last reached station (0, the release point, before any).
std::vector<double> HeldReference(const std::vector<double>& reference);

}  // namespace dtraj
