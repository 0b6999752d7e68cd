// The SIMD batch engine against the scalar reference: every outcome equal
// bit for bit, for every method, thread count, tile size and ensemble size
// (including empty ensembles and partial tails).
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <random>

#include "kernel/ensemble.hpp"
#include "support/native_lanes.hpp"
#include "support/simd_targets.hpp"
#include "support/lane_groups.hpp"
#include "support/models.hpp"

// Counts heap allocations while armed (for the no-allocation-in-a-step test).
namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_count_allocations{false};
}  // namespace
void* operator new(std::size_t n) {
  if (g_count_allocations.load(std::memory_order_relaxed)) ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
// GCC 12 takes free() here for a mismatch with the standard operator new it
// assumes; this file replaces both, consistently.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace dtraj::test {
namespace {

SimulationModel PadModel(Method method) {
  SimulationModel m = BaseModel({0, 0, -kStandardGravity}, 0.01, 12.0);
  m.env.atmosphere = AtmosphereKind::kUs76;
  m.env.wind.kind = WindKind::kPowerLaw;
  m.env.wind.v_ref_W = {8.0, 2.0, 0.0};
  PrepareWind(m.env.wind);  // the table, as BuildModel builds it
  m.integrator.method = method;
  for (int i = 0; i < 13; ++i) m.integrator.tol.abs[i] = m.integrator.tol.rel[i] = 1e-7;
  m.integrator.dt_max_s = 0.2;
  m.end.ground = true;
  m.tables.Add(TumblingBodyAero());
  m.tables.Add(MakeSphereDatabase({0.0, 1.0}, {0.45, 0.9}, 0.01, 0.1, 15.0, 15.0, "test"));
  m.stations = {4.0, 25};  // the envelope's stations, passed by most bodies
  return m;
}

bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void CheckSame(const SampleOutcome& a, const SampleOutcome& b) {
  CHECK(a.status == b.status);
  CHECK(Same(a.t_s, b.t_s));
  for (int i = 0; i < 13; ++i) CHECK(Same(a.x.s[i], b.x.s[i]));
  CHECK(Same(a.steps, b.steps));
  CHECK(Same(a.rejected, b.rejected));
  CHECK(Same(a.evals, b.evals));
  CHECK(Same(a.out_of_table_steps, b.out_of_table_steps));
  CHECK(Same(a.max_cross_range_m, b.max_cross_range_m));
}

}  // namespace

TEST_CASE("SIMD transcendental functions equal the scalar ones bit for bit") {
  constexpr int W = LaneTraits<SimdD>::kWidth;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> e(-40.0, 40.0), u(-1.0, 1.0);
  alignas(64) double a[W], b[W], out[W];
  for (int n = 0; n < 20000; ++n) {
    for (int i = 0; i < W; ++i) {
      a[i] = std::ldexp(u(rng), static_cast<int>(e(rng)));
      b[i] = std::ldexp(u(rng), static_cast<int>(e(rng) / 8));
    }
    a[0] = n % 3 == 0 ? 0.0 : a[0];  // zeros and signs
    b[1] = n % 5 == 0 ? -0.0 : b[1];
    const SimdD A = LoadLanes<SimdD>(a), B = LoadLanes<SimdD>(b);
    StoreLanes(Atan2(A, B), out);
    for (int i = 0; i < W; ++i) CHECK(Same(out[i], Atan2(a[i], b[i])));
    StoreLanes(Exp(B), out);
    for (int i = 0; i < W; ++i) CHECK(Same(out[i], Exp(b[i])));
    StoreLanes(Log(Abs(A)), out);
    for (int i = 0; i < W; ++i) CHECK(Same(out[i], Log(std::fabs(a[i]))));
    StoreLanes(Pow(Abs(A), B), out);
    for (int i = 0; i < W; ++i) CHECK(Same(out[i], Pow(std::fabs(a[i]), b[i])));
  }
}

// The wind of a lane group at heights h (W of them) equals the scalar
// path's, component by component, bit for bit.
template <class V>
void CheckWindEqualsScalar(const WindModel& w, const double* h) {
  constexpr int W = LaneTraits<V>::kWidth;
  alignas(64) double out[W];
  const Vec3<V> v = WindAt(w, LoadLanes<V>(h));
  const V comps[3] = {v.x, v.y, v.z};
  for (int c = 0; c < 3; ++c) {
    StoreLanes(comps[c], out);
    for (int i = 0; i < W; ++i) {
      const Vec3d sv = WindAt(w, h[i]);
      const double sc[3] = {sv.x, sv.y, sv.z};
      INFO("h = " << h[i] << ", component " << c);
      CHECK(Same(out[i], sc[c]));
    }
  }
}

TEST_CASE_TEMPLATE("the US76 table and the power-law wind equal the scalar path bit for bit", V, FixedLanes<2>,
                   FixedLanes<4>, SimdD) {
  // Lanes mix every case: table nodes and segment bounds (+- 1 mm), both sides
  // of 80 km (where the kinetic temperature's interpolation is skipped only
  // when no lane needs it), out of range, NaN and inf; for the wind, heights
  // at, below and far above the surface, and those outside the table's
  // binades (where the formula is taken for some lanes only). Every eighth
  // group's lanes lie within a metre of each other (one table interval and
  // one binade as a rule, the usual case, which broadcasts its interval's
  // coefficients and its binade's factor), also where that metre straddles
  // an interval's end.
  constexpr int W = LaneTraits<V>::kWidth;
  namespace u = us76;
  std::vector<double> special = {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                                 std::numeric_limits<double>::quiet_NaN(), -7000.0, 90000.0};
  for (double b : u::table_detail::kBounds_m)
    for (double dz : {-1e-3, 0.0, 1e-3}) special.push_back(b + dz);
  for (std::size_t i = 0; i < u::kNumMolarRatioNodes; ++i)
    special.push_back(u::kMolarRatioZ0_m + u::kMolarRatioStep_m * static_cast<double>(i));
  const std::vector<double> special_hs = {0.0, -0.0, -1.0, 1e-30, 1e25, std::numeric_limits<double>::infinity(),
                                          std::numeric_limits<double>::quiet_NaN(), 10.0, 1.0, 5e-20};
  WindModel w;
  w.kind = WindKind::kPowerLaw;
  w.v_ref_W = {6.0, -2.0, 0.5};
  w.exponent = 1.0 / 7.0;
  PrepareWind(w);
  REQUIRE(w.power_law != nullptr);
  std::mt19937_64 rng(76u + static_cast<unsigned>(W));
  std::uniform_real_distribution<double> any(-6000.0, 90000.0), near80(79000.0, 81000.0), lg(-70.0, 70.0);
  alignas(64) double z[W], h[W], out[W];
  for (int n = 0; n < 20000; ++n) {
    for (int i = 0; i < W; ++i) {
      const std::size_t k = static_cast<std::size_t>(n * W + i);
      z[i] = n % 4 == 0 ? special[k % special.size()] : (n % 4 == 1 ? near80(rng) : any(rng));
      h[i] = n % 3 == 0 ? special_hs[k % special_hs.size()] : std::exp2(lg(rng)) * (n % 7 == 0 ? -1.0 : 1.0);
    }
    if (n % 8 == 2) {
      const double z0 = n % 16 == 2 ? any(rng) : u::table_detail::kBounds_m[(n / 16) % u::kTableSegments] - 0.5;
      const double h0 = std::exp2(std::floor(lg(rng))) * 1.5;
      for (int i = 0; i < W; ++i) z[i] = z0 + 0.1 * i, h[i] = h0 + 1e-3 * i;
    }
    MaskOf<V> oor = NoLanes<V>();
    const AirState<V> a = Us76(LoadLanes<V>(z), &oor);
    AirState<double> s[W];
    bool soor[W];
    for (int i = 0; i < W; ++i) {
      soor[i] = false;
      s[i] = Us76(z[i], &soor[i]);
    }
    const V fields[5] = {a.rho, a.p, a.T, a.a, a.mu};
    for (int f = 0; f < 5; ++f) {
      StoreLanes(fields[f], out);
      for (int i = 0; i < W; ++i) {
        const double sf[5] = {s[i].rho, s[i].p, s[i].T, s[i].a, s[i].mu};
        INFO("z = " << z[i] << ", field " << f);
        CHECK(Same(out[i], sf[f]));
      }
    }
    StoreLanes(Select(oor, V(1.0), V(0.0)), out);
    for (int i = 0; i < W; ++i) CHECK(out[i] == (soor[i] ? 1.0 : 0.0));
    CheckWindEqualsScalar<V>(w, h);
  }
}

// The tabulated wind's rows are shared by every lane: a small table is
// located by the count over its rows, a large one (more than
// kSmallOrdinates rows) by the binary search. Both against the scalar path
// bit for bit, heights on rows, between them, beyond the ends and not
// finite; and against the linear interpolation of the rows (the oracle).
TEST_CASE_TEMPLATE("the tabulated wind equals the scalar path bit for bit, small and large tables", V, FixedLanes<2>,
                   FixedLanes<4>, SimdD) {
  constexpr int W = LaneTraits<V>::kWidth;
  for (const int rows : {5, kSmallOrdinates, kSmallOrdinates + 1, 40}) {
    CAPTURE(rows);
    WindModel w;
    w.kind = WindKind::kTable;
    for (int r = 0; r < rows; ++r) {
      const double h = 12.0 * r + 0.7 * r * r;  // non-uniform rows
      w.table_h_m.push_back(h);
      w.table_vx_W.push_back(3.0 + 0.1 * h);
      w.table_vy_W.push_back(std::sin(0.05 * h));
      w.table_vz_W.push_back(-0.01 * r);
    }
    const double top = w.table_h_m.back();
    const std::vector<double> special = {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                                         std::numeric_limits<double>::quiet_NaN(), -50.0, 0.0, top, top + 1.0, -0.0};
    std::mt19937_64 rng(11u + static_cast<unsigned>(rows));
    std::uniform_real_distribution<double> any(-20.0, top + 20.0);
    std::uniform_int_distribution<int> row(0, rows - 1);
    for (int n = 0; n < 3000; ++n) {
      alignas(64) double h[W];
      for (int i = 0; i < W; ++i) {
        const int k = n * W + i;
        h[i] = n % 5 == 0 ? special[k % special.size()] : (n % 5 == 1 ? w.table_h_m[row(rng)] : any(rng));
      }
      CheckWindEqualsScalar<V>(w, h);
      // the oracle: linear between the rows around h, the end rows beyond
      const std::vector<double>* f[3] = {&w.table_vx_W, &w.table_vy_W, &w.table_vz_W};
      const std::vector<double>& hs = w.table_h_m;
      for (int i = 0; i < W; ++i) {
        if (!std::isfinite(h[i])) continue;
        const Vec3d sv = WindAt(w, h[i]);
        const double sc[3] = {sv.x, sv.y, sv.z};
        const double hc = std::clamp(h[i], hs.front(), hs.back());
        const std::size_t j = std::min<std::size_t>(
            static_cast<std::size_t>(std::upper_bound(hs.begin(), hs.end(), hc) - hs.begin()), hs.size() - 1) - 1;
        const double t = (hc - hs[j]) / (hs[j + 1] - hs[j]);
        for (int c = 0; c < 3; ++c) {
          INFO("h = " << h[i] << ", component " << c);
          CHECK(sc[c] == doctest::Approx((1 - t) * (*f[c])[j] + t * (*f[c])[j + 1]).epsilon(1e-14).scale(1.0));
        }
      }
    }
  }
}

// Tables whose damping derivatives are tables too (both rows of a node
// interpolated), constant (the first row only), or whose statics are
// constant (the second row only): the lookup's row blends, alone and merged.
AeroDatabase WithDampingTables(AeroDatabase db, bool constant_statics) {
  for (int k = 0; k < kNumDampingCoefs; ++k) {
    CoefficientData& c = db.damping[k];
    c = {true, false, 0.0, std::vector<double>(db.NumNodes())};
    for (std::size_t im = 0; im < db.mach.size(); ++im)
      for (std::size_t ib = 0; ib < db.beta_rad.size(); ++ib)
        for (std::size_t ia = 0; ia < db.alpha_rad.size(); ++ia)
          c.table[db.NodeIndex(ia, ib, im)] = (-0.2 - 0.1 * k) * (1.0 + 0.3 * std::cos(db.alpha_rad[ia]) +
                                                                  0.1 * std::sin(db.beta_rad[ib])) / (1.0 + 0.2 * db.mach[im]);
  }
  if (constant_statics)
    for (int k = 0; k < kNumStaticCoefs; ++k) db.statics[k] = {true, true, 0.1 * (k + 1), {}};
  return db;
}

TEST_CASE_TEMPLATE("the aero lookup of all eleven values equals the scalar path bit for bit", V, FixedLanes<2>,
                   FixedLanes<4>, SimdD) {
  constexpr int W = LaneTraits<V>::kWidth;
  AeroTableSet set;
  set.Add(WithDampingTables(TumblingBodyAero(), false));  // 0: both rows
  set.Add(TumblingBodyAero());                            // 1: the first row
  set.Add(WithDampingTables(TumblingBodyAero(), true));   // 2: the second row
  // every way of locating an interval (kernel/interp.hpp), for shared
  // ordinates and per lane: 3: alpha non-uniform with buckets (25 values),
  // one beta, Mach non-uniform without buckets (20 values, a gap too small
  // for a bucket index: binary search); 4: one alpha, Mach small and
  // non-uniform without buckets
  std::vector<double> alpha_nu, mach_search;
  for (int k = 0; k < 25; ++k) alpha_nu.push_back(kPi * (2.0 * std::pow(k / 24.0, 1.3) - 1.0));
  for (int k = 0; k < 20; ++k) mach_search.push_back(0.1 * k + (k >= 10 ? 1e-5 - 0.1 : 0.0));
  auto field = [](int c, double a, double b, double M) { return (c + 1) * (0.1 * std::sin(a) + 0.2 * b + 0.05 * M * M); };
  set.Add(WithDampingTables(SampledAero(alpha_nu, {0.0}, mach_search, field), false));
  set.Add(WithDampingTables(SampledAero({0.0}, Range(-90 * kDegToRad, 90 * kDegToRad, 10 * kDegToRad),
                                        {0.0, 0.5, 0.50001, 1.0, 2.0}, field), false));
  constexpr int kTables = 5;
  const double* d3 = set.desc() + 3 * AeroTableSet::kDescSize;
  REQUIRE(d3[AeroTableSet::kAlphaBuckets] >= 0.0);  // the ways claimed above
  REQUIRE((d3[AeroTableSet::kMachBuckets] < 0.0 && d3[AeroTableSet::kMachInv] == 0.0));
  REQUIRE(set.desc()[4 * AeroTableSet::kDescSize + AeroTableSet::kMachBuckets] < 0.0);
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> ua(-4.0, 4.0), ub(-2.0, 2.0), um(-0.5, 2.5);  // past every edge too
  std::uniform_int_distribution<int> uid(0, kTables - 1);
  int calls_with[2] = {0, 0};  // groups of one table, of mixed tables
  for (int n = 0; n < 6000; ++n) {
    alignas(64) double id[W], a[W], b[W], M[W], out[W];
    const int mode = n % (kTables + 1);  // every lane on table `mode`, or tables mixed (mode kTables)
    for (int i = 0; i < W; ++i) {
      id[i] = mode < kTables ? mode : uid(rng);
      a[i] = ua(rng), b[i] = ub(rng), M[i] = um(rng);
      if (n % 5 == 0) a[i] = std::round(a[i] / (15 * kDegToRad)) * (15 * kDegToRad);  // on nodes
    }
    if (n % 7 == 0) {  // hostile: a non-finite argument in one lane, clamped (or not) as the scalar path does
      const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                            -std::numeric_limits<double>::infinity()};
      double* arg[] = {a, b, M};
      arg[(n / 7) % 3][(n / 21) % W] = bad[(n / 63) % 3];
    }
    ++calls_with[mode == kTables ? 1 : 0];
    const AeroCoefs<V> c = LookupAero(set, LoadLanes<V>(id), LoadLanes<V>(a), LoadLanes<V>(b), LoadLanes<V>(M));
    for (int v = 0; v < kAeroValuesPerNode; ++v) {
      StoreLanes(c.c[v], out);
      for (int i = 0; i < W; ++i) {
        const AeroCoefs<double> s = LookupAero(set, id[i], a[i], b[i], M[i]);
        INFO("table " << id[i] << ", value " << v << ", alpha " << a[i] << ", beta " << b[i] << ", Mach " << M[i]);
        CHECK(Same(out[i], s.c[v]));
      }
    }
    StoreLanes(Select(c.out_of_table, V(1.0), V(0.0)), out);
    for (int i = 0; i < W; ++i) CHECK(out[i] == (LookupAero(set, id[i], a[i], b[i], M[i]).out_of_table ? 1.0 : 0.0));
  }
  CHECK(calls_with[0] > 0);
  CHECK(calls_with[1] > 0);
}

TEST_CASE_TEMPLATE("every lane width flies each body exactly like the scalar path", V, FixedLanes<2>, FixedLanes<4>,
                   SimdD) {
  constexpr int W = LaneTraits<V>::kWidth;
  for (Method method : {Method::kRk4, Method::kRk4Doubling, Method::kDormandPrince54}) {
    const SimulationModel m = PadModel(method);
    const std::vector<BodyInit> bodies = RandomBodies(W, 23u + static_cast<unsigned>(W));
    const std::vector<LaneIntegrator<double>> lanes = FlyGroup<V>(m, bodies);
    for (int j = 0; j < W; ++j) {
      LaneIntegrator<double> a = lanes[static_cast<std::size_t>(j)];
      LaneIntegrator<double> b = SimulateTrajectory(m, bodies[static_cast<std::size_t>(j)]).lane;
      std::vector<double> va, vb;
      ForEachLaneValue(a, [&](double& x) { va.push_back(x); });
      ForEachLaneValue(b, [&](double& x) { vb.push_back(x); });
      CHECK(a.status != double(LaneStatus::kRunning));
      for (std::size_t i = 0; i < va.size(); ++i) CHECK(Same(va[i], vb[i]));
    }
  }
}

TEST_CASE("lane structs are visited field by field: the visitors cover every member") {
  int n = 0;
  LaneIntegrator<double> L{};
  ForEachLaneValue(L, [&](double&) { ++n; });
  CHECK(n * sizeof(double) == sizeof(LaneIntegrator<double>));
  n = 0;
  BodyParams<double> b{};
  ForEachLaneValue(b, [&](double&) { ++n; });
  CHECK(n * sizeof(double) == sizeof(BodyParams<double>));
}

TEST_CASE("batch engine equals the scalar path bit for bit, on every SIMD target") {
  ForEachSimdTarget([](int W) {
  for (Method method : {Method::kRk4, Method::kRk4Doubling, Method::kDormandPrince54}) {
    CAPTURE(static_cast<int>(method));
    const SimulationModel m = PadModel(method);
    for (int n : {0, 1, W - 1, W + 1, 3 * W + 5, 61}) {
      CAPTURE(n);
      const ListSampleSource src(RandomBodies(n, 17u + static_cast<unsigned>(n)));
      const EnsembleResult ref = RunEnsembleScalar(m, src);
      REQUIRE(ref.finished == static_cast<std::size_t>(n));
      struct Config { int threads, tile, tail; };
      for (const Config c : {Config{1, 1, -1}, Config{1, 13, 0}, Config{2, 256, -1}, Config{2, 8, 100}}) {
        CAPTURE(c.threads);
        CAPTURE(c.tile);
        CAPTURE(c.tail);
        EnsembleOptions opt;
        opt.threads = c.threads;
        opt.tile_lanes = c.tile;
        opt.scalar_tail = c.tail;
        const EnsembleResult r = RunEnsemble(m, src, opt);
        REQUIRE(r.finished == static_cast<std::size_t>(n));
        CHECK_FALSE(r.cancelled);
        for (int k = 0; k < n; ++k) CheckSame(r.outcomes[static_cast<std::size_t>(k)], ref.outcomes[static_cast<std::size_t>(k)]);
        REQUIRE(r.stations.size() == ref.stations.size());
        CHECK(r.station_count == 25);
        // (memcmp must not see the null data() of an empty ensemble's rows)
        CHECK((r.stations.empty() ||
               std::memcmp(r.stations.data(), ref.stations.data(), r.stations.size() * sizeof(float)) == 0));
      }
    }
  }
  });
}

TEST_CASE("a batch step allocates nothing on the heap") {
  for (Method method : {Method::kRk4, Method::kRk4Doubling, Method::kDormandPrince54}) {
    const SimulationModel m = PadModel(method);
    const std::vector<BodyInit> bodies = RandomBodies(LaneTraits<SimdD>::kWidth, 5);
    LaneIntegrator<SimdD> L{};
    BodyParams<SimdD> P{};
    FillGroup(m, bodies, &L, &P);
    FieldHint hints[LaneTraits<SimdD>::kWidth];
    BodySystem<SimdD> sys(m, P, hints);
    AdvanceLanes(sys, m.integrator, m.end, m.dynamics.aero.out_of_table, &L, L.status == SimdD(0.0));  // warm-up
    g_allocations = 0;
    g_count_allocations = true;
    for (int s = 0; s < 200; ++s)
      AdvanceLanes(sys, m.integrator, m.end, m.dynamics.aero.out_of_table, &L, L.status == SimdD(0.0));
    g_count_allocations = false;
    CHECK(g_allocations.load() == 0);
  }
  // the counter does count
  g_count_allocations = true;
  { std::vector<int> v(10); }
  g_count_allocations = false;
  CHECK(g_allocations.load() > 0);
}

TEST_CASE("a cancelled ensemble keeps the samples it finished") {
  const SimulationModel m = PadModel(Method::kRk4);
  const ListSampleSource src(RandomBodies(500, 3));
  std::atomic<bool> cancel{false};
  EnsembleOptions opt;
  opt.threads = 2;
  opt.tile_lanes = 16;
  opt.cancel = &cancel;
  opt.progress = [&](std::size_t done, std::size_t) {
    if (done >= 40) cancel = true;
  };
  const EnsembleResult r = RunEnsemble(m, src, opt);
  CHECK(r.cancelled);
  CHECK(r.finished >= 40);
  CHECK(r.finished < 500);
  std::size_t flown = 0;
  const EnsembleResult ref = RunEnsembleScalar(m, src);
  for (std::size_t k = 0; k < 500; ++k) {
    if (r.outcomes[k].status == LaneStatus::kRunning) continue;
    ++flown;
    CheckSame(r.outcomes[k], ref.outcomes[k]);
  }
  CHECK(flown == r.finished);
}

}  // namespace dtraj::test
