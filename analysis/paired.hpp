// Paired proportions: one event seen in two modes of the same samples (a
// sample flown in 6-DOF and as its 3-DOF shadow). The test of their
// difference is McNemar's exact one (only the discordant samples carry
// information: under "no difference" each is equally likely to be either
// kind, a binomial at 1/2), and the interval of the difference is
// Newcombe's hybrid score interval for paired proportions (Newcombe 1998,
// Statistics in Medicine 17:2635, method 10): Wilson intervals of the two
// proportions combined with their correlation. docs/case_format.md,
// "Paired 6-DOF / 3-DOF comparison", states both.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dtraj {

struct PairedProportions {
  std::uint64_t n = 0;                   // pairs (samples flown in both modes)
  std::uint64_t k_a = 0, k_b = 0;        // samples with the event in mode a, in mode b
  std::uint64_t only_a = 0, only_b = 0;  // discordant: the event in mode a only (b), in mode b only (c)
  double p_a = 0, p_b = 0;               // k_a / n, k_b / n (n = 0: NaN)
  double difference = 0, lo = 0, hi = 0; // p_a - p_b and its interval (n = 0: NaN)
  double p_value = 1;                    // McNemar exact, two-sided
};

// McNemar's exact test: two-sided p-value of b against b + c at 1/2,
// min(1, 2 P(X <= min(b, c))), X ~ Bin(b + c, 1/2); 1 when b + c = 0.
double McNemarExactP(std::uint64_t b, std::uint64_t c);

// The paired comparison of n pairs of which `both` had the event in both
// modes, `only_a` in a only and `only_b` in b only; interval at normal
// quantile z (default 95 %).
PairedProportions ComparePaired(std::uint64_t n, std::uint64_t both, std::uint64_t only_a, std::uint64_t only_b,
                                double z = 1.959963984540054);

// The 6-DOF/3-DOF comparison of every event of the "all" group.
struct ShadowRow {
  std::string event, name;  // as ProbabilityRow's
  PairedProportions test;   // a: 6-DOF, b: 3-DOF
};
// A sample whose outcome of an event differs between the modes.
struct ShadowSample {
  std::int64_t sample = 0;  // the sample number CompareShadow was given for its record (a run's: the summary's)
  std::string event, name;
  bool in_6dof = true;      // the event happened in 6-DOF only (false: in 3-DOF only)
};
struct ShadowComparison {
  bool enabled = false;     // the run had a shadow
  std::uint64_t pairs = 0;  // samples finished in both modes
  std::vector<ShadowRow> rows;
  std::vector<ShadowSample> samples;  // by sample, then event column
};

}  // namespace dtraj
