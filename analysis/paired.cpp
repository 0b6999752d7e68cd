#include "analysis/paired.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis/statistics.hpp"

namespace dtraj {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double LogChoose(double m, double i) { return std::lgamma(m + 1) - std::lgamma(i + 1) - std::lgamma(m - i + 1); }

}  // namespace

double McNemarExactP(std::uint64_t b, std::uint64_t c) {
  const std::uint64_t m = b + c, k = std::min(b, c);
  if (m == 0 || b == c) return 1.0;
  // P(X <= k) = sum_i C(m, i) / 2^m, summed in logs from its largest term
  // (i = k, as k < m / 2) so that no term underflows before it matters
  const double md = static_cast<double>(m), log_half = md * std::log(0.5);
  const double top = LogChoose(md, static_cast<double>(k)) + log_half;
  double sum = 0;
  for (std::uint64_t i = 0; i <= k; ++i) sum += std::exp(LogChoose(md, static_cast<double>(i)) + log_half - top);
  return std::min(1.0, 2.0 * std::exp(top) * sum);
}

PairedProportions ComparePaired(std::uint64_t n, std::uint64_t both, std::uint64_t only_a, std::uint64_t only_b,
                                double z) {
  if (both + only_a + only_b > n) throw std::invalid_argument("ComparePaired: more samples with the event than pairs");
  PairedProportions r;
  r.n = n;
  r.k_a = both + only_a;
  r.k_b = both + only_b;
  r.only_a = only_a;
  r.only_b = only_b;
  r.p_value = McNemarExactP(only_a, only_b);
  if (n == 0) {
    r.p_a = r.p_b = r.difference = r.lo = r.hi = kNaN;
    return r;
  }
  const Proportion a = WilsonInterval(r.k_a, n, z), b = WilsonInterval(r.k_b, n, z);
  r.p_a = a.p;
  r.p_b = b.p;
  r.difference = a.p - b.p;
  // the correlation of the pairs' two indicators (phi of the 2x2 table);
  // 0 where a margin is empty (then the Wilson limits alone are combined)
  const double A = static_cast<double>(both), B = static_cast<double>(only_a), C = static_cast<double>(only_b),
               D = static_cast<double>(n - both - only_a - only_b);
  const double margins = (A + B) * (C + D) * (A + C) * (B + D);
  const double phi = margins > 0 ? (A * D - B * C) / std::sqrt(margins) : 0.0;
  const double da = a.p - a.lo, ua = a.hi - a.p, db = b.p - b.lo, ub = b.hi - b.p;
  const double lower = std::sqrt(std::max(0.0, da * da - 2 * phi * da * ub + ub * ub));
  const double upper = std::sqrt(std::max(0.0, ua * ua - 2 * phi * ua * db + db * db));
  r.lo = std::max(-1.0, r.difference - lower);
  r.hi = std::min(1.0, r.difference + upper);
  return r;
}

ShadowComparison CompareShadow(const EventMatrix& six, const EventMatrix& three, const std::vector<std::int64_t>& sample,
                               const std::vector<char>& paired) {
  if (six.event != three.event || six.name != three.name || six.records != three.records ||
      sample.size() != six.records || paired.size() != six.records)
    throw std::invalid_argument("CompareShadow: the two modes' event matrices do not pair up");
  ShadowComparison out;
  out.enabled = true;
  const std::size_t nc = six.columns();
  std::vector<std::uint64_t> both(nc, 0), only6(nc, 0), only3(nc, 0);
  for (std::size_t r = 0; r < six.records; ++r) {
    if (!paired[r]) continue;
    ++out.pairs;
    for (std::size_t c = 0; c < nc; ++c) {
      const bool x = six.Has(r, c), y = three.Has(r, c);
      both[c] += x && y;
      only6[c] += x && !y;
      only3[c] += y && !x;
      if (x != y) out.samples.push_back({sample[r], six.event[c], six.name[c], x});
    }
  }
  for (std::size_t c = 0; c < nc; ++c)
    out.rows.push_back({six.event[c], six.name[c], ComparePaired(out.pairs, both[c], only6[c], only3[c])});
  return out;
}

}  // namespace dtraj
