#include "aero/newtonian.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

#include "aero/angles.hpp"
#include "io/input_error.hpp"
#include "io/output_writers.hpp"

namespace dtraj::aero {
namespace {

std::string Num(double x) { return FormatNumber(x); }

}  // namespace

double CpMaxModifiedNewtonian(double mach, double gamma) {
  if (!std::isfinite(mach) || mach < 0.0) throw std::invalid_argument("Cp_max: Mach must be finite and >= 0, got " + Num(mach));
  if (!std::isfinite(gamma) || !(gamma > 1.0)) throw std::invalid_argument("Cp_max: gamma must be > 1, got " + Num(gamma));
  const double g = gamma, m2 = mach * mach, e = g / (g - 1.0);
  if (mach > 1.0) {
    const double a = (g + 1.0) * (g + 1.0) * m2 / (4.0 * g * m2 - 2.0 * (g - 1.0));
    return 2.0 / (g * m2) * (std::pow(a, e) * (1.0 - g + 2.0 * g * m2) / (g + 1.0) - 1.0);
  }
  if (mach < 1e-8) return 1.0 + m2 / 4.0;  // the limit; the next term is O(M^4)
  // (1 + x)^e - 1 as expm1(e log1p(x)): no cancellation at small M
  return std::expm1(e * std::log1p(0.5 * (g - 1.0) * m2)) / (0.5 * g * m2);
}

NewtonianBody MakeNewtonianBody(const TriangleMesh& mesh, const std::string& source) {
  NewtonianBody b;
  b.name = mesh.name;
  if (mesh.triangles.empty()) throw InputError(FileLoc{source, 0}, "the mesh has no triangles");
  // closedness: every undirected edge once in each direction
  std::map<std::pair<int, int>, std::pair<int, int>> edges;  // (lo, hi) -> (count lo->hi, count hi->lo)
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[static_cast<std::size_t>(k)], c = t[static_cast<std::size_t>((k + 1) % 3)];
      auto& e = edges[{std::min(a, c), std::max(a, c)}];
      (a < c ? e.first : e.second) += 1;
    }
  }
  for (const auto& [key, count] : edges) {
    if (count.first != 1 || count.second != 1) {
      const Vec3d& p = mesh.vertices[static_cast<std::size_t>(key.first)];
      const Vec3d& q = mesh.vertices[static_cast<std::size_t>(key.second)];
      const int uses = count.first + count.second;
      const std::string what = uses == 1 ? "is open (used by one triangle)"
                               : uses > 2 ? "is shared by " + std::to_string(uses) + " triangles"
                                          : "joins two triangles of the same orientation";
      throw InputError(FileLoc{source, 0},
                       "the mesh must be closed and consistently oriented, but the edge from vertex " +
                           std::to_string(key.first + 1) + " (" + Num(p.x) + ", " + Num(p.y) + ", " + Num(p.z) +
                           ") to vertex " + std::to_string(key.second + 1) + " (" + Num(q.x) + ", " + Num(q.y) +
                           ", " + Num(q.z) + ") " + what);
    }
  }
  b.lo_m = b.hi_m = mesh.vertices[static_cast<std::size_t>(mesh.triangles[0][0])];
  for (const auto& t : mesh.triangles) {
    const Vec3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Vec3d& c1 = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Vec3d& c2 = mesh.vertices[static_cast<std::size_t>(t[2])];
    for (const Vec3d* p : {&a, &c1, &c2}) {
      b.lo_m = {std::min(b.lo_m.x, p->x), std::min(b.lo_m.y, p->y), std::min(b.lo_m.z, p->z)};
      b.hi_m = {std::max(b.hi_m.x, p->x), std::max(b.hi_m.y, p->y), std::max(b.hi_m.z, p->z)};
    }
    b.volume_m3 += Dot(a, Cross(c1, c2)) / 6.0;
    const Vec3d n2 = Cross(c1 - a, c2 - a);
    const double len = Norm(n2);
    if (!(len > 0.0)) continue;
    Panel p;
    p.n_B = (1.0 / len) * n2;
    p.area_m2 = 0.5 * len;
    p.p_C_B_m = (1.0 / 3.0) * (a + c1 + c2);
    b.surface_area_m2 += p.area_m2;
    b.panels.push_back(p);
  }
  if (!(b.volume_m3 > 0.0)) {
    throw InputError(FileLoc{source, 0}, "the mesh encloses a volume of " + Num(b.volume_m3) +
                                             ": its triangles must be counter-clockwise seen from outside "
                                             "(outward normals)");
  }
  return b;
}

NewtonianCoefficients EvaluateNewtonian(const NewtonianBody& body, const Vec3d& u_hat, double cp_max, double S_m2,
                                        double L_m, const Vec3d& p_Ref_B_m) {
  Vec3d F{0, 0, 0}, M{0, 0, 0};
  Vec3d dF[3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, dM[3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  const Vec3d e[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const Panel& p : body.panels) {
    const double s = Dot(u_hat, p.n_B);
    if (!(s > 0.0)) continue;  // leeward or grazing: Cp = 0
    const Vec3d d = p.p_C_B_m - p_Ref_B_m;
    const Vec3d f = (-cp_max * s * s * p.area_m2) * p.n_B;
    F = F + f;
    M = M + Cross(d, f);
    // d(s^2)/dw^_k = 2 s (2/L) (e_k x d).n
    for (int k = 0; k < 3; ++k) {
      const double ds2 = 2.0 * s * (2.0 / L_m) * Dot(Cross(e[k], d), p.n_B);
      const Vec3d df = (-cp_max * ds2 * p.area_m2) * p.n_B;
      dF[k] = dF[k] + df;
      dM[k] = dM[k] + Cross(d, df);
    }
  }
  NewtonianCoefficients out;
  const double sl = S_m2 * L_m;
  out.c = {F.x / S_m2, F.y / S_m2, F.z / S_m2, M.x / sl, M.y / sl, M.z / sl};
  out.d[kClp] = dM[0].x / sl;
  out.d[kCmq] = dM[1].y / sl;
  out.d[kCnr] = dM[2].z / sl;
  out.d[kClr] = dM[2].x / sl;
  out.d[kCnp] = dM[0].z / sl;
  for (double& v : out.c) v += 0.0;
  for (double& v : out.d) v += 0.0;
  return out;
}

AeroDatabase MakeNewtonianDatabase(const NewtonianBody& body, const NewtonianOptions& opt) {
  auto fail = [](const std::string& why) { throw std::invalid_argument(why); };
  if (opt.mach.empty()) fail("mach: expected at least one Mach number");
  for (std::size_t i = 0; i < opt.mach.size(); ++i) {
    if (!std::isfinite(opt.mach[i]) || opt.mach[i] < 0.0) fail("mach: expected numbers >= 0, got " + Num(opt.mach[i]));
    if (i > 0 && !(opt.mach[i] > opt.mach[i - 1])) fail("mach: the values must be strictly increasing");
  }
  if (opt.cp_max && (!std::isfinite(*opt.cp_max) || !(*opt.cp_max > 0.0))) fail("cp-max: expected a number > 0");
  const double S = opt.ref_area_m2 > 0.0 ? opt.ref_area_m2 : body.surface_area_m2 / 4.0;
  const double L = opt.ref_length_m > 0.0
                       ? opt.ref_length_m
                       : std::max({body.hi_m.x - body.lo_m.x, body.hi_m.y - body.lo_m.y, body.hi_m.z - body.lo_m.z});
  if (!std::isfinite(opt.ref_area_m2) || opt.ref_area_m2 < 0.0) fail("ref-area: expected a number > 0");
  if (!std::isfinite(opt.ref_length_m) || opt.ref_length_m < 0.0) fail("ref-length: expected a number > 0");
  const std::vector<double> alpha_deg = NodesDeg(opt.alpha_step_deg, 2, "alpha step");
  const std::vector<double> beta_deg = NodesDeg(opt.beta_step_deg, 1, "beta step");

  AeroDatabase db;
  db.shape = opt.shape.empty() ? body.name : opt.shape;
  db.provenance = opt.provenance;
  db.approximate = true;
  db.ref_area_m2 = S;
  db.ref_length_m = L;
  db.p_Ref_B_m = opt.p_Ref_B_m;
  for (double a : alpha_deg) db.alpha_rad.push_back(a * kDegToRad);
  for (double b : beta_deg) db.beta_rad.push_back(b * kDegToRad);
  db.mach = opt.mach;
  CoefficientData table;
  table.present = true;
  table.constant = false;
  table.table.assign(db.NumNodes(), 0.0);
  for (auto& c : db.statics) c = table;
  if (opt.damping) {
    for (auto& c : db.damping) c = table;
  }
  // every coefficient is proportional to Cp_max: evaluate once with Cp_max = 1
  for (std::size_t ib = 0; ib < beta_deg.size(); ++ib) {
    for (std::size_t ia = 0; ia < alpha_deg.size(); ++ia) {
      const UnitFlow u = FlowDirection(alpha_deg[ia], beta_deg[ib]);
      const NewtonianCoefficients unit = EvaluateNewtonian(body, {u.x, u.y, u.z}, 1.0, S, L, opt.p_Ref_B_m);
      for (std::size_t im = 0; im < db.mach.size(); ++im) {
        const double cp = opt.cp_max ? *opt.cp_max : CpMaxModifiedNewtonian(db.mach[im]);
        const std::size_t node = db.NodeIndex(ia, ib, im);
        for (std::size_t k = 0; k < kNumStaticCoefs; ++k) db.statics[k].table[node] = cp * unit.c[k] + 0.0;
        if (opt.damping) {
          for (std::size_t k = 0; k < kNumDampingCoefs; ++k) db.damping[k].table[node] = cp * unit.d[k] + 0.0;
        }
      }
    }
  }
  return db;
}

}  // namespace dtraj::aero
