// Point location and interpolation on curvilinear structured blocks.
#include "geometry/structured_field.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <random>

#include "support/gas_lanes.hpp"
#include "support/grids.hpp"

namespace dtraj {
namespace {

using test::DistortedBlock;
using test::LinearGas;

GasSnapshots OneSnapshot(const NodalGas& g) {
  GasSnapshots s;
  s.Add(0.0, g, 0, g.size());
  return s;
}

StructuredField LinearField(const LinearGas& lin, int n = 9, double h = 0.25) {
  StructuredBlock b = DistortedBlock(n, n, n, h);
  NodalGas g = lin.At(b.p_W);
  return StructuredField({std::move(b)}, OneSnapshot(g));
}

// A point inside cell (i, j, k) of a distorted block at local coordinates s.
Vec3d PointIn(int i, int j, int k, double h, Vec3d s) {
  return test::Distort((i + s.x) * h, (j + s.y) * h, (k + s.z) * h);
}

TEST_CASE("structured field: a linear field on a distorted curvilinear block is interpolated exactly") {
  const LinearGas lin;
  const StructuredField f = LinearField(lin);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.02, 1.98);
  double max_err = 0;
  FieldHint hint;
  for (int n = 0; n < 2000; ++n) {
    // Points on the distorted image of [0, 2]^3 (inside the block).
    const Vec3d x = test::Distort(u(rng), u(rng), u(rng));
    GasSample g;
    REQUIRE(f.Sample(x, 0.0, &hint, &g));
    max_err = std::max(max_err, lin.Error(g, x));
  }
  // Newton converges to 1e-13 in the local coordinates; values are O(10).
  std::printf("structured linear field: max error %.2e\n", max_err);
  CHECK(max_err < 1e-10);
}

TEST_CASE("structured field: the walk from any hint and the global search find the same cell") {
  const StructuredField f = LinearField(LinearGas{});
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> cell(0, 7);
  std::uniform_real_distribution<double> s(0.05, 0.95);
  for (int n = 0; n < 300; ++n) {
    const int i = cell(rng), j = cell(rng), k = cell(rng);
    const Vec3d x = PointIn(i, j, k, 0.25, {s(rng), s(rng), s(rng)});
    FieldHint far{0, cell(rng) + 8 * (cell(rng) + 8 * cell(rng))}, none;
    StructuredLocation a, b;
    REQUIRE(f.Locate(x, &far, &a));
    REQUIRE(f.Locate(x, &none, &b));
    CHECK(a.i == i);
    CHECK(a.j == j);
    CHECK(a.k == k);
    CHECK(b.i == i);
    CHECK(b.j == j);
    CHECK(b.k == k);
    CHECK(far.cell == none.cell);
  }
}

TEST_CASE("structured field: points outside the grid are not served") {
  const StructuredField f = LinearField(LinearGas{});
  FieldHint hint;
  GasSample g;
  CHECK_FALSE(f.Sample({-0.5, 1, 1}, 0, &hint, &g));
  CHECK_FALSE(f.Sample({1, 1, 2.6}, 0, &hint, &g));
  REQUIRE(f.Sample({1, 1, 1}, 0, &hint, &g));
  // and from a hint next to the boundary the walk stops at the boundary
  CHECK_FALSE(f.Sample({1, 1, 3.0}, 0, &hint, &g));
  CHECK(f.Sample({1, 1, 1.5}, 0, &hint, &g));
}

// Two overlapping blocks on [0, 2]^3 (coarse, A) and [1, 2]^3 (fine, B):
// A blanks a hole, B has a fringe layer on its outer faces.
struct OversetPair {
  StructuredField field;
  static StructuredField Make() {
    StructuredBlock A = DistortedBlock(9, 9, 9, 0.25);
    A.iblank.assign(A.num_nodes(), 1);
    // hole: nodes with 5 <= i, j, k <= 6 (x, y, z in [1.25, 1.5] before distortion)
    for (int k = 5; k <= 6; ++k)
      for (int j = 5; j <= 6; ++j)
        for (int i = 5; i <= 6; ++i) A.iblank[A.Index(i, j, k)] = 0;
    StructuredBlock B = DistortedBlock(9, 9, 9, 0.125, {0, 0, 0});
    // B's nodes span the distorted image of [0, 1]^3 scaled: shift it into the
    // image of [1, 2]^3 by building it on the distorted lattice directly.
    for (int k = 0; k < 9; ++k)
      for (int j = 0; j < 9; ++j)
        for (int i = 0; i < 9; ++i) B.p_W[B.Index(i, j, k)] = test::Distort(1 + i * 0.125, 1 + j * 0.125, 1 + k * 0.125);
    B.iblank.assign(B.num_nodes(), 1);
    for (int k = 0; k < 9; ++k)
      for (int j = 0; j < 9; ++j)
        for (int i = 0; i < 9; ++i)
          if (i == 0 || j == 0 || k == 0 || i == 8 || j == 8 || k == 8) B.iblank[B.Index(i, j, k)] = -1;
    NodalGas g = LinearGas{}.At(A.p_W);
    NodalGas gb = LinearGas{}.At(B.p_W);
    GasSnapshots s;
    s.Add(0.0, g, 0, A.num_nodes() + B.num_nodes());
    s.Add(0.0, gb, A.num_nodes(), A.num_nodes() + B.num_nodes());
    return StructuredField({std::move(A), std::move(B)}, std::move(s));
  }
  OversetPair() : field(Make()) {}
};

// One overset pair shared by the tests that only read it.
struct OversetPairHolder {
  static const OversetPair& Get() {
    static const OversetPair pair;
    return pair;
  }
};

TEST_CASE("structured field: blanked cells are never served, fringe cells only as a second choice") {
  const OversetPair o;
  StructuredLocation loc;
  // Inside A's hole, covered by B's interior: served by B.
  {
    FieldHint h{0, 0};
    REQUIRE(o.field.Locate(test::Distort(1.375, 1.375, 1.375), &h, &loc));
    CHECK(loc.block == 1);
    CHECK((loc.flags & StructuredField::kHidden) == 0);
  }
  // In B's fringe layer (cells touching its outer faces), where A is valid: A.
  {
    FieldHint h{1, 0};
    REQUIRE(o.field.Locate(test::Distort(1.06, 1.9, 1.9), &h, &loc));
    CHECK(loc.block == 0);
  }
  // Inside B away from its fringe and from A's hole: both valid, B is smaller.
  {
    FieldHint h;
    REQUIRE(o.field.Locate(test::Distort(1.8, 1.8, 1.8), &h, &loc));
    CHECK(loc.block == 1);
  }
  // Outside B, in A: A.
  {
    FieldHint h;
    REQUIRE(o.field.Locate(test::Distort(0.4, 0.4, 0.4), &h, &loc));
    CHECK(loc.block == 0);
  }
  // No served cell ever has a blanked corner, over a scan of the whole box.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.01, 1.99);
  FieldHint h;
  int served = 0;
  for (int n = 0; n < 3000; ++n) {
    if (!o.field.Locate(test::Distort(u(rng), u(rng), u(rng)), &h, &loc)) continue;
    ++served;
    CHECK((loc.flags & StructuredField::kHidden) == 0);
  }
  CHECK(served == 3000);  // B covers A's hole entirely
}

// The block the policy gives the overset pair at lattice coordinates s (the
// point Distort(s)), from the layout alone; -1 near a boundary between the
// answers, where the cells' trilinear faces stray from the lattice's planes
// (by up to ~3e-3 with A's spacing: h^2/8 times the distortion's curvature).
int ExpectedBlock(const Vec3d& s) {
  constexpr double kMargin = 0.01;
  auto within = [](double v, double lo, double hi) { return v > lo + kMargin && v < hi - kMargin; };
  auto near = [](double v, double edge) { return std::abs(v - edge) <= kMargin; };
  for (double v : {s.x, s.y, s.z})
    for (double edge : {1.0, 1.125, 1.75, 1.875})
      if (near(v, edge)) return -1;
  const bool in_b = within(s.x, 1.0, 2.0) && within(s.y, 1.0, 2.0) && within(s.z, 1.0, 2.0);
  const bool b_interior = within(s.x, 1.125, 1.875) && within(s.y, 1.125, 1.875) && within(s.z, 1.125, 1.875);
  const bool a_hidden = within(s.x, 1.0, 1.75) && within(s.y, 1.0, 1.75) && within(s.z, 1.0, 1.75);
  if (b_interior) return 1;           // smaller, and no fringe
  if (in_b && a_hidden) return 1;     // B's fringe where A has its hole
  return 0;                           // A: outside B, or over B's fringe
}

// The walk serves a shared cell without the search where the cell prevails
// (the policy prefers it to every other block's cell it overlaps) or where
// no cell that beats it can hold the point (outside its rivals' box): its
// answer must be the policy's (from the layout) and the search's, to the bit.
TEST_CASE("structured field: a walk that ends in a shared cell gives the policy's and the search's answer") {
  const OversetPair& o = OversetPairHolder::Get();
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.01, 1.99), step(-0.03, 0.03);
  int prevailing = 0, shared_searched = 0, checked = 0;
  for (int path = 0; path < 40; ++path) {
    Vec3d s{u(rng), u(rng), u(rng)};
    FieldHint walk;
    for (int n = 0; n < 100; ++n) {  // a coherent path: the hint is the last point's cell
      s = {std::clamp(s.x + step(rng), 0.01, 1.99), std::clamp(s.y + step(rng), 0.01, 1.99),
           std::clamp(s.z + step(rng), 0.01, 1.99)};
      const Vec3d x = test::Distort(s.x, s.y, s.z);
      FieldHint none;
      StructuredLocation a, b;
      REQUIRE(o.field.Locate(x, &walk, &a));
      REQUIRE(o.field.Locate(x, &none, &b));
      if (a.flags & StructuredField::kPrevails) ++prevailing;
      if ((a.flags & StructuredField::kShared) && !(a.flags & StructuredField::kPrevails)) ++shared_searched;
      const int expected = ExpectedBlock(s);
      if (expected >= 0) {
        ++checked;
        CHECK(a.block == expected);
      }
      CHECK(a.block == b.block);
      CHECK(walk.cell == none.cell);
      CHECK(a.xi.x == b.xi.x);
      CHECK(a.xi.y == b.xi.y);
      CHECK(a.xi.z == b.xi.z);
    }
  }
  // both kinds of shared cells were met: B's interior prevails, A's cells over B do not
  CHECK(prevailing > 200);
  CHECK(shared_searched > 200);
  CHECK(checked > 3000);
}

// Hostile input where blocks overlap: from hints in shared cells of both
// kinds (prevailing, and with rivals), a non-finite point is never served
// (a NaN lies outside every box, so "outside the rivals' box" must not serve
// it), by the scalar and the batch lookup alike, and the hint still works.
TEST_CASE("structured field: non-finite points from hints in shared cells are not served") {
  const OversetPair& o = OversetPairHolder::Get();
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const Vec3d bad[] = {{nan, 1.5, 1.5}, {1.5, nan, 1.5}, {1.5, 1.5, nan}, {inf, 1.5, 1.5}, {1.5, -inf, 1.5}, {nan, nan, nan}};
  // a point in B's prevailing interior, and one in an A cell over B's fringe (rivals)
  const Vec3d starts[] = {test::Distort(1.8, 1.8, 1.8), test::Distort(1.06, 1.9, 1.9)};
  for (const Vec3d& start : starts) {
    for (const Vec3d& p : bad) {
      FieldHint h;
      StructuredLocation loc;
      REQUIRE(o.field.Locate(start, &h, &loc));
      REQUIRE((loc.flags & StructuredField::kShared) != 0);
      GasSample g;
      CHECK_FALSE(o.field.Sample(p, 0.0, &h, &g));
      CHECK(o.field.Locate(start, &h, &loc));  // the hint is still usable
      // the batch path: eight lanes hinted at the start, every other one hostile
      constexpr int kN = 8;
      double x[kN], y[kN], z[kN], t[kN] = {};
      FieldHint hints[kN];
      GasSample gs[kN];
      bool in[kN];
      for (int l = 0; l < kN; ++l) {
        const Vec3d q = l % 2 ? p : start;
        x[l] = q.x, y[l] = q.y, z[l] = q.z;
        REQUIRE(o.field.Locate(start, &hints[l], &loc));
      }
      test::SampleLanes(o.field, kN, x, y, z, t, hints, gs, in);
      for (int l = 0; l < kN; ++l) CHECK(in[l] == (l % 2 == 0));
    }
  }
}

TEST_CASE("structured field: which shared cells prevail follows the policy") {
  const OversetPair& o = OversetPairHolder::Get();
  StructuredLocation loc;
  // B's interior (smaller, no fringe): prevails over A
  {
    FieldHint h;
    REQUIRE(o.field.Locate(test::Distort(1.8, 1.8, 1.8), &h, &loc));
    CHECK(loc.block == 1);
    CHECK((loc.flags & StructuredField::kPrevails) != 0);
  }
  // A's cell over B's interior: shared, but B's smaller cells win there
  {
    FieldHint h{0, 0};
    REQUIRE(o.field.Locate(test::Distort(0.4, 0.4, 0.4), &h, &loc));
    CHECK(loc.block == 0);
    CHECK((loc.flags & StructuredField::kShared) == 0);  // far from B: not shared at all
  }
  // In B's fringe layer where A is valid, A serves: its cell there is
  // shared (it overlaps B) and does not prevail (B's interior cells nearby are smaller)
  {
    FieldHint h{1, 0};
    REQUIRE(o.field.Locate(test::Distort(1.06, 1.9, 1.9), &h, &loc));
    CHECK(loc.block == 0);
    CHECK((loc.flags & StructuredField::kShared) != 0);
    CHECK((loc.flags & StructuredField::kPrevails) == 0);
  }
}

TEST_CASE("structured field: the batch interface gives every lane the bits of the scalar lookup") {
  const OversetPair& o = OversetPairHolder::Get();
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-0.2, 2.2), step(-0.05, 0.05);
  constexpr int kN = 37;  // a few SIMD groups and a scalar tail
  double x[kN], y[kN], z[kN], t[kN];
  FieldHint hb[kN], hs[kN];
  for (int i = 0; i < kN; ++i) {
    const Vec3d p = test::Distort(u(rng), u(rng), u(rng));
    x[i] = p.x, y[i] = p.y, z[i] = p.z, t[i] = 0;
  }
  int served = 0;
  for (int pass = 0; pass < 50; ++pass) {  // coherent motion: most lanes stay in their cell
    GasSample gb[kN], gs[kN];
    bool ib[kN], is[kN];
    test::SampleLanes(o.field, kN, x, y, z, t, hb, gb, ib);
    for (int i = 0; i < kN; ++i) is[i] = o.field.Sample({x[i], y[i], z[i]}, t[i], &hs[i], &gs[i]);
    for (int i = 0; i < kN; ++i) {
      REQUIRE(ib[i] == is[i]);
      served += ib[i];
      if (!ib[i]) continue;
      CHECK(gb[i].rho_kgpm3 == gs[i].rho_kgpm3);
      CHECK(gb[i].p_Pa == gs[i].p_Pa);
      CHECK(gb[i].v_air_W.x == gs[i].v_air_W.x);
      CHECK(gb[i].v_air_W.z == gs[i].v_air_W.z);
      CHECK(gb[i].cell_size_m == gs[i].cell_size_m);
      CHECK(hb[i].cell == hs[i].cell);
    }
    for (int i = 0; i < kN; ++i) x[i] += step(rng), y[i] += step(rng), z[i] += step(rng);
  }
  CHECK(served > 1000);
}

TEST_CASE("structured field: a hole no block covers gives no flow data") {
  StructuredBlock A = DistortedBlock(9, 9, 9, 0.25);
  A.iblank.assign(A.num_nodes(), 1);
  A.iblank[A.Index(4, 4, 4)] = 0;
  NodalGas g = LinearGas{}.At(A.p_W);
  const StructuredField f({std::move(A)}, OneSnapshot(g));
  FieldHint h;
  GasSample s;
  CHECK_FALSE(f.Sample(test::Distort(1.1, 1.1, 1.1), 0, &h, &s));  // a cell around node (4,4,4)
  CHECK(f.Sample(test::Distort(0.3, 0.3, 0.3), 0, &h, &s));
}

TEST_CASE("structured field: a planar (2D) block serves every z with its x-y values") {
  StructuredBlock b;
  b.ni = 6, b.nj = 5, b.nk = 1;
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 6; ++i) {
      const Vec3d d = test::Distort(i * 0.3, j * 0.3, 0.0);
      b.p_W.push_back({d.x, d.y, 0.0});
    }
  LinearGas lin;
  lin.grad_v = {{{1.5, -0.5, 0}, {0.3, 2.0, 0}, {0, 0, 0}}};
  NodalGas g = lin.At(b.p_W);
  const StructuredField f({std::move(b)}, OneSnapshot(g));
  FieldHint h;
  for (double z : {-5.0, 0.0, 3.0}) {
    const Vec3d x = test::Distort(0.7, 0.5, 0.0);
    GasSample s;
    REQUIRE(f.Sample({x.x, x.y, z}, 0, &h, &s));
    const Vec3d v = lin.V({x.x, x.y, 0});
    CHECK(std::abs(s.v_air_W.x - v.x) < 1e-10);
    CHECK(std::abs(s.v_air_W.y - v.y) < 1e-10);
  }
  // and the batch interface gives the same bits for planar cells
  double x[8], y[8], z[8], t[8] = {};
  for (int l = 0; l < 8; ++l) {
    const Vec3d q = test::Distort(0.2 + 0.17 * l, 0.3 + 0.11 * l, 0.0);
    x[l] = q.x, y[l] = q.y, z[l] = 2.0 * l - 7.0;
  }
  FieldHint hb[8], hs[8];
  GasSample gb[8], gs[8];
  bool ib[8];
  for (int pass = 0; pass < 2; ++pass) {  // the second pass starts from the hints
    test::SampleLanes(f, 8, x, y, z, t, hb, gb, ib);
    for (int l = 0; l < 8; ++l) {
      REQUIRE(ib[l] == f.Sample({x[l], y[l], z[l]}, 0, &hs[l], &gs[l]));
      CHECK(gb[l].v_air_W.x == gs[l].v_air_W.x);
      CHECK(gb[l].p_Pa == gs[l].p_Pa);
      CHECK(gb[l].cell_size_m == gs[l].cell_size_m);
    }
  }
}

TEST_CASE("structured field: snapshots are interpolated linearly in time and held outside their span") {
  StructuredBlock b = DistortedBlock(3, 3, 3, 1.0);
  const std::size_t n = b.num_nodes();
  GasSnapshots s;
  s.Add(1.0, test::UniformGas(n, 1.0, 1e5, 300, 347, {10, 0, 0}), 0, n);
  s.Add(3.0, test::UniformGas(n, 2.0, 2e5, 400, 400, {30, 0, 4}), 0, n);
  const StructuredField f({std::move(b)}, std::move(s));
  FieldHint h;
  GasSample g;
  REQUIRE(f.Sample({1, 1, 1}, 2.5, &h, &g));
  CHECK(g.rho_kgpm3 == doctest::Approx(1.75).epsilon(1e-14));
  CHECK(g.v_air_W.x == doctest::Approx(25.0).epsilon(1e-14));
  CHECK(g.v_air_W.z == doctest::Approx(3.0).epsilon(1e-14));
  REQUIRE(f.Sample({1, 1, 1}, 0.0, &h, &g));
  CHECK(g.rho_kgpm3 == doctest::Approx(1.0).epsilon(1e-14));  // weights sum to 1 to round-off
  REQUIRE(f.Sample({1, 1, 1}, 9.0, &h, &g));
  CHECK(g.T_K == doctest::Approx(400.0).epsilon(1e-14));
}

TEST_CASE("structured field: the batch interface blends snapshots at each lane's time with the scalar bits") {
  StructuredBlock b = DistortedBlock(7, 7, 7, 0.35);
  const std::size_t n = b.num_nodes();
  GasSnapshots s;
  for (int k = 0; k < 3; ++k) {
    LinearGas lin;
    lin.rho0 += 0.2 * k, lin.v0.y += 3.0 * k, lin.grad_p.x -= 10.0 * k;
    s.Add(0.5 * k, lin.At(b.p_W), 0, n);
  }
  const StructuredField f({std::move(b)}, std::move(s));
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.05, 2.0), time(-0.3, 1.4), step(-0.03, 0.03);
  constexpr int kN = 21;
  double x[kN], y[kN], z[kN], t[kN];
  FieldHint hb[kN], hs[kN];
  for (int i = 0; i < kN; ++i) {
    const Vec3d p = test::Distort(u(rng), u(rng), u(rng));
    x[i] = p.x, y[i] = p.y, z[i] = p.z;
  }
  int served = 0;
  for (int pass = 0; pass < 20; ++pass) {
    for (int i = 0; i < kN; ++i) t[i] = i % 4 == 0 ? 0.5 : time(rng);  // some at a snapshot, some outside the span
    GasSample gb[kN], gs[kN];
    bool ib[kN];
    test::SampleLanes(f, kN, x, y, z, t, hb, gb, ib);
    for (int i = 0; i < kN; ++i) {
      REQUIRE(ib[i] == f.Sample({x[i], y[i], z[i]}, t[i], &hs[i], &gs[i]));
      if (!ib[i]) continue;
      ++served;
      CHECK(gb[i].rho_kgpm3 == gs[i].rho_kgpm3);
      CHECK(gb[i].p_Pa == gs[i].p_Pa);
      CHECK(gb[i].T_K == gs[i].T_K);
      CHECK(gb[i].a_mps == gs[i].a_mps);
      CHECK(gb[i].v_air_W.y == gs[i].v_air_W.y);
      CHECK(gb[i].cell_size_m == gs[i].cell_size_m);
    }
    for (int i = 0; i < kN; ++i) x[i] += step(rng), y[i] += step(rng), z[i] += step(rng);
  }
  CHECK(served > 300);
}

TEST_CASE("structured field: the cell size follows the local grid spacing") {
  const StructuredField f = LinearField(LinearGas{}, 9, 0.25);
  FieldHint h;
  GasSample g;
  REQUIRE(f.Sample({1, 1, 1}, 0, &h, &g));
  CHECK(g.cell_size_m > 0.2);
  CHECK(g.cell_size_m < 0.3);
}

}  // namespace
}  // namespace dtraj
