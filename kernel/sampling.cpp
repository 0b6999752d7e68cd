// Sampling maths (kernel/sampling.hpp).
#include "kernel/sampling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace dtraj {

namespace {

// Beyond this many standard deviations the truncated normal uses its
// asymptotic tail (the inverse distribution function runs out of range
// near 37, where Phi underflows).
constexpr double kTailStart = 30.0;

// Truncation intervals narrower than this (in standard deviations) are
// sampled by a linearised density instead of differences of Phi.
constexpr double kNarrow = 1e-6;

// Standardised bounds are kept finite: an infinite one (a bound over 1e300
// standard deviations away) acts as 1e300.
constexpr double kFarBound = 1e300;

// Truncated standard normal on [a, b] with a < b <= 0 (the lower side), by
// the inverse distribution function at v in [0, 1] (increasing in v).
double LowerTruncatedNormal(double a, double b, double v) {
  if (b < -kTailStart) {
    // Asymptotic tail: y = -x in [t, s] with density ~ y exp(-y^2 / 2),
    // whose distribution function inverts in closed form; v = 1 gives y = t.
    const double t = -b, s = -a;
    const double w = -std::expm1(-0.5 * (s - t) * (s + t));  // 1 - exp(-(s^2 - t^2) / 2)
    const double y = std::sqrt(t * t - 2.0 * std::log1p(-(1.0 - v) * w));
    return -std::clamp(y, t, s);
  }
  const double pa = StandardNormalCdf(a), pb = StandardNormalCdf(b);
  return StandardNormalQuantile(pa + v * (pb - pa));
}

// Truncated standard normal on a narrow [a, b] with a + b >= 0, where
// differences of Phi lose their digits: the density exp(-x^2 / 2) is
// exp(-m (x - a)) there to within a factor 1 + (b - a)^2 / 8, m >= 0 the
// midpoint, and that inverts in closed form (increasing in v in [0, 1]).
double NarrowTruncatedNormal(double a, double b, double v) {
  const double m = 0.5 * (a + b), w = b - a;
  if (m * w == 0.0) return a + v * w;
  return a - std::log1p(v * std::expm1(-m * w)) / m;
}

}  // namespace

const char* DistKindName(DistKind k) {
  switch (k) {
    case DistKind::kFixed: return "fixed";
    case DistKind::kUniform: return "uniform";
    case DistKind::kNormal: return "normal";
    case DistKind::kTruncatedNormal: return "truncated_normal";
    case DistKind::kLognormal: return "lognormal";
    case DistKind::kDiscrete: return "discrete";
  }
  return "unknown";
}

double TruncatedStandardNormal(double a, double b, double u) {
  double x;
  if (b - a < kNarrow) {
    x = 0.5 * (a + b) >= 0.0 ? NarrowTruncatedNormal(a, b, u) : -NarrowTruncatedNormal(-b, -a, 1.0 - u);
  } else if (a >= 0.0) {
    // Work on the side of the mean that holds the interval's nearer end, so
    // that Phi is evaluated where it is small and keeps its relative accuracy
    // (X on [a, b] is -X on [-b, -a]).
    x = -LowerTruncatedNormal(-b, -a, 1.0 - u);  // 1 - u is exact: x stays increasing in u
  } else if (b <= 0.0) {
    x = LowerTruncatedNormal(a, b, u);
  } else {
    // the interval holds the mean: Phi is well conditioned at both ends
    const double pa = StandardNormalCdf(a), pb = StandardNormalCdf(b);
    x = StandardNormalQuantile(pa + u * (pb - pa));
  }
  return std::clamp(x, a, b);
}

std::size_t DiscreteIndex(const std::vector<double>& cumulative, double u) {
  const double target = u * cumulative.back();
  std::size_t i = static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), target) -
                                           cumulative.begin());
  // u * total may round up to total: take the last entry of nonzero weight
  if (i >= cumulative.size()) {
    i = cumulative.size() - 1;
    while (i > 0 && cumulative[i - 1] == cumulative[i]) --i;
  }
  return i;
}

Distribution Distribution::Fixed(double value) {
  Distribution d;
  d.value = value;
  return d;
}

Distribution Distribution::Uniform(double min, double max) {
  Distribution d;
  d.kind = DistKind::kUniform;
  d.min = min;
  d.max = max;
  return d;
}

Distribution Distribution::Normal(double mean, double sd) {
  Distribution d;
  d.kind = DistKind::kNormal;
  d.mean = mean;
  d.sd = sd;
  return d;
}

Distribution Distribution::TruncatedNormal(double mean, double sd, double min, double max) {
  Distribution d = Normal(mean, sd);
  d.kind = DistKind::kTruncatedNormal;
  d.min = min;
  d.max = max;
  return d;
}

Distribution Distribution::Lognormal(double mu, double sigma) {
  Distribution d;
  d.kind = DistKind::kLognormal;
  d.mu = mu;
  d.sigma = sigma;
  return d;
}

Distribution Distribution::Discrete(std::vector<double> values, const std::vector<double>& weights) {
  Distribution d;
  d.kind = DistKind::kDiscrete;
  double sum = 0.0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    sum += weights.empty() ? 1.0 : i < weights.size() ? weights[i] : 0.0;
    d.cumulative.push_back(sum);
  }
  d.values = std::move(values);
  return d;
}

double Distribution::Sample(SampleRng* rng) const {
  switch (kind) {
    case DistKind::kFixed: return value;
    case DistKind::kUniform: return std::min(min + (max - min) * rng->Uniform01(), max);
    case DistKind::kNormal: return mean + sd * rng->Normal();
    case DistKind::kTruncatedNormal: {
      const double a = std::clamp((min - mean) / sd, -kFarBound, kFarBound);
      const double b = std::clamp((max - mean) / sd, -kFarBound, kFarBound);
      return std::clamp(mean + sd * TruncatedStandardNormal(a, b, rng->Uniform01()), min, max);
    }
    case DistKind::kLognormal: return std::exp(mu + sigma * rng->Normal());
    case DistKind::kDiscrete: return values[DiscreteIndex(cumulative, rng->Uniform01())];
  }
  return value;
}

double Distribution::SampleWeighted(SampleRng* rng, double* log_weight) const {
  if (!proposal) return Sample(rng);
  const double x = proposal->Sample(rng);
  *log_weight += LogDensity(x) - proposal->LogDensity(x);
  return x;
}

namespace {

constexpr double kLogSqrt2Pi = 0.91893853320467274178;  // ln sqrt(2 pi)

// ln P(a <= Z <= b) of a standard normal Z (a < b), accurate far in either
// tail: the mass from the tail nearer the interval, by erfc; beyond where
// erfc underflows, Mills' ratio (ln phi(a) - ln a, a -> +inf).
double LogNormalMass(double a, double b) {
  if (a < -b) std::swap(a, b), a = -a, b = -b;  // the mirror image: now a >= -b, the interval leans right
  const double tail_a = 0.5 * std::erfc(a / std::sqrt(2.0)), tail_b = 0.5 * std::erfc(b / std::sqrt(2.0));
  const double mass = tail_a - tail_b;
  if (mass > 1e-300) return std::log(mass);
  if (a > 0.0) return -0.5 * a * a - kLogSqrt2Pi - std::log(a);  // far right: P(Z >= a) ~ phi(a) / a (b further)
  const double c = 0.5 * (a + b);  // a sliver about the middle: its width times the density there
  return std::log(b - a) - 0.5 * c * c - kLogSqrt2Pi;
}

// the support [lo, hi] of a continuous distribution
void SupportOf(const Distribution& d, double* lo, double* hi) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  switch (d.kind) {
    case DistKind::kUniform:
    case DistKind::kTruncatedNormal: *lo = d.min, *hi = d.max; return;
    case DistKind::kLognormal: *lo = 0.0, *hi = kInf; return;
    default: *lo = -kInf, *hi = kInf; return;
  }
}

}  // namespace

double Distribution::LogDensity(double x) const {
  constexpr double kNegInf = -std::numeric_limits<double>::infinity();
  switch (kind) {
    case DistKind::kFixed: return x == value ? 0.0 : kNegInf;
    case DistKind::kUniform: return x >= min && x <= max ? -std::log(max - min) : kNegInf;
    case DistKind::kNormal: {
      const double z = (x - mean) / sd;
      return -0.5 * z * z - std::log(sd) - kLogSqrt2Pi;
    }
    case DistKind::kTruncatedNormal: {
      if (!(x >= min && x <= max)) return kNegInf;
      const double z = (x - mean) / sd;
      return -0.5 * z * z - std::log(sd) - kLogSqrt2Pi - LogNormalMass((min - mean) / sd, (max - mean) / sd);
    }
    case DistKind::kLognormal: {
      if (!(x > 0.0)) return kNegInf;
      const double z = (std::log(x) - mu) / sigma;
      return -0.5 * z * z - std::log(x * sigma) - kLogSqrt2Pi;
    }
    case DistKind::kDiscrete: {
      double p = 0.0, prev = 0.0;
      for (std::size_t i = 0; i < values.size(); ++i) {
        if (values[i] == x) p += cumulative[i] - prev;
        prev = cumulative[i];
      }
      return p > 0.0 ? std::log(p / cumulative.back()) : kNegInf;
    }
  }
  return kNegInf;
}

bool Distribution::Covers(const Distribution& nominal) const {
  if (kind == DistKind::kFixed || nominal.kind == DistKind::kFixed) return false;
  if ((kind == DistKind::kDiscrete) != (nominal.kind == DistKind::kDiscrete)) return false;
  if (kind == DistKind::kDiscrete) {  // every value the nominal can draw, this can
    double prev = 0.0;
    for (std::size_t i = 0; i < nominal.values.size(); ++i) {
      const bool drawn = nominal.cumulative[i] > prev;
      prev = nominal.cumulative[i];
      if (drawn && !std::isfinite(LogDensity(nominal.values[i]))) return false;
    }
    return true;
  }
  double lo = 0, hi = 0, nlo = 0, nhi = 0;
  SupportOf(*this, &lo, &hi);
  SupportOf(nominal, &nlo, &nhi);
  return lo <= nlo && hi >= nhi;
}

Distribution Distribution::WithProposal(Distribution p) const {
  Distribution d = *this;
  p.proposal = nullptr;
  d.proposal = std::make_shared<const Distribution>(std::move(p));
  return d;
}

Distribution Scaled(Distribution d, double unit) {
  if (d.proposal) d.proposal = std::make_shared<const Distribution>(Scaled(*d.proposal, unit));
  d.value *= unit;
  d.min *= unit;
  d.max *= unit;
  d.mean *= unit;
  d.sd *= unit;
  d.mu += std::log(unit);  // ln(unit X) = ln(unit) + ln X; sigma is unchanged
  for (double& v : d.values) v *= unit;
  return d;
}

Quatd UniformRotation(SampleRng* rng) {
  const double u1 = rng->Uniform01(), u2 = rng->Uniform01(), u3 = rng->Uniform01();
  const double r1 = std::sqrt(1.0 - u1), r2 = std::sqrt(u1);
  const double t1 = 2.0 * kPi * u2, t2 = 2.0 * kPi * u3;
  return Normalized(Quatd{r2 * std::cos(t2), r1 * std::sin(t1), r1 * std::cos(t1), r2 * std::sin(t2)});
}

Vec3d UniformUnitVector(SampleRng* rng) {
  const double z = 2.0 * rng->Uniform01() - 1.0;
  const double phi = 2.0 * kPi * rng->Uniform01();
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

}  // namespace dtraj
