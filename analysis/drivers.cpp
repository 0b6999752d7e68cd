#include "analysis/drivers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "analysis/statistics.hpp"

namespace dtraj {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One parameter cut into bins, for every event.
struct Binned {
  std::vector<int> bin;  // per record
  int bins = 0;
};

bool Same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// NaN last
bool Before(double a, double b) { return a < b || (!std::isnan(a) && std::isnan(b)); }

void Quantiles(std::vector<double> sorted, double* q) {
  while (!sorted.empty() && std::isnan(sorted.back())) sorted.pop_back();  // NaN values (sorted last) are left out
  for (int i = 0; i < 5; ++i) q[i] = Quantile(sorted, kDriverQuantiles[i]);
}

// Equal-count bins of the sorted values, each bin extended over the ties at
// its end (a value is never split between bins: a parameter with a few
// values gets one bin per value); the values' quantiles into q_all.
Binned BinNumbers(const DriverInput& in, std::size_t p, std::size_t n, double* q_all) {
  Binned b;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto key = [&](std::size_t r) { return in.At(r, p); };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return Before(key(x), key(y)); });
  const std::size_t target = static_cast<std::size_t>(DriverBins(n));
  b.bin.assign(n, 0);
  std::size_t i = 0;
  while (i < n) {
    // this bin's share ends at ceil((bins + 1) n / target), then runs over ties
    std::size_t end = std::max(i + 1, ((static_cast<std::size_t>(b.bins) + 1) * n + target - 1) / target);
    end = std::min(end, n);
    while (end < n && Same(key(order[end]), key(order[end - 1]))) ++end;
    for (; i < end; ++i) b.bin[order[i]] = b.bins;
    ++b.bins;
  }
  std::vector<double> sorted(n);
  for (std::size_t j = 0; j < n; ++j) sorted[j] = key(order[j]);
  Quantiles(std::move(sorted), q_all);
  return b;
}

Binned BinCategories(const DriverInput& in, std::size_t p, std::size_t n) {
  const std::size_t nc = in.categories[p].size();
  std::vector<int> label(nc, -1);  // category -> bin, in order of the categories present
  Binned b;
  b.bin.resize(n);
  std::vector<char> present(nc, 0);
  for (std::size_t r = 0; r < n; ++r) {
    const double v = in.At(r, p);
    if (!(v >= 0 && v < static_cast<double>(nc)) || v != std::floor(v))
      throw std::invalid_argument("ComputeDrivers: parameter " + in.names[p] + " has a value that is no category");
    present[static_cast<std::size_t>(v)] = 1;
  }
  for (std::size_t c = 0; c < nc; ++c)
    if (present[c]) label[c] = b.bins++;
  for (std::size_t r = 0; r < n; ++r) b.bin[r] = label[static_cast<std::size_t>(in.At(r, p))];
  return b;
}

// The index of the indicator y(r) over bins (FirstOrderIndex).
template <class Y>
double Index(std::size_t n, Y y, const std::vector<int>& bin, int bins) {
  if (n < 2 || bins < 1) return 0.0;
  std::vector<double> nb(static_cast<std::size_t>(bins), 0.0), kb(static_cast<std::size_t>(bins), 0.0);
  double k = 0;
  for (std::size_t r = 0; r < n; ++r) {
    nb[static_cast<std::size_t>(bin[r])] += 1;
    if (y(r)) kb[static_cast<std::size_t>(bin[r])] += 1, k += 1;
  }
  const double N = static_cast<double>(n), p = k / N, var = p * (1 - p);
  if (!(var > 0)) return 0.0;
  double between = 0;  // sum_b n_b (ybar_b - ybar)^2 / N
  for (std::size_t b = 0; b < nb.size(); ++b)
    if (nb[b] > 0) between += nb[b] * (kb[b] / nb[b] - p) * (kb[b] / nb[b] - p);
  between /= N;
  // over the orders of the samples, independence gives E[between / var] = (bins - 1) / (N - 1) exactly
  const double s = between / var - (bins - 1) / (N - 1);
  return std::clamp(s, 0.0, 1.0);
}

// The end-reason columns that repeat an earlier column (ending on the ground
// is hitting it; ending on a target is hitting that target).
bool RepeatsEarlier(const EventMatrix& m, std::size_t c) {
  if (m.event[c] != "end") return false;
  for (std::size_t e = 0; e < c; ++e) {
    bool same = true;
    for (std::size_t r = 0; r < m.records && same; ++r) same = m.Has(r, c) == m.Has(r, e);
    if (same) return true;
  }
  return false;
}

}  // namespace

int DriverBins(std::size_t n) {
  return std::max(2, static_cast<int>(std::lround(std::cbrt(static_cast<double>(n)))));
}

double FirstOrderIndex(const std::vector<char>& y, const std::vector<int>& bin, int bins) {
  return Index(y.size(), [&](std::size_t r) { return y[r] != 0; }, bin, bins);
}

std::vector<DriverRow> ComputeDrivers(const DriverInput& in, const EventMatrix& events) {
  const std::size_t n = events.records, np = in.parameters();
  if (in.values.size() != n * np || in.categories.size() != np)
    throw std::invalid_argument("ComputeDrivers: the parameter values do not match the event matrix's records");
  std::vector<DriverRow> out;
  if (n < 2 || np == 0) return out;

  // the events: some but not all records had them, and not a repeated end reason
  std::vector<std::size_t> kept;
  std::vector<std::uint64_t> count;
  for (std::size_t c = 0; c < events.columns(); ++c) {
    std::uint64_t k = 0;
    for (std::size_t r = 0; r < n; ++r) k += events.Has(r, c) ? 1 : 0;
    if (k == 0 || k == n || RepeatsEarlier(events, c)) continue;
    kept.push_back(c);
    count.push_back(k);
  }
  std::vector<std::vector<DriverRow>> rows(kept.size());  // per kept event, per parameter

  for (std::size_t p = 0; p < np; ++p) {
    const bool categorical = !in.categories[p].empty();
    DriverRow base;
    base.parameter = in.names[p];
    base.samples = n;
    const Binned b = categorical ? BinCategories(in, p, n) : BinNumbers(in, p, n, base.q_all);
    base.bins = b.bins;
    base.null_sd = std::sqrt(2.0 * (b.bins - 1)) / static_cast<double>(n - 1);
    if (categorical) std::fill(base.q_all, base.q_all + 5, kNaN), std::fill(base.q_event, base.q_event + 5, kNaN);
    else base.category_share_event = base.category_share_all = kNaN;

    for (std::size_t e = 0; e < kept.size(); ++e) {
      const std::size_t c = kept[e];
      const std::uint64_t k = count[e];
      DriverRow row = base;
      row.event = events.event[c];
      row.name = events.name[c];
      row.samples_with_event = k;
      row.first_order_index = Index(n, [&](std::size_t r) { return events.Has(r, c); }, b.bin, b.bins);
      if (!categorical) {
        std::vector<double> v;
        v.reserve(k);
        for (std::size_t r = 0; r < n; ++r)
          if (events.Has(r, c)) v.push_back(in.At(r, p));
        std::sort(v.begin(), v.end(), Before);
        Quantiles(std::move(v), row.q_event);
      } else {
        const std::vector<std::string>& names = in.categories[p];
        std::vector<std::uint64_t> with(names.size(), 0), every(names.size(), 0);
        for (std::size_t r = 0; r < n; ++r) {
          const std::size_t cat = static_cast<std::size_t>(in.At(r, p));
          ++every[cat];
          if (events.Has(r, c)) ++with[cat];
        }
        const std::size_t top = static_cast<std::size_t>(std::max_element(with.begin(), with.end()) - with.begin());
        row.category = names[top];
        row.category_share_event = static_cast<double>(with[top]) / static_cast<double>(k);
        row.category_share_all = static_cast<double>(every[top]) / static_cast<double>(n);
      }
      rows[e].push_back(row);
    }
  }

  for (std::vector<DriverRow>& ev : rows) {
    std::vector<std::size_t> order(np);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return ev[a].first_order_index > ev[b].first_order_index;
    });
    for (std::size_t i = 0; i < np; ++i) {
      ev[order[i]].rank = static_cast<int>(i + 1);
      out.push_back(ev[order[i]]);
    }
  }
  return out;
}

}  // namespace dtraj
