// Precision-driven runs (docs/physics.md §12, "Runs that stop when precise
// enough"): an ensemble is flown in looks n_1 < n_2 < ... < n_J = the
// largest ensemble allowed, a schedule fixed before the first sample, and
// stops at the first look where every target's interval is narrow enough.
//
// An interval that is checked at many looks and reported at the one that
// stopped the run is not a fixed-size interval: the run stops early exactly
// when the samples happen to make it narrow. So each look's interval is the
// exact binomial (Clopper-Pearson) interval at level 1 - alpha / J: each
// misses the probability with chance at most alpha / J, so by the union
// bound the chance that the interval of any look misses it is at most alpha
// (Bonferroni over the planned looks). The interval at the stop therefore
// covers with probability at least 1 - alpha whatever rule chose the stop.
// It is conservative: wider than a fixed run's, by z(alpha / 2J) against
// z(alpha / 2) (2.9 against 1.96 for 14 looks).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "analysis/statistics.hpp"

namespace dtraj {

// The two-sided exact binomial interval of k successes in n trials at level
// 1 - alpha (Clopper and Pearson 1934): the beta quantiles
// [B(alpha/2; k, n-k+1), B(1-alpha/2; k+1, n-k)], 0 at k = 0 and 1 at k = n.
// Its coverage is at least 1 - alpha for every probability. n = 0: NaN.
Proportion ClopperPearson(std::uint64_t k, std::uint64_t n, double alpha);

// The looks of a precision-driven run: the first at `first` samples (or the
// whole ensemble if smaller), each next one `growth` times the last (rounded
// up), the last at max_samples. Each look's interval has level 1 - alpha / J.
struct LookPlan {
  std::vector<std::uint64_t> looks;  // increasing; looks.back() = max_samples
  double alpha = 0.05;               // the level of the reported interval is 1 - alpha
  double look_alpha() const { return alpha / static_cast<double>(looks.size()); }
};
inline constexpr std::uint64_t kFirstLook = 1000;
inline constexpr double kLookGrowth = 1.5;
// Throws std::invalid_argument for max_samples = 0, first = 0, growth <= 1
// or alpha outside (0, 1).
LookPlan PlanLooks(std::uint64_t max_samples, std::uint64_t first = kFirstLook, double growth = kLookGrowth,
                   double alpha = 0.05);

// How narrow a target's interval must be: its half width (hi - lo) / 2 at
// most half_width, or at most rel_half_width times the estimate (never met
// while no sample has the event). Exactly one of the two is > 0.
struct PrecisionGoal {
  double half_width = 0.0;
  double rel_half_width = 0.0;
};
bool GoalMet(const PrecisionGoal& goal, const Proportion& interval);

// One target of a run: an event of the "all" group (EventMatrix's columns)
// and how precisely its probability is wanted.
struct PrecisionTarget {
  std::string event, name;  // ProbabilityRow::event and ::name, e.g. "hit", "vehicle"
  PrecisionGoal goal;
};

// A target at a look: the samples with the event among those flown, and the
// interval of that look (level 1 - plan.look_alpha()).
struct TargetStatus {
  PrecisionTarget target;
  std::uint64_t k = 0, n = 0;
  Proportion interval;  // NaN before the first look
  bool met = false;
};

// The stopping rule's bookkeeping: counts events as the samples come (in
// sample order) and, at each planned look, computes every target's interval
// and whether all are met. Add() takes any number of samples at a time but
// must not step past the next look.
class PrecisionRule {
 public:
  PrecisionRule(std::vector<PrecisionTarget> targets, LookPlan plan);
  const LookPlan& plan() const { return plan_; }
  std::uint64_t samples() const { return n_; }
  std::uint64_t next_look() const;  // the sample count of the next look (max_samples once all are done)
  // `n` more samples, of which has[t] had target t's event (has.size() = targets).
  // At a look, updates the intervals. Throws std::logic_error past the next look.
  void Add(std::uint64_t n, const std::vector<std::uint64_t>& has);
  bool AtLook() const { return looked_ == n_ && n_ > 0; }  // the last Add() ended on a look
  bool AllMet() const;      // at the last look reached, every target met
  bool Exhausted() const { return n_ >= plan_.looks.back(); }
  const std::vector<TargetStatus>& status() const { return status_; }

 private:
  LookPlan plan_;
  std::vector<TargetStatus> status_;
  std::uint64_t n_ = 0, looked_ = 0;
  std::size_t next_ = 0;  // index of the next look
};

}  // namespace dtraj
