#include "analysis/sequential.hpp"

#include <boost/math/special_functions/beta.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace dtraj {

Proportion ClopperPearson(std::uint64_t k, std::uint64_t n, double alpha) {
  Proportion r;
  r.k = k;
  r.n = n;
  if (n == 0 || k > n) {
    r.p = r.lo = r.hi = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  const double kk = static_cast<double>(k), nn = static_cast<double>(n);
  r.p = kk / nn;
  // the inverse regularized incomplete beta: Boost.Math (accurate to a few ulp far into the tails)
  r.lo = k == 0 ? 0.0 : boost::math::ibeta_inv(kk, nn - kk + 1.0, alpha / 2.0);
  r.hi = k == n ? 1.0 : boost::math::ibeta_inv(kk + 1.0, nn - kk, 1.0 - alpha / 2.0);
  return r;
}

LookPlan PlanLooks(std::uint64_t max_samples, std::uint64_t first, double growth, double alpha) {
  if (max_samples == 0 || first == 0 || !(growth > 1.0) || !(alpha > 0.0 && alpha < 1.0))
    throw std::invalid_argument("PlanLooks: expected max_samples >= 1, first >= 1, growth > 1 and 0 < alpha < 1");
  LookPlan plan;
  plan.alpha = alpha;
  double next = static_cast<double>(first);
  while (next < static_cast<double>(max_samples)) {
    const auto look = static_cast<std::uint64_t>(std::ceil(next));
    if (plan.looks.empty() || look > plan.looks.back()) plan.looks.push_back(look);
    next = std::ceil(next * growth);
  }
  plan.looks.push_back(max_samples);
  return plan;
}

bool GoalMet(const PrecisionGoal& goal, const Proportion& interval) {
  if (!(interval.n > 0)) return false;
  const double half = (interval.hi - interval.lo) / 2.0;
  if (goal.half_width > 0.0) return half <= goal.half_width;
  return interval.k > 0 && half <= goal.rel_half_width * interval.p;
}

PrecisionRule::PrecisionRule(std::vector<PrecisionTarget> targets, LookPlan plan) : plan_(std::move(plan)) {
  for (PrecisionTarget& t : targets) {
    TargetStatus s;
    s.target = std::move(t);
    s.interval = ClopperPearson(0, 0, plan_.look_alpha());
    status_.push_back(std::move(s));
  }
}

std::uint64_t PrecisionRule::next_look() const {
  return next_ < plan_.looks.size() ? plan_.looks[next_] : plan_.looks.back();
}

void PrecisionRule::Add(std::uint64_t n, const std::vector<std::uint64_t>& has) {
  if (has.size() != status_.size()) throw std::logic_error("PrecisionRule::Add: one count per target expected");
  if (n_ + n > next_look() || (Exhausted() && n > 0))
    throw std::logic_error("PrecisionRule::Add: the samples step past the next look at " + std::to_string(next_look()));
  n_ += n;
  for (std::size_t t = 0; t < status_.size(); ++t) {
    status_[t].k += has[t];
    status_[t].n = n_;
  }
  if (n_ == next_look() && next_ < plan_.looks.size()) {
    for (TargetStatus& s : status_) {
      s.interval = ClopperPearson(s.k, s.n, plan_.look_alpha());
      s.met = GoalMet(s.target.goal, s.interval);
    }
    looked_ = n_;
    ++next_;
  }
}

bool PrecisionRule::AllMet() const {
  if (looked_ == 0) return false;
  for (const TargetStatus& s : status_)
    if (!s.met) return false;
  return true;
}

}  // namespace dtraj
