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
  std::vector<std::size_t> order;     // a number: the records by value (NaN last)
  std::vector<std::size_t> category;  // a category: the category of each bin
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
  auto key = [&](std::size_t r) { return in.At(r, p); };
  {
    // sorted by (value, record): contiguous pairs sort several times faster than indices into the table
    std::vector<std::pair<double, std::size_t>> sorted(n);
    for (std::size_t r = 0; r < n; ++r) sorted[r] = {key(r), r};
    std::sort(sorted.begin(), sorted.end(), [](const auto& x, const auto& y) {
      return Before(x.first, y.first) || (Same(x.first, y.first) && x.second < y.second);
    });
    b.order.resize(n);
    for (std::size_t j = 0; j < n; ++j) b.order[j] = sorted[j].second;
  }
  const std::vector<std::size_t>& order = b.order;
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
    if (present[c]) label[c] = b.bins++, b.category.push_back(c);
  for (std::size_t r = 0; r < n; ++r) b.bin[r] = label[static_cast<std::size_t>(in.At(r, p))];
  return b;
}

// The bias-corrected index from the bins' sample counts nb and event counts
// kb (FirstOrderIndex).
double IndexOfCounts(const double* nb, const double* kb, int bins, double N, double k) {
  const double p = k / N, var = p * (1 - p);
  if (!(N >= 2) || !(var > 0)) return 0.0;
  double between = 0;  // sum_b n_b (ybar_b - ybar)^2 / N
  for (int b = 0; b < bins; ++b)
    if (nb[b] > 0) between += nb[b] * (kb[b] / nb[b] - p) * (kb[b] / nb[b] - p);
  between /= N;
  // over the orders of the samples, independence gives E[between / var] = (bins - 1) / (N - 1) exactly
  const double s = between / var - (bins - 1) / (N - 1);
  return std::clamp(s, 0.0, 1.0);
}

// Quantile() of the first `n` values of a sorted sequence from the values at
// the ranks it needs (Picks: the ranks, then their values as the sequence passes).
struct Picks {
  std::vector<std::size_t> rank;
  std::vector<double> value;
  std::size_t next = 0, seen = 0;

  explicit Picks(std::size_t n) {
    for (double q : kDriverQuantiles) {
      if (n == 0) break;
      const std::size_t i = static_cast<std::size_t>(std::floor(q * static_cast<double>(n - 1)));
      rank.push_back(std::min(i, n - 1));
      rank.push_back(std::min(i + 1, n - 1));
    }
    std::sort(rank.begin(), rank.end());
    rank.erase(std::unique(rank.begin(), rank.end()), rank.end());
    value.assign(rank.size(), kNaN);
  }
  void Offer(double v) {
    while (next < rank.size() && rank[next] == seen) value[next++] = v;
    ++seen;
  }
  double At(std::size_t r) const {
    return value[static_cast<std::size_t>(std::lower_bound(rank.begin(), rank.end(), r) - rank.begin())];
  }
  void Quantiles(std::size_t n, double* q) const {
    for (int j = 0; j < 5; ++j) {
      if (n == 0) {
        q[j] = kNaN;
        continue;
      }
      const double h = kDriverQuantiles[j] * static_cast<double>(n - 1);
      const std::size_t i = static_cast<std::size_t>(std::floor(h));
      q[j] = i + 1 >= n ? At(n - 1) : At(i) + (h - static_cast<double>(i)) * (At(i + 1) - At(i));
    }
  }
};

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
  if (bins < 1) return 0.0;
  std::vector<double> nb(static_cast<std::size_t>(bins), 0.0), kb(nb);
  double k = 0;
  for (std::size_t r = 0; r < y.size(); ++r) {
    nb[static_cast<std::size_t>(bin[r])] += 1;
    if (y[r]) kb[static_cast<std::size_t>(bin[r])] += 1, k += 1;
  }
  return IndexOfCounts(nb.data(), kb.data(), bins, static_cast<double>(y.size()), k);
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

    // one pass in record order: every event's count per bin (and, for a
    // number, of finite values); one in value order: its quantiles
    const std::size_t nk = kept.size(), nbins = static_cast<std::size_t>(b.bins), cols = events.columns();
    std::vector<double> nb(nbins, 0.0), kb(nk * nbins, 0.0);
    std::vector<std::size_t> finite(nk, 0);
    for (std::size_t r = 0; r < n; ++r) {
      const char* flags = events.flags.data() + r * cols;
      const std::size_t bin = static_cast<std::size_t>(b.bin[r]);
      const bool counted = !categorical && !std::isnan(in.At(r, p));
      nb[bin] += 1;
      for (std::size_t e = 0; e < nk; ++e)
        if (flags[kept[e]]) kb[e * nbins + bin] += 1, finite[e] += counted;
    }
    std::vector<Picks> picks;
    if (!categorical) {
      for (std::size_t e = 0; e < nk; ++e) picks.emplace_back(finite[e]);
      for (std::size_t r : b.order) {
        const double v = in.At(r, p);
        if (std::isnan(v)) break;  // NaN last
        const char* flags = events.flags.data() + r * cols;
        for (std::size_t e = 0; e < nk; ++e)
          if (flags[kept[e]]) picks[e].Offer(v);
      }
    }
    for (std::size_t e = 0; e < nk; ++e) {
      const std::size_t c = kept[e];
      const std::uint64_t k = count[e];
      const double* kbe = kb.data() + e * nbins;
      DriverRow row = base;
      row.event = events.event[c];
      row.name = events.name[c];
      row.samples_with_event = k;
      row.first_order_index = IndexOfCounts(nb.data(), kbe, b.bins, static_cast<double>(n), static_cast<double>(k));
      if (!categorical) {
        picks[e].Quantiles(finite[e], row.q_event);
      } else {  // the first category with the most of the event's samples
        const std::size_t top = static_cast<std::size_t>(std::max_element(kbe, kbe + nbins) - kbe);
        row.category = in.categories[p][b.category[top]];
        row.category_share_event = kbe[top] / static_cast<double>(k);
        row.category_share_all = nb[top] / static_cast<double>(n);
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
