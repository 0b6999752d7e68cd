// A lane template left out of line on purpose: tests/dispatch/check_symbols
// must find it (ctest dispatch_symbols_probe, expected to fail), which shows
// that the check of the library's own objects can fail.
#ifndef DTRAJ_TESTS_ESCAPE_PROBE_ONCE_
#define DTRAJ_TESTS_ESCAPE_PROBE_ONCE_
template <class V> __attribute__((noinline)) V Foo(V a, V b) { return a * b + a; }
#endif
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "dispatch/escape_probe.cpp"
#include <hwy/foreach_target.h>
#include <hwy/highway.h>
HWY_BEFORE_NAMESPACE();
namespace dtraj { namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
struct L {
  hn::Vec<hn::ScalableTag<double>> v;
};
inline L operator*(L a, L b) { return {a.v * b.v}; }
inline L operator+(L a, L b) { return {a.v + b.v}; }
double Run(const double* x) {
  const hn::ScalableTag<double> d;
  const L a{hn::LoadU(d, x)};
  return hn::GetLane(Foo(a, a).v);
}
}  // namespace HWY_NAMESPACE
}  // namespace dtraj
HWY_AFTER_NAMESPACE();
