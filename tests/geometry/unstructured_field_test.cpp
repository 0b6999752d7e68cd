// Point location and interpolation on unstructured meshes of every cell shape.
#include "geometry/unstructured_field.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "support/gas_lanes.hpp"
#include "support/grids.hpp"

namespace dtraj {
namespace {

using test::LinearGas;

UnstructuredField MakeField(PolyMesh m, const LinearGas& lin) {
  GasSnapshots s;
  const NodalGas g = lin.At(m.p_W);
  s.Add(0.0, g, 0, g.size());
  return UnstructuredField(std::move(m), std::move(s));
}

double MaxError(const UnstructuredField& f, const LinearGas& lin, int n, double lo, double hi, bool use_hint) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(lo, hi);
  double max_err = 0;
  FieldHint hint;
  for (int k = 0; k < n; ++k) {
    const Vec3d x = test::Distort(u(rng), u(rng), u(rng));
    if (!use_hint) hint = FieldHint{};
    GasSample g;
    REQUIRE(f.Sample(x, 0.0, &hint, &g));
    max_err = std::max(max_err, lin.Error(g, x));
  }
  return max_err;
}

TEST_CASE("unstructured field: a linear field on hex, prism and pyramid cells is interpolated exactly") {
  const LinearGas lin;
  const PolyMesh m = test::MixedMesh(4, 0.5);
  const CellMetrics cm = ComputeCellMetrics(m);
  for (double v : cm.volume_m3) REQUIRE(v > 0);
  for (double c : cm.closure) REQUIRE(c < 1e-12);
  const UnstructuredField f = MakeField(m, lin);
  const double walk = MaxError(f, lin, 3000, 0.05, 1.95, true);
  const double search = MaxError(f, lin, 500, 0.05, 1.95, false);
  std::printf("unstructured linear field (mixed): max error %.2e walk, %.2e search\n", walk, search);
  CHECK(walk < 1e-10);
  CHECK(search < 1e-10);
}

TEST_CASE("unstructured field: its memory counts the mesh, the lookup's tables and the gas state") {
  const PolyMesh m = test::MixedMesh(4, 0.5);
  const std::size_t nc = static_cast<std::size_t>(m.num_cells), nf = m.num_faces(), nn = m.num_nodes();
  // at least: the mesh, a cache row of gas per node, a face plane per face, three batch rows per cell
  const std::size_t floor = nn * sizeof(Vec3d) + nf * (sizeof(std::int64_t) + 2 * sizeof(std::int32_t)) +
                            m.face_nodes.size() * sizeof(std::int32_t) + nn * 64 + nf * 64 + nc * 3 * 64;
  const UnstructuredField f = MakeField(m, LinearGas{});
  std::printf("unstructured field (mixed, %zu cells): %.0f bytes per cell\n", nc,
              static_cast<double>(f.MemoryBytes()) / static_cast<double>(nc));
  CHECK(f.MemoryBytes() >= floor);
  CHECK(f.MemoryBytes() < 2 * floor);
  // a mesh grown with spare capacity (as readers grow it) costs the field nothing more
  PolyMesh spare = m;
  spare.p_W.reserve(2 * nn), spare.face_offsets.reserve(2 * nf + 2), spare.face_nodes.reserve(2 * m.face_nodes.size());
  spare.face_cl.reserve(2 * nf), spare.face_cr.reserve(2 * nf);
  CHECK(MakeField(std::move(spare), LinearGas{}).MemoryBytes() == f.MemoryBytes());
}

TEST_CASE("unstructured field: a linear field on tetrahedra is interpolated exactly") {
  const LinearGas lin;
  const UnstructuredField f = MakeField(test::MixedMesh(4, 0.5, true), lin);
  const double err = MaxError(f, lin, 2000, 0.05, 1.95, true);
  std::printf("unstructured linear field (tets): max error %.2e\n", err);
  CHECK(err < 1e-10);
}

TEST_CASE("unstructured field: the walk and the search agree, and outside is not served") {
  const UnstructuredField f = MakeField(test::MixedMesh(4, 0.5), LinearGas{});
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.05, 1.95);
  std::uniform_int_distribution<std::int64_t> cell(0, f.mesh().num_cells - 1);
  for (int n = 0; n < 500; ++n) {
    const Vec3d x = test::Distort(u(rng), u(rng), u(rng));
    FieldHint far{0, cell(rng)}, none;
    const std::int64_t a = f.Locate(x, &far), b = f.Locate(x, &none);
    REQUIRE(a >= 0);
    CHECK(a == b);
  }
  FieldHint h;
  GasSample g;
  CHECK_FALSE(f.Sample({-1, 1, 1}, 0, &h, &g));
  CHECK(f.Sample(test::Distort(1, 1, 1), 0, &h, &g));
  CHECK_FALSE(f.Sample({1, 1, 2.5}, 0, &h, &g));  // walk from the hint reaches the boundary
  CHECK(h.cell >= 0);                              // the hint survives the excursion
}

TEST_CASE("unstructured field: a non-convex domain is searched past its boundary") {
  // An L-shaped domain of hexahedra: the walk from one arm to the other leaves the mesh.
  std::vector<test::Element> keep;
  std::vector<Vec3d> nodes;
  const int n = 4;
  auto id = [](int i, int j, int k) { return i + 5 * (j + 5 * k); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) nodes.push_back({i * 0.5, j * 0.5, k * 0.5});
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        if (i >= 2 && j >= 2) continue;
        keep.push_back({test::Shape::kHex,
                        {id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k), id(i, j, k + 1),
                         id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)}});
      }
  const UnstructuredField f = MakeField(test::BuildPolyMesh(nodes, keep), LinearGas{});
  FieldHint h;
  GasSample g;
  REQUIRE(f.Sample({1.8, 0.2, 1.0}, 0, &h, &g));  // one arm
  REQUIRE(f.Sample({0.2, 1.8, 1.0}, 0, &h, &g));  // the other: the straight walk exits the mesh
  CHECK_FALSE(f.Sample({1.5, 1.5, 1.0}, 0, &h, &g));  // the missing quadrant
}

bool SameBits(const GasSample& a, const GasSample& b) {
  const double va[] = {a.rho_kgpm3, a.p_Pa, a.T_K, a.a_mps, a.v_air_W.x, a.v_air_W.y, a.v_air_W.z, a.cell_size_m};
  const double vb[] = {b.rho_kgpm3, b.p_Pa, b.T_K, b.a_mps, b.v_air_W.x, b.v_air_W.y, b.v_air_W.z, b.cell_size_m};
  return std::memcmp(va, vb, sizeof va) == 0;
}

// Lanes moving through `f` by steps of `step` (most stay in their cell when
// it is small, they cross cells when it is not, some leave the mesh and
// come back), asked through the batch interface and one by one with hints
// of their own: every lane must get the same answer, bits and hint.
// Returns the number of lookups served.
int CheckBatchEqualsScalar(const UnstructuredField& f, double step, int passes, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.2, 2.2), v(-1, 1), t01(-0.5, 2.5);
  std::uniform_int_distribution<std::int64_t> cell(0, f.mesh().num_cells - 1);
  constexpr int kN = 43;  // a few SIMD groups and a scalar tail
  double x[kN], y[kN], z[kN], t[kN];
  FieldHint hb[kN], hs[kN];
  for (int i = 0; i < kN; ++i) {
    const Vec3d p = test::Distort(u(rng), u(rng), u(rng));
    x[i] = p.x, y[i] = p.y, z[i] = p.z, t[i] = t01(rng);
  }
  int served = 0;
  for (int pass = 0; pass < passes; ++pass) {
    if (pass % 7 == 3) {
      // wrong and empty hints, for both paths alike
      for (int i = 0; i < kN; i += 3) hb[i] = hs[i] = FieldHint{0, cell(rng)};
      for (int i = 1; i < kN; i += 5) hb[i] = hs[i] = FieldHint{};
      hb[2] = hs[2] = FieldHint{0, f.mesh().num_cells + 5};  // out of range
    }
    if (pass == passes / 2) {  // lanes gone bad: not a number, infinitely far
      x[5] = std::numeric_limits<double>::quiet_NaN();
      y[11] = std::numeric_limits<double>::infinity();
      z[20] = -std::numeric_limits<double>::infinity();
    }
    GasSample gb[kN], gs[kN];
    bool ib[kN], is[kN];
    test::SampleLanes(f, kN, x, y, z, t, hb, gb, ib);
    for (int i = 0; i < kN; ++i) is[i] = f.Sample({x[i], y[i], z[i]}, t[i], &hs[i], &gs[i]);
    for (int i = 0; i < kN; ++i) {
      CAPTURE(pass);
      CAPTURE(i);
      REQUIRE(ib[i] == is[i]);
      CHECK(hb[i].cell == hs[i].cell);
      served += ib[i];
      if (ib[i]) CHECK(SameBits(gb[i], gs[i]));
      if (!ib[i]) CHECK(SameBits(gb[i], GasSample{}));  // outside: zeros
    }
    // a step, reflected back into the mesh's neighbourhood
    auto move = [&](double& c) {
      c += step * v(rng);
      if (!std::isfinite(c)) c = 1.0;
      if (c < -0.3) c = -0.6 - c;
      if (c > 2.3) c = 4.6 - c;
    };
    for (int i = 0; i < kN; ++i) move(x[i]), move(y[i]), move(z[i]), t[i] += 0.05;
  }
  return served;
}

TEST_CASE("unstructured field: the batch interface gives every lane the bits of the scalar lookup") {
  const LinearGas lin;
  for (const bool tets : {false, true}) {
    CAPTURE(tets);
    PolyMesh m = test::MixedMesh(4, 0.5, tets);
    // three snapshots: lanes at different times blend different pairs
    GasSnapshots s;
    for (int k = 0; k < 3; ++k) {
      LinearGas at = lin;
      at.rho0 += 0.1 * k, at.v0.x -= 2.0 * k, at.grad_T.z += 0.5 * k;
      const NodalGas g = at.At(m.p_W);
      s.Add(1.0 * k, g, 0, g.size());
    }
    const UnstructuredField f(std::move(m), std::move(s));
    const int stay = CheckBatchEqualsScalar(f, 0.01, 60, 31);  // most lanes stay in their cell
    const int cross = CheckBatchEqualsScalar(f, 0.3, 60, 32);  // most cross one or more cells
    std::printf("unstructured batch (%s): %d and %d lookups served\n", tets ? "tets" : "mixed", stay, cross);
    CHECK(stay > 1000);
    CHECK(cross > 1000);
  }
}

TEST_CASE("unstructured field: cells too large for the batch path are served by its scalar fallback") {
  // One polyhedron of 10 faces (a hexagonal prism: 12 nodes) amid hexahedra.
  std::vector<Vec3d> nodes;
  std::vector<test::Element> hexes;
  auto id = [](int i, int j, int k) { return i + 4 * (j + 4 * k); };
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) nodes.push_back(test::Distort(i * 0.5, j * 0.5, k * 0.5));
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
        hexes.push_back({test::Shape::kHex,
                         {id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k), id(i, j, k + 1),
                          id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)}});
  PolyMesh m = test::BuildPolyMesh(nodes, hexes);
  // Merge the two hexahedra at the centre column (cells 13 and 22) into one cell of 10 faces.
  const std::int32_t keep = 13, gone = 22;
  std::vector<std::int64_t> offsets{0};
  std::vector<std::int32_t> fnodes, cl, cr;
  for (std::size_t f = 0; f < m.num_faces(); ++f) {
    std::int32_t a = m.face_cl[f], b = m.face_cr[f];
    if ((a == keep && b == gone) || (a == gone && b == keep)) continue;  // the shared face disappears
    if (a == gone) a = keep;
    if (b == gone) b = keep;
    for (std::int64_t k = m.face_offsets[f]; k < m.face_offsets[f + 1]; ++k) fnodes.push_back(m.face_nodes[static_cast<std::size_t>(k)]);
    offsets.push_back(static_cast<std::int64_t>(fnodes.size()));
    cl.push_back(a > gone ? a - 1 : a);
    cr.push_back(b > gone ? b - 1 : b);
  }
  m.face_offsets = offsets, m.face_nodes = fnodes, m.face_cl = cl, m.face_cr = cr;
  m.num_cells -= 1;
  const UnstructuredField f = MakeField(std::move(m), LinearGas{});
  const int served = CheckBatchEqualsScalar(f, 0.05, 40, 33);
  CHECK(served > 300);
  // the merged cell serves the linear field exactly
  FieldHint h;
  GasSample g;
  const Vec3d x = test::Distort(0.75, 0.75, 1.0);
  REQUIRE(f.Sample(x, 0, &h, &g));
  CHECK(h.cell == keep);
  CHECK(LinearGas{}.Error(g, x) < 1e-10);
}

// Overset blanking on MixedMesh(4, 0.5): iblank 2 or 3 (blanked) on the nodes
// of the lattice planes x = 1 and 1.5, 1 (fringe, live) on x = 0.5, 0 elsewhere;
// the distortion moves no node by more than 0.08, so the planes stay apart.
// Only the slab of cells between x = 1 and 1.5 has every node >= 2; the cells
// beside it have some blanked nodes but stay live.
std::vector<std::uint8_t> SlabIblank(const PolyMesh& m) {
  std::vector<std::uint8_t> iblank(m.num_nodes(), 0);
  for (std::size_t i = 0; i < m.num_nodes(); ++i) {
    const double x = m.p_W[i].x;
    if (x > 0.9 && x < 1.6) iblank[i] = static_cast<std::uint8_t>(2 + i % 2);
    if (x > 0.4 && x < 0.6) iblank[i] = 1;
  }
  return iblank;
}

// Per cell, from the cell's own node set (not the field's code): 2 when every
// node is >= 2 (blanked), 1 when some but not all are, else 0.
std::vector<int> CellBlanking(const PolyMesh& m, const std::vector<std::uint8_t>& iblank) {
  std::vector<std::vector<std::int32_t>> nodes(static_cast<std::size_t>(m.num_cells));
  for (std::size_t f = 0; f < m.num_faces(); ++f)
    for (std::int64_t k = m.face_offsets[f]; k < m.face_offsets[f + 1]; ++k) {
      const std::int32_t n = m.face_nodes[static_cast<std::size_t>(k)];
      nodes[static_cast<std::size_t>(m.face_cl[f])].push_back(n);
      if (m.face_cr[f] >= 0) nodes[static_cast<std::size_t>(m.face_cr[f])].push_back(n);
    }
  std::vector<int> out;
  for (const std::vector<std::int32_t>& cell : nodes) {
    std::size_t high = 0;
    for (std::int32_t n : cell) high += iblank[static_cast<std::size_t>(n)] >= 2;
    out.push_back(high == cell.size() ? 2 : high > 0 ? 1 : 0);
  }
  return out;
}

UnstructuredField MakeBlankedField(PolyMesh m, const LinearGas& lin, const std::vector<std::uint8_t>& iblank) {
  GasSnapshots s;
  const NodalGas g = lin.At(m.p_W);
  s.Add(0.0, g, 0, g.size());
  return UnstructuredField(std::move(m), std::move(s), iblank);
}

TEST_CASE("unstructured field: a blanked cell is never served; live cells, blanked nodes or not, still are") {
  const LinearGas lin;
  for (const bool tets : {false, true}) {
    CAPTURE(tets);
    const PolyMesh m = test::MixedMesh(4, 0.5, tets);
    const std::vector<std::uint8_t> iblank = SlabIblank(m);
    const std::vector<int> blanking = CellBlanking(m, iblank);
    const UnstructuredField plain = MakeField(m, lin), f = MakeBlankedField(m, lin, iblank);
    CHECK(f.num_blanked_cells() == std::count(blanking.begin(), blanking.end(), 2));
    // the slab's 16 lattice cells: 6 tets each, or 8 prism pairs, 4 hexes and 4 x 6 pyramids
    CHECK(f.num_blanked_cells() == (tets ? 96 : 44));
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> u(0.05, 1.95);
    FieldHint walk_hint;
    int refused = 0, served_partial = 0;
    for (int n = 0; n < 3000; ++n) {
      const Vec3d x = test::Distort(u(rng), u(rng), u(rng));
      FieldHint any;
      const std::int64_t cell = plain.Locate(x, &any);
      REQUIRE(cell >= 0);
      const int b = blanking[static_cast<std::size_t>(cell)];
      FieldHint search_hint;
      GasSample gw, gs, g0;
      const bool by_walk = f.Sample(x, 0, &walk_hint, &gw), by_search = f.Sample(x, 0, &search_hint, &gs);
      CAPTURE(cell);
      CHECK(by_walk == (b != 2));
      CHECK(by_search == (b != 2));
      CHECK(f.Locate(x, &any) == (b == 2 ? -1 : cell));
      REQUIRE(plain.Sample(x, 0, &any, &g0));
      if (by_walk) CHECK(SameBits(gw, g0));  // the cell plain serves, with its bits
      if (by_search) CHECK(SameBits(gs, g0));
      refused += b == 2;
      served_partial += b == 1 && by_walk;
    }
    std::printf("unstructured blanking (%s): %d of 3000 points in blanked cells, %d served in partly blanked ones\n",
                tets ? "tets" : "mixed", refused, served_partial);
    CHECK(refused > 300);
    CHECK(served_partial > 300);

    // the walk crosses the blanked slab to a live cell beyond it
    FieldHint h;
    GasSample g;
    REQUIRE(f.Sample(test::Distort(0.3, 1.1, 0.9), 0, &h, &g));
    CHECK(f.Sample(test::Distort(1.8, 0.9, 1.1), 0, &h, &g));
    CHECK_FALSE(f.Sample(test::Distort(1.25, 1.0, 1.0), 0, &h, &g));
  }
}

TEST_CASE("unstructured field: with blanked cells the batch interface still gives every lane the scalar bits") {
  const LinearGas lin;
  for (const bool tets : {false, true}) {
    CAPTURE(tets);
    PolyMesh m = test::MixedMesh(4, 0.5, tets);
    const std::vector<std::uint8_t> iblank = SlabIblank(m);
    const UnstructuredField f = MakeBlankedField(std::move(m), lin, iblank);
    const int stay = CheckBatchEqualsScalar(f, 0.01, 60, 41);
    const int cross = CheckBatchEqualsScalar(f, 0.3, 60, 42);
    CHECK(stay > 1000);
    CHECK(cross > 1000);
    // lanes hinted in the live cells beside the slab, all asked inside it: none served
    constexpr int kN = 16;
    double x[kN], y[kN], z[kN], t[kN];
    FieldHint hints[kN];
    for (int i = 0; i < kN; ++i) {
      const double a = 0.2 + 0.1 * i;
      FieldHint side;
      GasSample g;
      REQUIRE(f.Sample(test::Distort(i % 2 ? 0.8 : 1.7, a, 2.0 - a), 0, &side, &g));
      const Vec3d p = test::Distort(i % 2 ? 1.1 : 1.4, a, 2.0 - a);
      x[i] = p.x, y[i] = p.y, z[i] = p.z, t[i] = 0, hints[i] = side;
    }
    GasSample out[kN];
    bool inside[kN];
    test::SampleLanes(f, kN, x, y, z, t, hints, out, inside);
    for (int i = 0; i < kN; ++i) {
      CAPTURE(i);
      CHECK_FALSE(inside[i]);
    }
  }
}

TEST_CASE("unstructured field: an iblank that is not one value per node is refused") {
  const PolyMesh m = test::MixedMesh(2, 1.0);
  CHECK_THROWS_AS(MakeBlankedField(m, LinearGas{}, std::vector<std::uint8_t>(m.num_nodes() - 1, 2)),
                  std::invalid_argument);
  CHECK(MakeBlankedField(m, LinearGas{}, {}).num_blanked_cells() == 0);
}

}  // namespace
}  // namespace dtraj
