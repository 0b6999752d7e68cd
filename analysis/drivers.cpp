#include "analysis/drivers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "analysis/statistics.hpp"

namespace dtraj {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One parameter cut into bins once, for every event.
struct Binned {
  std::vector<int> bin;      // per record
  int bins = 0;
  std::vector<double> sorted;  // the values in order (numbers; NaN last)
};

bool Same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// Equal-count bins of the sorted values, each bin extended over the ties at
// its end (a value is never split between bins: a parameter with a few
// values gets one bin per value).
Binned BinNumbers(const DriverInput& in, std::size_t p, std::size_t n) {
  Binned b;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto key = [&](std::size_t r) { return in.At(r, p); };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    const double a = key(x), c = key(y);
    if (std::isnan(a) || std::isnan(c)) return !std::isnan(a) && std::isnan(c);
    return a < c;
  });
  const std::size_t target = static_cast<std::size_t>(DriverBins(n));
  b.bin.assign(n, 0);
  b.sorted.resize(n);
  std::size_t i = 0;
  while (i < n) {
    // this bin's share ends at ceil((bins + 1) n / target), then runs over ties
    std::size_t end = std::max(i + 1, ((static_cast<std::size_t>(b.bins) + 1) * n + target - 1) / target);
    end = std::min(end, n);
    while (end < n && Same(key(order[end]), key(order[end - 1]))) ++end;
    for (; i < end; ++i) {
      b.bin[order[i]] = b.bins;
      b.sorted[i] = key(order[i]);
    }
    ++b.bins;
  }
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

void Quantiles(const std::vector<double>& sorted, double* q) {
  // NaN values (sorted last) are left out
  std::size_t finite = sorted.size();
  while (finite > 0 && std::isnan(sorted[finite - 1])) --finite;
  const std::vector<double> v(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(finite));
  for (int i = 0; i < 5; ++i) q[i] = Quantile(v, kDriverQuantiles[i]);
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
  const std::size_t n = y.size();
  if (n < 2 || bins < 1) return 0.0;
  std::vector<double> nb(static_cast<std::size_t>(bins), 0.0), kb(static_cast<std::size_t>(bins), 0.0);
  double k = 0;
  for (std::size_t r = 0; r < n; ++r) {
    nb[static_cast<std::size_t>(bin[r])] += 1;
    if (y[r]) kb[static_cast<std::size_t>(bin[r])] += 1, k += 1;
  }
  const double N = static_cast<double>(n), p = k / N, var = p * (1 - p);
  if (!(var > 0)) return 0.0;
  double between = 0;  // sum_b n_b (ybar_b - ybar)^2 / N
  for (std::size_t b = 0; b < nb.size(); ++b)
    if (nb[b] > 0) between += nb[b] * (kb[b] / nb[b] - p) * (kb[b] / nb[b] - p);
  between /= N;
  // under independence E[between] = (bins - 1) / N * (N var / (N - 1))
  const double s = between / var - (bins - 1) / (N - 1);
  return std::clamp(s, 0.0, 1.0);
}

std::vector<DriverRow> ComputeDrivers(const DriverInput& in, const EventMatrix& events) {
  const std::size_t n = events.records, np = in.parameters();
  if (in.values.size() != n * np || in.categories.size() != np)
    throw std::invalid_argument("ComputeDrivers: the parameter values do not match the event matrix's records");
  std::vector<DriverRow> out;
  if (n < 2 || np == 0) return out;

  std::vector<Binned> binned;
  std::vector<DriverRow> all(np);  // per parameter: what every event shares
  for (std::size_t p = 0; p < np; ++p) {
    const bool categorical = !in.categories[p].empty();
    binned.push_back(categorical ? BinCategories(in, p, n) : BinNumbers(in, p, n));
    DriverRow& a = all[p];
    a.parameter = in.names[p];
    a.samples = n;
    a.bins = binned[p].bins;
    a.null_sd = std::sqrt(2.0 * (a.bins - 1)) / static_cast<double>(n - 1);
    if (categorical) std::fill(a.q_all, a.q_all + 5, kNaN), std::fill(a.q_event, a.q_event + 5, kNaN);
    else Quantiles(binned[p].sorted, a.q_all);
  }

  std::vector<char> y(n);
  for (std::size_t c = 0; c < events.columns(); ++c) {
    std::uint64_t k = 0;
    for (std::size_t r = 0; r < n; ++r) {
      y[r] = events.Has(r, c) ? 1 : 0;
      if (y[r]) ++k;
    }
    if (k == 0 || k == n || RepeatsEarlier(events, c)) continue;
    std::vector<DriverRow> rows;
    for (std::size_t p = 0; p < np; ++p) {
      DriverRow row = all[p];
      row.event = events.event[c];
      row.name = events.name[c];
      row.samples_with_event = k;
      row.first_order_index = FirstOrderIndex(y, binned[p].bin, binned[p].bins);
      if (in.categories[p].empty()) {
        std::vector<double> v;
        v.reserve(k);
        for (std::size_t r = 0; r < n; ++r)
          if (y[r]) v.push_back(in.At(r, p));
        std::sort(v.begin(), v.end(), [](double a, double b) { return a < b || (!std::isnan(a) && std::isnan(b)); });
        Quantiles(v, row.q_event);
        row.category_share_event = row.category_share_all = kNaN;
      } else {
        const std::vector<std::string>& names = in.categories[p];
        std::vector<std::uint64_t> with(names.size(), 0), every(names.size(), 0);
        for (std::size_t r = 0; r < n; ++r) {
          const std::size_t cat = static_cast<std::size_t>(in.At(r, p));
          ++every[cat];
          if (y[r]) ++with[cat];
        }
        const std::size_t top = static_cast<std::size_t>(std::max_element(with.begin(), with.end()) - with.begin());
        row.category = names[top];
        row.category_share_event = static_cast<double>(with[top]) / static_cast<double>(k);
        row.category_share_all = static_cast<double>(every[top]) / static_cast<double>(n);
      }
      rows.push_back(row);
    }
    std::vector<std::size_t> order(np);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return rows[a].first_order_index > rows[b].first_order_index;
    });
    for (std::size_t i = 0; i < np; ++i) {
      rows[order[i]].rank = static_cast<int>(i + 1);
      out.push_back(rows[order[i]]);
    }
  }
  return out;
}

}  // namespace dtraj
