// The Monte Carlo part of a model: the ensemble ([monte_carlo]) and the
// dispersed quantities ([dispersions], docs/case_format.md) with the stream
// ids their draws use. Sample k of an ensemble starts from release
// k % n_releases and applies the draws of SampleRng(seed, k, stream), one
// stream per dispersed quantity, so sample k is a pure function of
// (model, seed, k): reproducible whatever the thread count, and replayable alone.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kernel/sampling.hpp"

namespace dtraj {

// [monte_carlo] target: run until this event's 95 % interval is narrow
// enough (analysis/sequential.hpp). A case with targets is a
// precision-driven run: it flies samples 0, 1, ... of the ensemble of
// MonteCarloSpec::samples in looks until every target is met. `event` and `name` are those of the
// probabilities ("hit" and a surface or "ground", "zone", "energy", "end").
struct PrecisionTargetSpec {
  std::string event, name;
  double half_width = 0.0;      // > 0: an absolute half width
  double rel_half_width = 0.0;  // > 0: a half width relative to the estimate
};

// [monte_carlo] auto_proposal: importance sampling with proposals found by
// the cross-entropy method (run/auto_proposal.hpp): pilot runs of `pilot`
// samples, each moving every dispersed quantity's proposal toward the
// samples with the event (`event`, `name` as a target's).
struct AutoProposalSpec {
  std::string event, name;
  std::uint64_t pilot = 2000;     // samples per pilot run
  int iterations = 3;             // pilot runs (updates)
  double smoothing = 0.7;         // weight of each update against the proposal before it, in (0, 1]
  std::uint64_t min_events = 20;  // a pilot with fewer samples with the event cannot update: an error
};

// [monte_carlo]
struct MonteCarloSpec {
  bool enabled = false;       // the section is present
  std::uint64_t samples = 0;  // ensemble size (> 0); with targets (Case::targets), the most a run flies (max_samples)
  std::uint64_t seed = 0;     // Philox key
};

enum class AttitudeDispersion {
  kNone,     // the release's attitude
  kUniform,  // uniformly random on SO(3), replacing the release's
  kEuler,    // offsets added to the release's Euler angles (each optional)
};
enum class RateDirection {
  kNominal,  // along the release's body rate vector
  kUniform,  // uniform on the unit sphere, in body axes
};

// [dispersions]: every entry optional; absent means "the release's value".
struct DispersionSpec {
  std::optional<Distribution> position_m[3];        // offsets along world x, y, z [m]
  std::optional<Distribution> velocity_mps[3];      // offsets along world x, y, z [m/s]
  AttitudeDispersion attitude = AttitudeDispersion::kNone;
  std::optional<Distribution> euler_deg[3];         // kEuler: offsets of psi, theta, phi [deg]
  std::optional<Distribution> rate_magnitude_degps; // |w_B| [deg/s] (a negative draw reverses w_B)
  bool rate_direction_given = false;
  RateDirection rate_direction = RateDirection::kNominal;
  std::optional<Distribution> mass_scale;           // factor on the mass
  std::optional<Distribution> inertia_scale;        // factor on the whole inertia tensor
  std::optional<Distribution> cm_offset_scale;      // factor on the CM offset vector
  std::optional<Distribution> release_time_s;       // offset added to the release's time [s]
  std::vector<int> debris_classes;                  // classes to choose from (empty: the release's)
  std::vector<double> debris_cumulative;            // running sums of their weights
  // importance sampling of the class: the running sums of the weights it is
  // drawn with instead (empty: the nominal weights)
  std::vector<double> debris_proposal_cumulative;

  bool RateDispersed() const { return rate_magnitude_degps.has_value() || rate_direction_given; }
  // Some quantity is drawn from a proposal (Distribution::proposal, or the
  // class's proposal weights): every sample carries its likelihood ratio.
  bool Weighted() const {
    const auto has = [](const std::optional<Distribution>& d) { return d && d->proposal; };
    bool any = !debris_proposal_cumulative.empty() || has(rate_magnitude_degps) || has(mass_scale) ||
               has(inertia_scale) || has(cm_offset_scale) || has(release_time_s);
    for (int i = 0; i < 3; ++i) any = any || has(position_m[i]) || has(velocity_mps[i]) || has(euler_deg[i]);
    return any;
  }
};

// Stream ids of SampleRng per dispersed quantity (docs/case_format.md).
// Fixed ids, so that each quantity's draws do not depend on which others are
// dispersed. Position and velocity use id + axis (0, 1, 2), Euler offsets
// id + angle (psi, theta, phi); a uniform attitude draws three uniforms and a
// uniform rate direction two from their one stream.
inline constexpr std::uint32_t kStreamDebris = 1;
inline constexpr std::uint32_t kStreamPosition = 2;  // 2, 3, 4
inline constexpr std::uint32_t kStreamVelocity = 5;  // 5, 6, 7
inline constexpr std::uint32_t kStreamAttitude = 8;  // 8 (uniform), or 8, 9, 10 (Euler offsets)
inline constexpr std::uint32_t kStreamRateMagnitude = 11;
inline constexpr std::uint32_t kStreamRateDirection = 12;
inline constexpr std::uint32_t kStreamMassScale = 13;
inline constexpr std::uint32_t kStreamInertiaScale = 14;
inline constexpr std::uint32_t kStreamCmOffsetScale = 15;
inline constexpr std::uint32_t kStreamReleaseTime = 16;

}  // namespace dtraj
