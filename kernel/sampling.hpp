// Sampling maths of the Monte Carlo ensembles: distributions of one random
// quantity, the truncated normal, weighted discrete choices and uniform
// rotations and directions, all drawn from the counter-based streams of
// kernel/random.hpp (so a draw is a pure function of (seed, sample, stream)).
// The case file's [dispersions] (docs/case_format.md) are made of these.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "kernel/quat.hpp"
#include "kernel/random.hpp"

namespace dtraj {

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
  // Importance sampling: the distribution the draws are taken from instead
  // (null: this one). A sample then carries the likelihood ratio of its
  // draws, this density over the proposal's (docs/physics.md, importance
  // sampling). It must cover this distribution's support (Covers).
  std::shared_ptr<const Distribution> proposal;

  // One draw. Uniforms used: fixed 0, uniform 1, normal 2 (Box-Muller),
  // truncated_normal 1 (inverse distribution function), lognormal 2,
  // discrete 1. Deterministic and of bounded work for any valid parameters.
  double Sample(SampleRng* rng) const;
  // The draw of an importance-sampled quantity: from the proposal when there
  // is one, adding ln(this density / the proposal's) at it to *log_weight;
  // else Sample (the weight unchanged).
  double SampleWeighted(SampleRng* rng, double* log_weight) const;
  // ln of the density at x (a discrete distribution: of the probability of
  // the value x); -infinity outside the support. Fixed: 0 at its value.
  double LogDensity(double x) const;
  // Whether this distribution, as a proposal, can stand for `nominal`: it
  // has density (or, discrete, probability) wherever `nominal` has. False
  // for fixed distributions and for a continuous and a discrete one.
  bool Covers(const Distribution& nominal) const;
  // This distribution drawn from `proposal` instead (importance sampling).
  Distribution WithProposal(Distribution proposal) const;

  // Each kind, as a program fills a scenario in code (BuildModel checks the
  // parameters as the case reader does).
  static Distribution Fixed(double value);
  static Distribution Uniform(double min, double max);
  static Distribution Normal(double mean, double sd);
  static Distribution TruncatedNormal(double mean, double sd, double min, double max);
  static Distribution Lognormal(double mu, double sigma);  // of ln X
  // `weights` (one per value, >= 0; empty: equal) become the running sums
  static Distribution Discrete(std::vector<double> values, const std::vector<double>& weights = {});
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

}  // namespace dtraj
