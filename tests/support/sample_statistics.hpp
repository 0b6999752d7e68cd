// Statistical checks of random draws (tests of kernel/sampling.hpp and of a
// case's dispersions): sample moments against analytic ones within 5
// standard errors, the Kolmogorov-Smirnov distance against a distribution
// function (1.95/sqrt(n): about a 0.1 % false alarm rate), and the normal's
// density and distribution functions.
#pragma once

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "kernel/sampling.hpp"
#include "kernel/vec3.hpp"

namespace dtraj::test {

struct Moments {
  double n = 0, mean = 0, var = 0, m4 = 0, min = INFINITY, max = -INFINITY;
};
inline Moments MomentsOf(const std::vector<double>& x) {
  Moments m;
  m.n = static_cast<double>(x.size());
  for (double v : x) {
    m.mean += v;
    m.min = std::min(m.min, v);
    m.max = std::max(m.max, v);
  }
  m.mean /= m.n;
  for (double v : x) {
    const double d = v - m.mean;
    m.var += d * d;
    m.m4 += d * d * d * d;
  }
  m.var /= m.n;
  m.m4 /= m.n;
  return m;
}

// sample mean and variance against the analytic ones, within 5 standard errors
inline void CheckMoments(const std::vector<double>& x, double mean, double var) {
  const Moments m = MomentsOf(x);
  const double se_mean = std::sqrt(var / m.n);
  const double se_var = std::sqrt(std::max(m.m4 - m.var * m.var, 0.0) / m.n);
  CHECK_MESSAGE(std::fabs(m.mean - mean) < 5.0 * se_mean, "mean " << m.mean << " vs " << mean << " (SE " << se_mean << ")");
  CHECK_MESSAGE(std::fabs(m.var - var) < 5.0 * se_var, "variance " << m.var << " vs " << var << " (SE " << se_var << ")");
}

// Kolmogorov-Smirnov distance of the sample from the distribution function F
inline double KsDistance(std::vector<double> x, const std::function<double(double)>& F) {
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double d = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = F(x[i]);
    d = std::max({d, std::fabs(f - static_cast<double>(i) / n), std::fabs(f - static_cast<double>(i + 1) / n)});
  }
  return d;
}
inline double KsLimit(std::size_t n) { return 1.95 / std::sqrt(static_cast<double>(n)); }

// n draws, one from each of samples 0 .. n-1 (stream 3)
inline std::vector<double> Draws(const Distribution& d, int n, std::uint64_t seed = 99) {
  std::vector<double> x;
  x.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    SampleRng rng(seed, static_cast<std::uint64_t>(k), 3);
    x.push_back(d.Sample(&rng));
  }
  return x;
}

inline double Phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }
inline double phi(double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * kPi); }


}  // namespace dtraj::test
