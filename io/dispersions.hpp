// Monte Carlo ensembles of a case: the [monte_carlo] and [dispersions]
// sections (docs/case_format.md; read by io/case_reader.cpp), their
// distributions, and CaseSampleSource, which turns a case into the samples
// the ensemble engine (kernel/ensemble.hpp) flies.
//
// Sample k starts from release k % n_releases and applies the draws of
// SampleRng(seed, k, stream), one stream per dispersed quantity (the
// kStream* ids below), so sample k is a pure function of (case, seed, k):
// reproducible whatever the thread count, and replayable alone.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kernel/ensemble.hpp"
#include "kernel/random.hpp"

namespace dtraj {

struct Case;

enum class DistKind { kFixed, kUniform, kNormal, kTruncatedNormal, kLognormal, kDiscrete };

// The name of a kind as written in case files (`dist = "..."`).
const char* DistKindName(DistKind k);

// One random quantity. The reader validates the parameters (sd > 0,
// min < max, weights >= 0 and not all zero, ...); Sample assumes them.
struct Distribution {
  DistKind kind = DistKind::kFixed;
  double value = 0.0;              // fixed
  double min = 0.0, max = 0.0;     // uniform; the bounds of truncated_normal
  double mean = 0.0, sd = 0.0;     // normal, truncated_normal
  double mu = 0.0, sigma = 0.0;    // lognormal: mean and standard deviation of ln X
  std::vector<double> values;      // discrete
  std::vector<double> cumulative;  // discrete: running sums of the weights (the last one > 0)

  // One draw. Uniforms used: fixed 0, uniform 1, normal 2 (Box-Muller),
  // truncated_normal 1 (inverse distribution function), lognormal 2,
  // discrete 1. Deterministic and of bounded work for any valid parameters.
  double Sample(SampleRng* rng) const;
};

// The distribution of unit * X for X drawn from `d` (unit > 0): how an offset
// given in the case's units (ft, ft/s) is drawn in SI. Every draw is unit
// times the draw of `d` from the same uniforms, to round-off.
Distribution Scaled(Distribution d, double unit);

// Truncated standard normal on [a, b] (a <= b, finite) from one uniform u in
// [0, 1), by the inverse distribution function (increasing in u), computed
// in the tail nearer to the interval so that far tails keep their accuracy.
// Beyond 30 standard deviations it uses the asymptotic tail, whose density
// x exp(-x^2/2) is within (1 + 1/30^2) of the normal's shape there; on
// intervals narrower than 1e-6, the density linearised in the exponent. The
// result is in [a, b].
double TruncatedStandardNormal(double a, double b, double u);

// Index i of the value chosen by u in [0, 1): the first i with
// u * total < cumulative[i] (so zero-weight entries are never chosen).
std::size_t DiscreteIndex(const std::vector<double>& cumulative, double u);

// A rotation uniformly distributed on SO(3) (Haar measure), as a unit
// quaternion from three uniforms (Shoemake, "Uniform random rotations",
// Graphics Gems III, 1992).
Quatd UniformRotation(SampleRng* rng);

// A direction uniformly distributed on the unit sphere from two uniforms
// (z uniform in [-1, 1], azimuth uniform: Archimedes' hat-box theorem).
Vec3d UniformUnitVector(SampleRng* rng);

// [monte_carlo]
struct MonteCarloSpec {
  bool enabled = false;       // the section is present
  std::uint64_t samples = 0;  // ensemble size (> 0)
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
  std::vector<int> debris_classes;                  // classes to choose from (empty: the release's)
  std::vector<double> debris_cumulative;            // running sums of their weights

  bool RateDispersed() const { return rate_magnitude_degps.has_value() || rate_direction_given; }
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

// The samples of a case. Without [monte_carlo], sample k is release k
// exactly (no draws); with it, sample k is release k % n_releases with the
// dispersions applied. Make() is const and thread-safe. The Case must
// outlive the source.
class CaseSampleSource : public SampleSource {
 public:
  explicit CaseSampleSource(const Case& c);

  std::size_t size() const override;
  BodyInit Make(std::size_t k) const override;

  // Names of the drawn parameters Draw() reports, in order (empty without
  // [monte_carlo]); they become columns of the ensemble summary:
  // in the case's units (dx_ft, dvx_ftps, mass_slug with units = "US"):
  //   dx_m dy_m dz_m             position offsets (the axes dispersed)
  //   dvx_mps dvy_mps dvz_mps    velocity offsets (the axes dispersed)
  //   psi0_deg theta0_deg phi0_deg  the initial attitude (any attitude dispersion): the
  //                              Euler angles given (nominal + offsets) or those of the
  //                              uniform draw, relative to the level frame
  //   rate0_degps p0_degps q0_degps r0_degps  the drawn |w_B| (signed) and the initial
  //                              body rates (any rate dispersion)
  //   mass_scale mass_kg, inertia_scale, cm_offset_scale  (each when dispersed)
  // The debris class drawn is reported through debris_index.
  std::vector<std::string> ParameterNames() const;

  // Sample k: its initial state and body, the values of ParameterNames(),
  // the release it starts from (index into Case::releases) and its debris
  // class (index into Case::debris). Any output but `init` may be null.
  void Draw(std::size_t k, BodyInit* init, std::vector<double>* params, int* release_index, int* debris_index) const;

  // The id of sample k in outputs: the release id without [monte_carlo],
  // "sample_K" with it (it names the history file trajectories/<id>.csv).
  std::string SampleId(std::size_t k) const;

  bool monte_carlo() const;

 private:
  const Case& c_;
  std::vector<BodyParams<double>> class_params_;  // per debris class, from [debris]
};

}  // namespace dtraj
