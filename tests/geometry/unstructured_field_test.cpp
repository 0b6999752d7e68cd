// Point location and interpolation on unstructured meshes of every cell shape.
#include "geometry/unstructured_field.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <random>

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

}  // namespace
}  // namespace dtraj
