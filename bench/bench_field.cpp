// Flow-field throughput: point location + interpolation along coherent
// trajectories (field_lookup/*), and whole ensembles flown through a plume
// read from Plot3D, Loci and CGNS files (plume_*/*), against the scalar path
// in the same run.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <random>

#include "bench_models.hpp"
#include "bench_plume.hpp"
#include "geometry/structured_field.hpp"
#include "geometry/unstructured_field.hpp"
#include "io/field_loader.hpp"
#include "support/cgns_convert.hpp"
#include "support/grids.hpp"
#include "support/loci_fixture.hpp"
#include "support/plot3d_fixture.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::bench {
namespace {

constexpr double kGamma = 1.4, kR = 287.05, kP0 = 101325.0, kT0 = 288.15;

// Node positions of the plume grid: 80 x 80 x 120 m above the pad, cells
// clustered toward the plume axis (0.4 m there, 3 m at the edge) and sheared
// so that the grid is curvilinear.
Vec3d PlumeNode(int i, int j, int k, int ni, int nj, int nk) {
  auto cluster = [](double s) { return std::sinh(2.2 * s) / std::sinh(2.2); };  // s in [-1, 1]
  const double x = 40 * cluster(2.0 * i / (ni - 1) - 1), y = 40 * cluster(2.0 * j / (nj - 1) - 1);
  const double t = static_cast<double>(k) / (nk - 1), z = 120 * std::pow(t, 1.3);
  return {x + 1.5 * std::sin(z / 20), y + 0.8 * std::sin(x / 15), z + 0.5 * std::sin((x + y) / 25)};
}

// A buoyant jet in a crosswind: hot fast core spreading with height,
// hydrostatic pressure, the gas law for density and sound speed.
void PlumeGas(const Vec3d& x, double* rho, double* p, double* T, double* a, Vec3d* v) {
  const double b = 3.0 + 0.12 * x.z, r = std::hypot(x.x, x.y), f = std::exp(-(r / b) * (r / b));
  const double w = 60.0 * (3.0 / b) * f;
  *T = kT0 + 300.0 * (3.0 / b) * (3.0 / b) * f;
  *p = kP0 - 1.2 * kStandardGravity * x.z;
  *rho = *p / (kR * *T);
  *a = std::sqrt(kGamma * kR * *T);
  const double u_r = -0.08 * w * (r / b);  // entrainment toward the axis
  const double cx = r > 0 ? x.x / r : 0, cy = r > 0 ? x.y / r : 0;
  *v = {6.0 * std::pow(std::max(x.z, 1.0) / 120.0, 0.2) + u_r * cx, u_r * cy, w};
}

NodalGas PlumeAt(const std::vector<Vec3d>& nodes) {
  NodalGas g;
  g.Resize(nodes.size());
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    Vec3d v;
    PlumeGas(nodes[n], &g.rho_kgpm3[n], &g.p_Pa[n], &g.T_K[n], &g.a_mps[n], &v);
    g.vx_mps[n] = v.x, g.vy_mps[n] = v.y, g.vz_mps[n] = v.z;
  }
  return g;
}

// The plume grid as one curvilinear block of 61 x 61 x 81 nodes.
StructuredBlock PlumeBlock() {
  const int ni = 61, nj = 61, nk = 81;
  StructuredBlock b;
  b.ni = ni, b.nj = nj, b.nk = nk;
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) b.p_W.push_back(PlumeNode(i, j, k, ni, nj, nk));
  return b;
}

}  // namespace

// The plume written as a Plot3D grid and Q file (Fortran, float64) and read
// back through the case's loader, as a run would (bench_plume.hpp).
std::shared_ptr<const FlowField> PlotPlume() {
  static std::shared_ptr<const FlowField> field = [] {
    const StructuredBlock b = PlumeBlock();
    const NodalGas g = PlumeAt(b.p_W);
    const double rho_inf = kP0 / (kR * kT0), a_inf = std::sqrt(kGamma * kR * kT0);
    Plot3dQBlock q;
    q.ni = b.ni, q.nj = b.nj, q.nk = b.nk, q.nvar = 5;
    const std::size_t n = b.num_nodes();
    q.q.resize(5 * n);
    for (std::size_t i = 0; i < n; ++i) {
      const double r = g.rho_kgpm3[i] / rho_inf;
      const Vec3d V{g.vx_mps[i] / a_inf, g.vy_mps[i] / a_inf, g.vz_mps[i] / a_inf};
      q.q[i] = r, q.q[n + i] = r * V.x, q.q[2 * n + i] = r * V.y, q.q[3 * n + i] = r * V.z;
      q.q[4 * n + i] = g.p_Pa[i] / (rho_inf * a_inf * a_inf) / (kGamma - 1) + 0.5 * r * Dot(V, V);
    }
    test::TempDir dir("dtraj-bench");
    test::P3dFormat fmt;
    fmt.real_bytes = 8;
    dir.Write("plume.xyz", test::WriteP3dGrid({b}, fmt, false));
    dir.Write("plume.q", test::WriteP3dQ({q}, fmt));
    FieldSpec spec;
    spec.grid = dir / "plume.xyz";
    spec.solutions = {dir / "plume.q"};
    spec.reference.p_inf_Pa = kP0;
    spec.reference.T_inf_K = kT0;
    return LoadField(spec).field;
  }();
  return field;
}

namespace {

// The Plot3D plume's grid and dimensional gas written as one structured CGNS
// zone (vertex solution, SI) and read back through the case's loader.
std::shared_ptr<const FlowField> CgnsPlume() {
  static std::shared_ptr<const FlowField> field = [] {
    const StructuredBlock b = PlumeBlock();
    test::TempDir dir("dtraj-bench");
    test::cgns::WriteStructured(dir / "plume.cgns", {b}, {{PlumeAt(b.p_W)}});
    FieldSpec spec;
    spec.format = FieldFormat::kCgns;
    spec.grid = dir / "plume.cgns";
    return LoadField(spec).field;
  }();
  return field;
}

// The Loci plume's hexahedra written as one CGNS NGON_n/NFACE_n zone: the
// unstructured path of the CGNS reader (faces rebuilt from the cells).
std::shared_ptr<const FlowField> CgnsNgonPlume();

// The plume grid's nodes as an unstructured hexahedral mesh.
PolyMesh PlumeHexMesh(int ni, int nj, int nk) {
  std::vector<Vec3d> nodes;
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) nodes.push_back(PlumeNode(i, j, k, ni, nj, nk));
  auto id = [&](int i, int j, int k) { return i + ni * (j + nj * k); };
  std::vector<test::Element> hexes;
  for (int k = 0; k + 1 < nk; ++k)
    for (int j = 0; j + 1 < nj; ++j)
      for (int i = 0; i + 1 < ni; ++i)
        hexes.push_back({test::Shape::kHex,
                         {id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k), id(i, j, k + 1),
                          id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)}});
  return test::BuildPolyMesh(std::move(nodes), hexes);
}

// The same plume on an unstructured hexahedral mesh written as a Loci .vog
// and output/ directory.
std::shared_ptr<const FlowField> LociPlume() {
  static std::shared_ptr<const FlowField> field = [] {
    const PolyMesh mesh = PlumeHexMesh(41, 41, 51);
    test::TempDir dir("dtraj-bench");
    test::loci::WriteVog(dir / "plume.vog", mesh);
    test::loci::WriteLociOutput(dir / "output", "plume", "0", PlumeAt(mesh.p_W), kP0, 0.0);
    FieldSpec spec;
    spec.format = FieldFormat::kLoci;
    spec.grid = dir / "plume.vog";
    spec.output_dir = dir / "output";
    return LoadField(spec).field;
  }();
  return field;
}

std::shared_ptr<const FlowField> CgnsNgonPlume() {
  static std::shared_ptr<const FlowField> field = [] {
    const PolyMesh mesh = PlumeHexMesh(41, 41, 51);
    test::TempDir dir("dtraj-bench");
    test::cgns::WritePoly(dir / "plume_ngon.cgns", mesh, {PlumeAt(mesh.p_W)});
    FieldSpec spec;
    spec.format = FieldFormat::kCgns;
    spec.grid = dir / "plume_ngon.cgns";
    return LoadField(spec).field;
  }();
  return field;
}

// The plume on a mesh of 1,000,000 hexahedra (101^3 nodes, cells 0.4 m at
// the axis), built in memory: a large CFD grid's memory and cache traffic.
const UnstructuredField& LociPlume1M() {
  static const std::unique_ptr<const UnstructuredField> field = [] {
    PolyMesh mesh = PlumeHexMesh(101, 101, 101);
    GasSnapshots gas;
    gas.Add(0.0, PlumeAt(mesh.p_W), 0, mesh.num_nodes());
    return std::make_unique<const UnstructuredField>(std::move(mesh), std::move(gas));
  }();
  return *field;
}

// Where the lookup paths start: the plume core, or (`spread`) most of the grid.
struct PathStarts {
  Vec3d centre{0, 0, 30}, half{8, 8, 20};
};
constexpr PathStarts kCore{}, kSpread{{0, 0, 60}, {30, 30, 45}};

// Lookups along 4096 straight paths from `starts`, 64 points each, 5 cm
// apart: every path keeps its own hint, as a lane does. `batch` asks
// through the batch interface in groups of 8 paths, as the engine's lane
// groups do; otherwise one Sample per lookup.
constexpr int kPaths = 4096, kPoints = 64;
struct Paths {
  std::vector<Vec3d> start, dir;  // point k of path p: start[p] + k dir[p]
};
Paths LookupPaths(const PathStarts& starts) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  Paths paths{std::vector<Vec3d>(kPaths), std::vector<Vec3d>(kPaths)};
  for (int p = 0; p < kPaths; ++p) {
    const Vec3d& c = starts.centre;
    const Vec3d& h = starts.half;
    paths.start[p] = {c.x + h.x * u(rng), c.y + h.y * u(rng), c.z + h.z * u(rng)};
    const Vec3d d{u(rng), u(rng), u(rng) + 1e-3};
    paths.dir[p] = d * (0.05 / Norm(d));
  }
  return paths;
}

// `num_paths` < kPaths flies the first paths alone: the same lookups, whose
// cells and nodes then stay in the core's caches between one point of a path
// and its next (kPaths of them wait on the shared cache, as a lane group's
// first step of a sweep does).
void FieldLookup(benchmark::State& state, const FlowField& f, bool batch, const PathStarts& starts = kCore,
                 int num_paths = kPaths) {
  constexpr int kGroup = 8;
  const Paths paths = LookupPaths(starts);
  const std::vector<Vec3d>& start = paths.start;
  const std::vector<Vec3d>& dir = paths.dir;
  std::vector<FieldHint> hints(kPaths);
  double lookups = 0, inside = 0, seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < kPoints; ++k) {
      for (int p0 = 0; p0 < num_paths; p0 += kGroup) {
        double x[kGroup], y[kGroup], z[kGroup], t[kGroup] = {};
        double gas[GasLanes::kQuantities * kGroup];
        bool in[kGroup];
        const GasLanes g{gas, kGroup, in};
        for (int l = 0; l < kGroup; ++l) {
          const Vec3d q = start[p0 + l] + dir[p0 + l] * static_cast<double>(k);
          x[l] = q.x, y[l] = q.y, z[l] = q.z;
        }
        if (batch) {
          f.SampleLanes(kGroup, x, y, z, t, &hints[p0], g);
        } else {
          for (int l = 0; l < kGroup; ++l) {
            GasSample s;
            in[l] = f.Sample({x[l], y[l], z[l]}, t[l], &hints[p0 + l], &s);
            gas[l] = s.rho_kgpm3;
          }
        }
        for (int l = 0; l < kGroup; ++l) inside += in[l];
        benchmark::DoNotOptimize(gas);
      }
    }
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    lookups += static_cast<double>(num_paths) * kPoints;
  }
  state.counters["lookups_per_second"] = benchmark::Counter(lookups, benchmark::Counter::kIsRate);
  state.counters["ns_per_lookup"] = 1e9 * seconds / lookups;
  state.counters["inside"] = inside / lookups;
}

void BM_FieldLookupPlot3d(benchmark::State& state, bool batch) { FieldLookup(state, *PlotPlume(), batch); }
// The unstructured field's heap bytes per cell, and the cells a lookup
// moves by on the paths (untimed, one scalar pass), beside its lookup times.
void CountCells(benchmark::State& state, const FlowField& f, const PathStarts& starts = kCore) {
  if (const auto* u = dynamic_cast<const UnstructuredField*>(&f))
    state.counters["bytes_per_cell"] = static_cast<double>(u->MemoryBytes()) / u->mesh().num_cells;
  const Paths paths = LookupPaths(starts);
  double moves = 0;
  for (int p = 0; p < kPaths; ++p) {
    FieldHint hint;
    for (int k = 0; k < kPoints; ++k) {
      const std::int64_t before = hint.cell;
      GasSample s;
      f.Sample(paths.start[p] + paths.dir[p] * static_cast<double>(k), 0.0, &hint, &s);
      moves += k > 0 && hint.cell != before;
    }
  }
  state.counters["cell_changes_per_lookup"] = moves / (kPaths * (kPoints - 1));
}
void BM_FieldLookupLoci(benchmark::State& state, bool batch) {
  FieldLookup(state, *LociPlume(), batch);
  CountCells(state, *LociPlume());
}
void BM_FieldLookupLoci1M(benchmark::State& state, bool batch) {
  FieldLookup(state, LociPlume1M(), batch, kSpread);
  CountCells(state, LociPlume1M(), kSpread);
}
BENCHMARK_CAPTURE(BM_FieldLookupPlot3d, scalar, false)->Name("field_lookup/plot3d/scalar")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_FieldLookupPlot3d, batch, true)->Name("field_lookup/plot3d")->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_FieldLookupPlot3dCached(benchmark::State& state) { FieldLookup(state, *PlotPlume(), true, kCore, 256); }
BENCHMARK(BM_FieldLookupPlot3dCached)->Name("field_lookup/plot3d/paths:256")->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_FieldLookupCgns(benchmark::State& state, bool batch) { FieldLookup(state, *CgnsPlume(), batch); }
BENCHMARK_CAPTURE(BM_FieldLookupCgns, scalar, false)->Name("field_lookup/cgns/scalar")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_FieldLookupCgns, batch, true)->Name("field_lookup/cgns")->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_FieldLookupCgnsNgon(benchmark::State& state, bool batch) {
  FieldLookup(state, *CgnsNgonPlume(), batch);
  CountCells(state, *CgnsNgonPlume());
}
BENCHMARK_CAPTURE(BM_FieldLookupCgnsNgon, scalar, false)->Name("field_lookup/cgns_ngon/scalar")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_FieldLookupCgnsNgon, batch, true)->Name("field_lookup/cgns_ngon")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_FieldLookupLoci, scalar, false)->Name("field_lookup/loci/scalar")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_FieldLookupLoci, batch, true)->Name("field_lookup/loci")->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_FieldLookupLociCached(benchmark::State& state) { FieldLookup(state, *LociPlume(), true, kCore, 256); }
BENCHMARK(BM_FieldLookupLociCached)->Name("field_lookup/loci/paths:256")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_FieldLookupLoci1M, scalar, false)->Name("field_lookup/loci_1m/scalar")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_FieldLookupLoci1M, batch, true)->Name("field_lookup/loci_1m")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

// Tumbling bricks released in the plume core, 0.25 s of fixed-step RK4:
// four field samples per step.
std::vector<BodyInit> PlumeBodies(std::size_t n) {
  std::vector<BodyInit> bodies = BrickBodies(n);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (BodyInit& b : bodies) {
    b.x0.set_p_W({6 * u(rng), 6 * u(rng), 25 + 15 * u(rng)});
    b.x0.set_v_W({10 * u(rng), 10 * u(rng), 10 * u(rng)});
  }
  return bodies;
}

namespace {

void FlyPlume(benchmark::State& state, const FlowField* f, bool batch) {
  SimulationModel m = BrickModel(Method::kRk4, 1e-3, 0.25);
  m.env.field = f;
  const std::vector<BodyInit> bodies = PlumeBodies(2048);
  const ListSampleSource src(bodies);
  EnsembleOptions opt;
  opt.threads = 1;
  double steps = 0;
  for (auto _ : state) {
    const EnsembleResult r = batch ? RunEnsemble(m, src, opt) : RunEnsembleScalar(m, src, opt);
    for (const SampleOutcome& o : r.outcomes) steps += static_cast<double>(o.steps);
    benchmark::DoNotOptimize(r.outcomes.data());
  }
  state.counters["body_steps_per_second"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
}

void BM_PlumePlot3d(benchmark::State& state, bool batch) { FlyPlume(state, PlotPlume().get(), batch); }
void BM_PlumeLoci(benchmark::State& state, bool batch) { FlyPlume(state, LociPlume().get(), batch); }
void BM_PlumeCgns(benchmark::State& state, bool batch) { FlyPlume(state, CgnsPlume().get(), batch); }
void BM_PlumeCgnsNgon(benchmark::State& state, bool batch) { FlyPlume(state, CgnsNgonPlume().get(), batch); }
BENCHMARK_CAPTURE(BM_PlumePlot3d, scalar, false)->Name("plume_plot3d/scalar")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PlumePlot3d, batch, true)->Name("plume_plot3d/batch")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PlumeLoci, scalar, false)->Name("plume_loci/scalar")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PlumeLoci, batch, true)->Name("plume_loci/batch")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PlumeCgns, scalar, false)->Name("plume_cgns/scalar")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PlumeCgns, batch, true)->Name("plume_cgns/batch")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PlumeCgnsNgon, scalar, false)->Name("plume_cgns_ngon/scalar")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PlumeCgnsNgon, batch, true)->Name("plume_cgns_ngon/batch")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace dtraj::bench
