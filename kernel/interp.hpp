// Interval location on non-uniform ordinates, and polynomial pieces, lane-generic.
// Shared by the aero tables, the tabulated wind profile, the US76 table and
// the power-law wind.
#pragma once

#include <cstddef>

#include "kernel/lanes.hpp"

namespace dtraj {

// Where x falls on the increasing ordinates ord[0..n): interval index i in
// [0, n-2] (0 when n == 1), weight w in [0, 1] so that the interpolant is
// (1-w) f[i] + w f[i+1], and whether x lay outside [ord[0], ord[n-1]] by more
// than `slack` (then x is clamped to the range). A single ordinate means the
// data do not depend on x: it is never "outside".
template <class V>
struct Interval {
  V i;  // exact small integer
  V w;
  MaskOf<V> outside;
};

// `offset` and `n` are per lane (different tables per lane); counts and
// indices are carried as exact integers in V so that every mask is a MaskOf<V>.
//
// How the interval is found is a property of each lane's ordinates, so every
// lane computes the same numbers in any lane group:
// - `inv_step` > 0 and no buckets: uniform ordinates, i = floor((x - lo) / step)
//   by arithmetic (w may then stray from [0, 1] by a rounding);
// - `bucket_off` >= 0: non-uniform ordinates with a bucket index: buckets of
//   width 1/inv_step, narrower than half the smallest spacing, hold the answer
//   at their left edge, which is at most one interval off either way;
// - otherwise a branchless binary search.
// The last two give the exact answer: the largest i <= n-2 with ord[i] <= x.
// `shared` says all lanes use the same ordinates (then read once, not gathered,
// and the way is chosen by scalar branches: the same numbers either way).
// Shared non-uniform ordinates of at most kSmallOrdinates values take a third
// exact way, which needs no memory gathers: i counts the inner ordinates
// ord[1..n-2] <= x (broadcast compares), the interval's ends selected with it.
inline constexpr int kSmallOrdinates = 16;

// Locate on ordinates that every lane shares, o[0..n) with their scalar
// properties (inv_step, bucketed as in Locate): the way is chosen by scalar
// branches and only what it needs is computed. Uniform and small ordinates
// are handled here; otherwise it returns false and Locate's general ways
// apply. The same operations on each lane's numbers as there, so the same bits.
template <class V>
DTRAJ_HD bool LocateShared(const double* o, int n, double inv_step, bool bucketed, const V& x, double slack,
                           Interval<V>* out) {
  if (n < 2) {
    *out = {V(0.0), V(0.0), NoLanes<V>()};
    return true;
  }
  const bool uniform = inv_step > 0.0 && !bucketed;
  if (!uniform && n > kSmallOrdinates) return false;
  const V lo(o[0]), hi(o[n - 1]);
  const MaskOf<V> outside = (x < V(o[0] - slack)) || (x > V(o[n - 1] + slack));
  const V xc = Clamp(x, lo, hi);
  if (uniform) {
    const V t = (xc - lo) * V(inv_step);
    const V i = Min(Max(Floor(t), V(0.0)), V(double(n - 2)));
    *out = {i, t - i, outside};
    return true;
  }
  // small: the same interval as the bucket index or the search (ordinates
  // increase, so the compares hold for a prefix of k); its ends are selected
  // along with the count
  V count(0.0), x0 = lo, x1(o[1]);
  for (int k = 1; k + 1 < n; ++k) {
    const MaskOf<V> past = V(o[k]) <= xc;
    count = Select(past, count + V(1.0), count);
    x0 = Select(past, V(o[k]), x0);
    x1 = Select(past, V(o[k + 1]), x1);
  }
  *out = {count, (xc - x0) / (x1 - x0), outside};
  return true;
}

template <class V>
DTRAJ_HD Interval<V> Locate(const double* ord, const V& offset, const V& n, const V& x, double slack,
                            const V& inv_step = V(0.0), const double* buckets = nullptr,
                            const V& bucket_off = V(-1.0), bool shared = false) {
  if (shared) {
    Interval<V> iv;
    if (LocateShared(ord + static_cast<std::size_t>(FirstLane(offset)), static_cast<int>(FirstLane(n)),
                     FirstLane(inv_step), FirstLane(bucket_off) >= 0.0, x, slack, &iv))
      return iv;
  }
  const V last = offset + n - V(1.0);
  const std::size_t off0 = shared ? static_cast<std::size_t>(FirstLane(offset)) : 0;
  const V lo = shared ? V(ord[off0]) : Gather(ord, ToIndex(offset));
  const V hi = shared ? V(ord[off0 + static_cast<std::size_t>(FirstLane(n)) - 1]) : Gather(ord, ToIndex(last));
  const MaskOf<V> outside = ((x < lo - V(slack)) || (x > hi + V(slack))) && (n > V(1.5));
  const V xc = Clamp(x, lo, hi);
  const MaskOf<V> single = n < V(1.5);
  const V i_max = Max(n - V(2.0), V(0.0));
  const MaskOf<V> bucketed = bucket_off >= V(0.0);
  const MaskOf<V> uniform = (inv_step > V(0.0)) && !bucketed;
  // (xc - lo) * inv_step: the interval of uniform ordinates, the bucket of bucketed ones
  const V position = Max(Floor((xc - lo) * inv_step), V(0.0));
  V i = Min(position, i_max);
  if (AnyOf(bucketed)) {
    const V guess = Gather(buckets, ToIndex(Select(bucketed, bucket_off + position, V(0.0))));
    V j = Select(bucketed, guess, V(0.0));
    j = Select(Gather(ord, ToIndex(offset + j)) > xc, Max(j - V(1.0), V(0.0)), j);
    j = Select((j + V(1.0) <= i_max) && (Gather(ord, ToIndex(offset + Min(j + V(1.0), n - V(1.0)))) <= xc),
               j + V(1.0), j);
    i = Select(bucketed, j, i);
  }
  const MaskOf<V> search = !uniform && !bucketed;
  if (AnyOf(search)) {
    // branchless lower bound: largest k with ord[offset + k] <= xc
    V k(0.0);
    V len = n;
    for (MaskOf<V> more = len > V(1.0) && search; AnyOf(more); more = len > V(1.0) && search) {
      const V half = Floor(len * V(0.5));
      const V probe = Min(k + half, n - V(1.0));
      const MaskOf<V> up = more && (Gather(ord, ToIndex(offset + probe)) <= xc);
      k = Select(up, probe, k);
      len = Select(more, len - half, len);
    }
    i = Select(search, Min(k, i_max), i);
  }
  i = Select(single, V(0.0), i);
  // uniform ordinates: the weight by arithmetic, no gathers
  V w = (xc - lo) * inv_step - i;
  if (!AllOf(uniform)) {
    const V x0 = Gather(ord, ToIndex(offset + i));
    const V x1 = Gather(ord, ToIndex(Select(single, offset, offset + i + V(1.0))));
    const V span = Select(single, V(1.0), x1 - x0);
    w = Select(uniform, w, (xc - x0) / span);
  }
  w = Select(single, V(0.0), w);
  return {i, w, outside};
}

// c[0] + c[1] u + ... + c[N-1] u^(N-1) by Horner's rule (unfused MulAdd):
// the value of a table's polynomial piece at its local coordinate u.
template <int N, class V>
DTRAJ_HD V Polynomial(const V* c, const V& u) {
  V r = c[N - 1];
  for (int k = N - 2; k >= 0; --k) r = MulAdd(r, u, c[k]);
  return r;
}

// Set-up code: the monomial coefficients in u in [0, 1] of the Hermite
// polynomial with the given ends. f is a value, d = h f' and s = h^2 f'' are
// the derivatives scaled by the interval length h (d/du = h d/dz). Computed
// in long double so that the differences of nearly equal ends round once.
inline void CubicHermite(long double f0, long double d0, long double f1, long double d1, double c[4]) {
  const long double df = f1 - f0;
  c[0] = static_cast<double>(f0);
  c[1] = static_cast<double>(d0);
  c[2] = static_cast<double>(3 * df - 2 * d0 - d1);
  c[3] = static_cast<double>(-2 * df + d0 + d1);
}
inline void QuinticHermite(long double f0, long double d0, long double s0, long double f1, long double d1,
                           long double s1, double c[6]) {
  const long double df = f1 - f0;
  c[0] = static_cast<double>(f0);
  c[1] = static_cast<double>(d0);
  c[2] = static_cast<double>(s0 / 2);
  c[3] = static_cast<double>(10 * df - 6 * d0 - 4 * d1 - (3 * s0 - s1) / 2);
  c[4] = static_cast<double>(-15 * df + 8 * d0 + 7 * d1 + (3 * s0 - 2 * s1) / 2);
  c[5] = static_cast<double>(6 * df - 3 * d0 - 3 * d1 - (s0 - s1) / 2);
}

}  // namespace dtraj
