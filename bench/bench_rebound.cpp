// Facility surfaces: ensembles of tumbling bricks flown over a launch-pad-like
// scene of about 100k triangles (deck, tower, vehicle), each step's segment
// tested against the Embree scene, rebounds located and applied inside the
// step (pad_rebound/*), and the bare segment query (segment_query/*).
//
// pad_rebound/* flies the same bodies twice per iteration, with the scene and
// without it (env.surfaces = nullptr, no ground: the bodies fly the full
// second), and times the two separately: the difference of the two times per
// body-step is the cost of the facility (the crossing test of every accepted
// step, plus the location and response of the contacts), reported as
// crossing_ns_per_body_step. The benchmark's own (manual) time is that of the
// runs with the scene.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <random>

#include "bench_models.hpp"
#include "geometry/facility.hpp"

namespace dtraj::bench {
namespace {

// Layout [m]: the vehicle's axis on z_W at the origin, the tower's near face
// 20 m from the vehicle's skin on -x.
constexpr double kVehicleR = 4.0, kVehicleH = 60.0, kNoseH = 12.0;
constexpr double kTowerHalf = 5.0, kTowerH = 100.0, kTowerX = -(kVehicleR + 20.0 + kTowerHalf);
constexpr double kDeckHalf = 100.0;

// Mild relief of the deck: a few decimetres of swell and a drainage slope.
double DeckZ(double x, double y) {
  return 0.15 * std::sin(x / 11.0) * std::cos(y / 7.0) + 0.1 * std::sin((x + 2 * y) / 23.0) - 0.002 * x;
}

// 200 x 200 m, 141 x 141 quads: 39762 triangles.
TriangleMesh Deck() {
  constexpr int n = 141;
  TriangleMesh m;
  m.name = "deck";
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = -kDeckHalf + 2 * kDeckHalf * i / n, y = -kDeckHalf + 2 * kDeckHalf * j / n;
      m.vertices.push_back({x, y, DeckZ(x, y)});
    }
  auto id = [&](int i, int j) { return static_cast<std::int32_t>(i + (n + 1) * j); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// Appends a grid of nu x nv quads over the parallelogram o + s u + t v,
// s, t in [0, 1], counter-clockwise seen from u x v.
void AddPanel(TriangleMesh* m, const Vec3d& o, const Vec3d& u, const Vec3d& v, int nu, int nv) {
  const auto base = static_cast<std::int32_t>(m->vertices.size());
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) m->vertices.push_back(o + u * (double(i) / nu) + v * (double(j) / nv));
  auto id = [&](int i, int j) { return base + static_cast<std::int32_t>(i + (nu + 1) * j); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      m->triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m->triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
}

// A 10 x 10 x 100 m box, 25 x 100 quads on each side and 10 x 10 on top:
// 20200 triangles, normals outward.
TriangleMesh Tower() {
  TriangleMesh m;
  m.name = "tower";
  const double x0 = kTowerX - kTowerHalf, x1 = kTowerX + kTowerHalf, y0 = -kTowerHalf, y1 = kTowerHalf;
  const double w = 2 * kTowerHalf;
  const Vec3d up{0, 0, kTowerH};
  AddPanel(&m, {x0, y0, 0}, {w, 0, 0}, up, 25, 100);    // -y face
  AddPanel(&m, {x1, y0, 0}, {0, w, 0}, up, 25, 100);    // +x face (toward the vehicle)
  AddPanel(&m, {x1, y1, 0}, {-w, 0, 0}, up, 25, 100);   // +y face
  AddPanel(&m, {x0, y1, 0}, {0, -w, 0}, up, 25, 100);   // -x face
  AddPanel(&m, {x0, y0, kTowerH}, {w, 0, 0}, {0, w, 0}, 10, 10);  // top
  return m;
}

// A cylinder r = 4 m, h = 60 m on the deck with a 12 m conical nose: 200
// segments round, 80 rings on the body, 20 on the nose: 39800 triangles.
TriangleMesh Vehicle() {
  constexpr int na = 200, nb = 80, nc = 20;
  TriangleMesh m;
  m.name = "vehicle";
  // rings k = 0..nb on the body, nb+1..nb+nc-1 on the nose, then the apex
  for (int k = 0; k < nb + nc; ++k) {
    const double z = k <= nb ? kVehicleH * k / nb : kVehicleH + kNoseH * (k - nb) / nc;
    const double r = k <= nb ? kVehicleR : kVehicleR * (1.0 - double(k - nb) / nc);
    for (int i = 0; i < na; ++i) {
      const double a = 2 * kPi * i / na;
      m.vertices.push_back({r * std::cos(a), r * std::sin(a), z});
    }
  }
  const auto apex = static_cast<std::int32_t>(m.vertices.size());
  m.vertices.push_back({0, 0, kVehicleH + kNoseH});
  auto id = [&](int i, int k) { return static_cast<std::int32_t>(i % na + na * k); };
  for (int k = 0; k + 1 < nb + nc; ++k)
    for (int i = 0; i < na; ++i) {
      m.triangles.push_back({id(i, k), id(i + 1, k), id(i + 1, k + 1)});
      m.triangles.push_back({id(i, k), id(i + 1, k + 1), id(i, k + 1)});
    }
  for (int i = 0; i < na; ++i) m.triangles.push_back({id(i, nb + nc - 1), id(i + 1, nb + nc - 1), apex});
  return m;
}

enum Surface : std::int32_t { kDeck = 0, kTower = 1, kVehicle = 2 };

// The deck rebounds (generic e = 0.5, Coulomb mu = 0.3), the tower rebounds
// (Thornton, S355 on S355: E = 210 GPa, nu = 0.3, rho = 7850, p_y = 1.6 Y,
// docs/verification.md §9), the vehicle absorbs.
const Facility& Pad() {
  static const Facility pad = [] {
    ReboundOptions deck_opt;
    deck_opt.tangential.rule = TangentialRule::kCoulomb;
    deck_opt.tangential.mu = 0.3;
    SurfaceBehaviour deck, tower, vehicle;
    deck.rebound = MakeGenericRebound(0.5, deck_opt);
    ThorntonMaterials s355;
    s355.E_body_Pa = s355.E_surface_Pa = 210e9;
    s355.nu_body = s355.nu_surface = 0.3;
    s355.rho_body_kg_m3 = 7850.0;
    s355.yield_stress_Pa = 355e6;
    tower.rebound = MakeThorntonRebound(s355);
    vehicle.role = SurfaceRole::kAbsorb;
    return Facility({Deck(), Tower(), Vehicle()}, {deck, tower, vehicle});
  }();
  return pad;
}

// Bricks released around the vehicle, 6-15 m from its axis at 10-60 m
// height, tumbling: a third aimed at the tower's near face, a third at the
// vehicle, a third thrown down at the deck, each to arrive after 0.3-0.9 s
// (drag-free aim; drag and wind scatter them).
std::vector<BodyInit> PadBodies(std::size_t n) {
  std::vector<BodyInit> bodies = BrickBodies(n, 7);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double g = kStandardGravity;
  for (std::size_t k = 0; k < n; ++k) {
    const double a = 2 * kPi * u(rng), r = 6.0 + 9.0 * u(rng), z = 10.0 + 50.0 * u(rng);
    const Vec3d p{r * std::cos(a), r * std::sin(a), z};
    const double T = 0.3 + 0.6 * u(rng);
    Vec3d target;
    switch (k % 3) {
      case 0: target = {kTowerX + kTowerHalf, kTowerHalf * (2 * u(rng) - 1), 5.0 + 90.0 * u(rng)}; break;
      case 1: {
        const double b = 2 * kPi * u(rng);
        target = {kVehicleR * std::cos(b), kVehicleR * std::sin(b), 5.0 + 50.0 * u(rng)};
        break;
      }
      default: target = {p.x + 30 * (2 * u(rng) - 1), p.y + 30 * (2 * u(rng) - 1), 0.0}; break;
    }
    // p + v T - g T^2 / 2 = target (aimed past a near surface it just hits sooner)
    const Vec3d v = (target - p) * (1.0 / T) + Vec3d{0, 0, 0.5 * g * T};
    bodies[k].x0.set_p_W(p);
    bodies[k].x0.set_v_W(v);
  }
  return bodies;
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double Steps(const EnsembleResult& r) {
  double s = 0;
  for (const SampleOutcome& o : r.outcomes) s += o.steps;
  return s;
}

// RK4 at 1e-3 s for 1 s; the deck is the only floor. Each iteration flies
// the ensemble with and without the scene, timed separately, the order
// alternating between iterations (the machine's load drifts). The ensemble is
// flown whole: split into small parts, the ragged end of the flights with the
// scene (bodies absorbed or at rest early, lane groups draining) would be
// counted several times over as crossing cost (about 40 ns per body-step more
// with four parts of 512).
void PadRebound(benchmark::State& state, bool batch) {
  SimulationModel with = BrickModel(Method::kRk4, 1e-3, 1.0);
  with.env.surfaces = &Pad();
  SimulationModel without = with;
  without.env.surfaces = nullptr;
  constexpr std::size_t kBodies = 2048;
  const ListSampleSource src(PadBodies(kBodies));
  EnsembleOptions opt;
  opt.threads = 1;
  double steps = 0, steps_free = 0, t = 0, t_free = 0, contacts = 0, runs = 0;
  double by_surface[3] = {}, ended = 0;
  auto fly_with = [&] {
    const auto t0 = std::chrono::steady_clock::now();
    const EnsembleResult r = batch ? RunEnsemble(with, src, opt) : RunEnsembleScalar(with, src, opt);
    const double dt = Seconds(t0);
    benchmark::DoNotOptimize(r.outcomes.data());
    t += dt;
    steps += Steps(r);
    contacts += static_cast<double>(r.contacts.size());
    for (const SampleContact& c : r.contacts)
      if (c.event.surface >= 0 && c.event.surface < 3) by_surface[c.event.surface] += 1;
    for (const SampleOutcome& o : r.outcomes) ended += o.status != LaneStatus::kTimeLimit;
    return dt;
  };
  auto fly_without = [&] {
    const auto t0 = std::chrono::steady_clock::now();
    const EnsembleResult r = batch ? RunEnsemble(without, src, opt) : RunEnsembleScalar(without, src, opt);
    t_free += Seconds(t0);
    benchmark::DoNotOptimize(r.outcomes.data());
    steps_free += Steps(r);
  };
  for (auto _ : state) {
    double dt = 0;
    if (static_cast<long>(runs) % 2 == 0) {
      dt = fly_with();
      fly_without();
    } else {
      fly_without();
      dt = fly_with();
    }
    runs += 1;
    state.SetIterationTime(dt);  // the benchmark's time: the run with the scene
  }
  const double bodies = runs * kBodies;
  state.counters["body_steps_per_second"] = steps / t;
  state.counters["body_steps_per_second_no_scene"] = steps_free / t_free;
  state.counters["crossing_ns_per_body_step"] = 1e9 * (t / steps - t_free / steps_free);
  state.counters["contacts_per_second"] = contacts / t;
  state.counters["contacts_per_body"] = contacts / bodies;
  state.counters["deck_hits_per_body"] = by_surface[kDeck] / bodies;
  state.counters["tower_hits_per_body"] = by_surface[kTower] / bodies;
  state.counters["vehicle_hits_per_body"] = by_surface[kVehicle] / bodies;
  state.counters["ended_early"] = ended / bodies;  // impact on the vehicle or at rest before 1 s
}
BENCHMARK_CAPTURE(PadRebound, scalar, false)->Name("pad_rebound/scalar")->Unit(benchmark::kMillisecond)->UseManualTime();
BENCHMARK_CAPTURE(PadRebound, batch, true)->Name("pad_rebound/batch")->Unit(benchmark::kMillisecond)->UseManualTime();

// FirstHit through the SurfaceScene interface, as the stepper asks it.
// near_surface: 1-10 cm segments starting within 5 cm of a random triangle
// (area-uniform within it, triangles uniform by count), in a random
// direction; about a quarter cross. free_air: segments of the same lengths at
// random points of the volume the pad's debris flies through (|x|, |y| <
// 40 m, 0-80 m up), nearly all misses: the common case of a flight.
void SegmentQuery(benchmark::State& state, bool near_surface) {
  const Facility& pad = Pad();
  const std::vector<TriangleMesh>& meshes = pad.surfaces();
  constexpr int kSegments = 1 << 16;
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3d> a(kSegments), b(kSegments);
  for (int k = 0; k < kSegments; ++k) {
    Vec3d p;
    if (near_surface) {
      const TriangleMesh& m = meshes[static_cast<std::size_t>(k) % meshes.size()];
      const auto& tri = m.triangles[static_cast<std::size_t>(u(rng) * double(m.triangles.size())) % m.triangles.size()];
      double s = u(rng), t = u(rng);
      if (s + t > 1) s = 1 - s, t = 1 - t;
      const Vec3d& v0 = m.vertices[static_cast<std::size_t>(tri[0])];
      const Vec3d e1 = m.vertices[static_cast<std::size_t>(tri[1])] - v0, e2 = m.vertices[static_cast<std::size_t>(tri[2])] - v0;
      const Vec3d n = Cross(e1, e2) * (1.0 / Norm(Cross(e1, e2)));
      p = v0 + e1 * s + e2 * t + n * (0.1 * u(rng) - 0.05);
    } else {
      p = {80 * u(rng) - 40, 80 * u(rng) - 40, 80 * u(rng)};
    }
    Vec3d d{2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1 + 1e-3};
    d = d * ((0.01 + 0.09 * u(rng)) / Norm(d));
    a[static_cast<std::size_t>(k)] = p;
    b[static_cast<std::size_t>(k)] = p + d;
  }
  const SurfaceScene& scene = pad;
  double queries = 0, hits = 0, seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < a.size(); ++k) {
      SurfaceHit h;
      hits += scene.FirstHit(a[k], b[k], &h);
      benchmark::DoNotOptimize(h);
    }
    seconds += Seconds(t0);
    queries += kSegments;
  }
  state.counters["queries_per_second"] = benchmark::Counter(queries, benchmark::Counter::kIsRate);
  state.counters["ns_per_query"] = 1e9 * seconds / queries;
  state.counters["hit_fraction"] = hits / queries;
  state.counters["triangles"] = static_cast<double>(pad.num_triangles());
}
BENCHMARK_CAPTURE(SegmentQuery, near, true)->Name("segment_query/embree")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(SegmentQuery, free, false)
    ->Name("segment_query/embree/free_air")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace dtraj::bench
