#include "aero/symmetry.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>

#include "aero/angles.hpp"
#include "io/input_error.hpp"
#include "io/output_writers.hpp"

namespace dtraj::aero {
namespace {

struct Finding {
  int line = 0;
  std::string message;
};

std::string Num(double x) { return FormatNumber(x); }

std::string Where(const CoefficientRow& r) {
  return "alpha = " + Num(r.alpha_deg) + ", beta = " + Num(r.beta_deg) + " deg, Mach " + Num(r.mach);
}

// The rows on a complete grid: sorted unique ordinates and the row of each
// node (-1: missing).
struct RowGrid {
  std::vector<double> alpha, beta, mach;
  std::vector<int> row;  // (mach x beta x alpha), alpha fastest
  int At(std::size_t ia, std::size_t ib, std::size_t im) const {
    return row[(im * beta.size() + ib) * alpha.size() + ia];
  }
};

std::vector<double> Unique(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

std::size_t IndexOf(const std::vector<double>& v, double x) {
  return static_cast<std::size_t>(std::lower_bound(v.begin(), v.end(), x) - v.begin());
}

RowGrid BuildGrid(const CoefficientRows& rows, std::vector<Finding>* f) {
  RowGrid g;
  std::vector<double> a, b, m;
  for (const CoefficientRow& r : rows.rows) {
    a.push_back(r.alpha_deg + 0.0);
    b.push_back(r.beta_deg + 0.0);
    m.push_back(r.mach);
  }
  g.alpha = Unique(a);
  g.beta = Unique(b);
  g.mach = Unique(m);
  g.row.assign(g.alpha.size() * g.beta.size() * g.mach.size(), -1);
  for (std::size_t k = 0; k < rows.rows.size(); ++k) {
    const CoefficientRow& r = rows.rows[k];
    const std::size_t n = (IndexOf(g.mach, r.mach) * g.beta.size() + IndexOf(g.beta, r.beta_deg + 0.0)) *
                              g.alpha.size() +
                          IndexOf(g.alpha, r.alpha_deg + 0.0);
    if (g.row[n] >= 0) {
      f->push_back({r.line, "duplicate node " + Where(r) + " (first given at line " +
                                std::to_string(rows.rows[static_cast<std::size_t>(g.row[n])].line) + ")"});
    } else {
      g.row[n] = static_cast<int>(k);
    }
  }
  for (std::size_t im = 0; im < g.mach.size(); ++im) {
    for (std::size_t ib = 0; ib < g.beta.size(); ++ib) {
      for (std::size_t ia = 0; ia < g.alpha.size(); ++ia) {
        if (g.At(ia, ib, im) < 0) {
          f->push_back({0, "missing the row for alpha = " + Num(g.alpha[ia]) + ", beta = " + Num(g.beta[ib]) +
                               " deg, Mach " + Num(g.mach[im]) +
                               " (the data must be a complete alpha x beta x Mach grid)"});
        }
      }
    }
  }
  return g;
}

const char* CoefName(int k) { return kStaticCoefNames[static_cast<std::size_t>(k)]; }
const char* DampName(int k) { return kDampingCoefNames[static_cast<std::size_t>(k)]; }

// A value the symmetry requires to be 0.
void RequireZero(const CoefficientRows& rows, const CoefficientRow& r, bool damping, int k, double tol,
                 const std::string& why, std::vector<Finding>* f) {
  if (damping && !rows.damping_present[static_cast<std::size_t>(k)]) return;
  const double v = damping ? r.d[static_cast<std::size_t>(k)] : r.c[static_cast<std::size_t>(k)];
  if (!(std::fabs(v) <= tol)) {
    const std::string name = damping ? DampName(k) : CoefName(k);
    f->push_back({r.line, name + " = " + Num(v) + " at " + Where(r) + ": " + why + " requires " + name +
                              " = 0 there (tolerance " + Num(tol) + ")"});
  }
}

std::vector<Finding> CheckOctantRows(const CoefficientRows& rows, double tol, RowGrid* grid) {
  std::vector<Finding> f;
  for (const CoefficientRow& r : rows.rows) {
    if (!(r.alpha_deg >= 0.0 && r.alpha_deg <= 90.0) || !(r.beta_deg >= 0.0 && r.beta_deg <= 90.0)) {
      f.push_back({r.line, Where(r) + " lies outside the octant: octant data cover alpha and beta in [0, 90] deg"});
    }
  }
  if (!f.empty()) return f;
  *grid = BuildGrid(rows, &f);
  const RowGrid& g = *grid;
  if (g.alpha.front() != 0.0 || g.alpha.back() != 90.0) {
    f.push_back({0, "alpha values run from " + Num(g.alpha.front()) + " to " + Num(g.alpha.back()) +
                        " deg: octant data must include alpha = 0 and 90 deg (the mirror planes)"});
  }
  if (g.beta.front() != 0.0 || g.beta.back() != 90.0) {
    f.push_back({0, "beta values run from " + Num(g.beta.front()) + " to " + Num(g.beta.back()) +
                        " deg: octant data must include beta = 0 and 90 deg"});
  }
  const bool covered = f.empty();
  const std::string y = "the xz mirror plane (y -> -y) at beta = 0";
  const std::string z = "the xy mirror plane (z -> -z) at alpha = 0";
  const std::string x = "the yz mirror plane (x -> -x) at alpha = 90 deg";
  for (const CoefficientRow& r : rows.rows) {
    if (r.beta_deg == 0.0) {
      for (int k : {kCY, kCl, kCn}) RequireZero(rows, r, false, k, tol, y, &f);
    }
    if (r.alpha_deg == 0.0) {
      for (int k : {kCZ, kCl, kCm}) RequireZero(rows, r, false, k, tol, z, &f);
      for (int k : {kClr, kCnp}) RequireZero(rows, r, true, k, tol, z, &f);
    }
    if (r.alpha_deg == 90.0) {
      for (int k : {kCX, kCm, kCn}) RequireZero(rows, r, false, k, tol, x, &f);
      for (int k : {kClr, kCnp}) RequireZero(rows, r, true, k, tol, x, &f);
    }
  }
  // beta = 90 deg: the flow is along +y whatever alpha
  if (covered && f.empty() && g.row.size() > 0) {
    const std::size_t ib = g.beta.size() - 1;
    for (std::size_t im = 0; im < g.mach.size(); ++im) {
      const CoefficientRow& r0 = rows.rows[static_cast<std::size_t>(g.At(0, ib, im))];
      for (std::size_t ia = 1; ia < g.alpha.size(); ++ia) {
        const CoefficientRow& r = rows.rows[static_cast<std::size_t>(g.At(ia, ib, im))];
        for (int k = 0; k < int(kNumStaticCoefs) + int(kNumDampingCoefs); ++k) {
          const bool damping = k >= kNumStaticCoefs;
          const int kk = damping ? k - kNumStaticCoefs : k;
          if (damping && !rows.damping_present[static_cast<std::size_t>(kk)]) continue;
          const double v = damping ? r.d[static_cast<std::size_t>(kk)] : r.c[static_cast<std::size_t>(kk)];
          const double v0 = damping ? r0.d[static_cast<std::size_t>(kk)] : r0.c[static_cast<std::size_t>(kk)];
          if (!(std::fabs(v - v0) <= tol)) {
            const std::string name = damping ? DampName(kk) : CoefName(kk);
            f.push_back({r.line, name + " = " + Num(v) + " at " + Where(r) + " differs from " + Num(v0) +
                                     " at alpha = 0 (line " + std::to_string(r0.line) +
                                     "): at beta = 90 deg the flow is along y whatever alpha, so the data must "
                                     "not depend on alpha (tolerance " + Num(tol) + ")"});
          }
        }
      }
    }
  }
  return f;
}

std::vector<Finding> CheckRevolutionRows(const CoefficientRows& rows, double tol, RowGrid* grid) {
  std::vector<Finding> f;
  if (rows.damping_present[kCnr]) {
    f.push_back({0, "a body of revolution takes Cnr = Cmq (docs/physics.md 10.2): give Cmq only, not Cnr"});
  }
  if (rows.damping_present[kClr] || rows.damping_present[kCnp]) {
    f.push_back({0, "a body of revolution has no cross damping terms here: remove the Clr and Cnp columns"});
  }
  for (const CoefficientRow& r : rows.rows) {
    if (r.beta_deg != 0.0) {
      f.push_back({r.line, "beta = " + Num(r.beta_deg) + " deg: revolution data are a beta = 0 sweep"});
    } else if (!(r.alpha_deg >= 0.0 && r.alpha_deg <= 180.0)) {
      f.push_back({r.line, "alpha = " + Num(r.alpha_deg) +
                               " deg: revolution data sweep alpha_t = alpha over [0, 180] deg"});
    }
  }
  if (!f.empty()) return f;
  *grid = BuildGrid(rows, &f);
  const RowGrid& g = *grid;
  if (g.alpha.front() != 0.0 || g.alpha.back() != 180.0) {
    f.push_back({0, "alpha values run from " + Num(g.alpha.front()) + " to " + Num(g.alpha.back()) +
                        " deg: the sweep must include alpha_t = 0 and 180 deg"});
  }
  if (!f.empty()) return f;
  const std::string plane = "a body of revolution at beta = 0 (loads in the xz plane only)";
  const std::string axis = "a body of revolution with the flow along its axis";
  for (const CoefficientRow& r : rows.rows) {
    for (int k : {kCY, kCn}) RequireZero(rows, r, false, k, tol, plane, &f);
    if (r.alpha_deg == 0.0 || r.alpha_deg == 180.0) {
      for (int k : {kCZ, kCm}) RequireZero(rows, r, false, k, tol, axis, &f);
    }
  }
  return f;
}

[[noreturn]] void Refuse(const CoefficientRows& rows, std::vector<Finding> f, Symmetry s) {
  // the first offending row first; problems of the whole file after the rows
  std::stable_sort(f.begin(), f.end(), [](const Finding& a, const Finding& b) {
    return (a.line == 0 ? 1 << 30 : a.line) < (b.line == 0 ? 1 << 30 : b.line);
  });
  std::string msg = f.front().message;
  if (f.size() > 1) {
    msg += " (and " + std::to_string(f.size() - 1) + " more problem" + (f.size() > 2 ? "s" : "") +
           ")";
  }
  msg += " [symmetry " + std::string(SymmetryName(s)) + "]";
  throw InputError(FileLoc{rows.source, f.front().line}, msg);
}

void CheckOptions(const ExpandOptions& opt) {
  if (!(opt.ref_area_m2 > 0.0) || !std::isfinite(opt.ref_area_m2)) {
    throw std::invalid_argument("reference area: expected a number > 0, got " + Num(opt.ref_area_m2));
  }
  if (!(opt.ref_length_m > 0.0) || !std::isfinite(opt.ref_length_m)) {
    throw std::invalid_argument("reference length: expected a number > 0, got " + Num(opt.ref_length_m));
  }
  if (!(opt.tolerance >= 0.0) || !std::isfinite(opt.tolerance)) {
    throw std::invalid_argument("tolerance: expected a number >= 0, got " + Num(opt.tolerance));
  }
}

AeroDatabase Header(const ExpandOptions& opt) {
  AeroDatabase db;
  db.shape = opt.shape;
  db.provenance = opt.provenance;
  db.ref_area_m2 = opt.ref_area_m2;
  db.ref_length_m = opt.ref_length_m;
  return db;
}

CoefficientData Table(std::size_t n) {
  CoefficientData c;
  c.present = true;
  c.constant = false;
  c.table.assign(n, 0.0);
  return c;
}

// One output ordinate: its value, the data node it copies and the mirrors.
struct MirrorNode {
  double deg;
  std::size_t src;
  bool m1, m2;  // alpha: Z (alpha -> -alpha) and X (alpha -> 180 - alpha); beta: Y
};

std::vector<MirrorNode> Dedupe(std::vector<MirrorNode> v) {
  std::stable_sort(v.begin(), v.end(), [](const MirrorNode& a, const MirrorNode& b) { return a.deg < b.deg; });
  std::vector<MirrorNode> out;
  for (const MirrorNode& n : v) {
    if (out.empty() || out.back().deg != n.deg) out.push_back(n);
  }
  return out;
}

// Linear interpolation on strictly increasing nodes; exact at nodes.
double Interp(const std::vector<double>& x, const std::vector<double>& y, double t) {
  if (t <= x.front()) return y.front();
  if (t >= x.back()) return y.back();
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), t) - x.begin());  // x[i-1] <= t < x[i]
  if (t == x[i - 1]) return y[i - 1];
  const double w = (t - x[i - 1]) / (x[i] - x[i - 1]);
  return (1.0 - w) * y[i - 1] + w * y[i];
}

}  // namespace

Symmetry ParseSymmetry(std::string_view text) {
  if (text == "octant") return Symmetry::kOctant;
  if (text == "revolution") return Symmetry::kRevolution;
  throw std::invalid_argument("symmetry: expected octant or revolution, got '" + std::string(text) + "'");
}

const char* SymmetryName(Symmetry s) { return s == Symmetry::kOctant ? "octant" : "revolution"; }

double DampingSign(const std::array<double, kNumStaticCoefs>& s, const std::array<double, 3>& sr, int d) {
  return s[static_cast<std::size_t>(kDampingCoef[static_cast<std::size_t>(d)])] *
         sr[static_cast<std::size_t>(kDampingRate[static_cast<std::size_t>(d)])];
}

double TotalAngleOfAttackDeg(double alpha_deg, double beta_deg) {
  const SinCos a = SinCosDeg(alpha_deg), b = SinCosDeg(beta_deg);
  const double r = std::hypot(b.s, a.s * b.c);
  return std::clamp(std::atan2(r, a.c * b.c) * kRadToDeg, 0.0, 180.0);
}

std::vector<std::string> CheckSymmetry(const CoefficientRows& rows, const ExpandOptions& opt) {
  RowGrid g;
  const std::vector<Finding> f = opt.symmetry == Symmetry::kOctant ? CheckOctantRows(rows, opt.tolerance, &g)
                                                                   : CheckRevolutionRows(rows, opt.tolerance, &g);
  std::vector<std::string> out;
  for (const Finding& x : f) out.push_back(InputError(FileLoc{rows.source, x.line}, x.message).what());
  return out;
}

AeroDatabase ExpandOctant(const CoefficientRows& rows_in, const ExpandOptions& opt) {
  CheckOptions(opt);
  if (rows_in.rows.empty()) throw InputError(FileLoc{rows_in.source, 0}, "no data rows");
  RowGrid g;
  const std::vector<Finding> f = CheckOctantRows(rows_in, opt.tolerance, &g);
  if (!f.empty()) Refuse(rows_in, f, Symmetry::kOctant);

  // snap what the mirrors force to exactly 0, and beta = 90 to alpha-independence
  CoefficientRows rows = rows_in;
  const std::size_t ib90 = g.beta.size() - 1;
  for (std::size_t im = 0; im < g.mach.size(); ++im) {
    const CoefficientRow r0 = rows.rows[static_cast<std::size_t>(g.At(0, ib90, im))];
    for (std::size_t ia = 0; ia < g.alpha.size(); ++ia) {
      CoefficientRow& r = rows.rows[static_cast<std::size_t>(g.At(ia, ib90, im))];
      r.c = r0.c;
      r.d = r0.d;
      for (int k : {kCX, kCZ, kCl, kCm, kCn}) r.c[static_cast<std::size_t>(k)] = 0.0;
      for (int k : {kClr, kCnp}) r.d[static_cast<std::size_t>(k)] = 0.0;
    }
  }
  for (CoefficientRow& r : rows.rows) {
    if (r.beta_deg == 0.0) r.c[kCY] = r.c[kCl] = r.c[kCn] = 0.0;
    if (r.alpha_deg == 0.0) r.c[kCZ] = r.c[kCl] = r.c[kCm] = r.d[kClr] = r.d[kCnp] = 0.0;
    if (r.alpha_deg == 90.0) r.c[kCX] = r.c[kCm] = r.c[kCn] = r.d[kClr] = r.d[kCnp] = 0.0;
  }

  // output ordinates: alpha a, -a, 180 - a, a - 180; beta b, -b
  std::vector<MirrorNode> an, bn;
  for (std::size_t i = 0; i < g.alpha.size(); ++i) {
    const double a = g.alpha[i];
    an.push_back({a, i, false, false});
    an.push_back({-a + 0.0, i, true, false});
    an.push_back({180.0 - a, i, false, true});
    an.push_back({a - 180.0, i, true, true});
  }
  for (std::size_t j = 0; j < g.beta.size(); ++j) {
    bn.push_back({g.beta[j], j, false, false});
    bn.push_back({-g.beta[j] + 0.0, j, true, false});
  }
  an = Dedupe(an);
  bn = Dedupe(bn);

  AeroDatabase db = Header(opt);
  for (const MirrorNode& n : an) db.alpha_rad.push_back(n.deg * kDegToRad);
  for (const MirrorNode& n : bn) db.beta_rad.push_back(n.deg * kDegToRad);
  db.mach = g.mach;
  for (auto& c : db.statics) c = Table(db.NumNodes());
  for (std::size_t d = 0; d < kNumDampingCoefs; ++d) {
    if (rows.damping_present[d]) db.damping[d] = Table(db.NumNodes());
  }
  for (std::size_t im = 0; im < db.mach.size(); ++im) {
    for (std::size_t ib = 0; ib < bn.size(); ++ib) {
      for (std::size_t ia = 0; ia < an.size(); ++ia) {
        std::array<double, kNumStaticCoefs> s{1, 1, 1, 1, 1, 1};
        std::array<double, 3> sr{1, 1, 1};
        auto apply = [&](const MirrorSigns& m) {
          for (std::size_t k = 0; k < s.size(); ++k) s[k] *= m.s[k];
          for (std::size_t k = 0; k < sr.size(); ++k) sr[k] *= m.sr[k];
        };
        if (bn[ib].m1) apply(kMirrorY);
        if (an[ia].m1) apply(kMirrorZ);
        if (an[ia].m2) apply(kMirrorX);
        const CoefficientRow& r = rows.rows[static_cast<std::size_t>(g.At(an[ia].src, bn[ib].src, im))];
        const std::size_t node = db.NodeIndex(ia, ib, im);
        for (std::size_t k = 0; k < kNumStaticCoefs; ++k) db.statics[k].table[node] = s[k] * r.c[k] + 0.0;
        for (std::size_t d = 0; d < kNumDampingCoefs; ++d) {
          if (rows.damping_present[d]) {
            db.damping[d].table[node] = DampingSign(s, sr, static_cast<int>(d)) * r.d[d] + 0.0;
          }
        }
      }
    }
  }
  return db;
}

AeroDatabase ExpandRevolution(const CoefficientRows& rows_in, const ExpandOptions& opt) {
  CheckOptions(opt);
  if (rows_in.rows.empty()) throw InputError(FileLoc{rows_in.source, 0}, "no data rows");
  RowGrid g;
  const std::vector<Finding> f = CheckRevolutionRows(rows_in, opt.tolerance, &g);
  if (!f.empty()) Refuse(rows_in, f, Symmetry::kRevolution);
  const std::vector<double> alpha_deg = NodesDeg(opt.alpha_step_deg, 2, "alpha step");
  const std::vector<double> beta_deg = NodesDeg(opt.beta_step_deg, 1, "beta step");

  // the sweep per Mach, snapped: CY = Cn = 0 throughout, CZ = Cm = 0 on the axis
  const std::size_t na = g.alpha.size();
  std::vector<std::array<std::vector<double>, kNumStaticCoefs + 2>> sweep(g.mach.size());
  for (std::size_t im = 0; im < g.mach.size(); ++im) {
    for (auto& v : sweep[im]) v.assign(na, 0.0);
    for (std::size_t ia = 0; ia < na; ++ia) {
      const CoefficientRow& r = rows_in.rows[static_cast<std::size_t>(g.At(ia, 0, im))];
      const bool axis = r.alpha_deg == 0.0 || r.alpha_deg == 180.0;
      sweep[im][kCX][ia] = r.c[kCX];
      sweep[im][kCZ][ia] = axis ? 0.0 : r.c[kCZ];
      sweep[im][kCl][ia] = r.c[kCl];
      sweep[im][kCm][ia] = axis ? 0.0 : r.c[kCm];
      sweep[im][kNumStaticCoefs + 0][ia] = r.d[kClp];
      sweep[im][kNumStaticCoefs + 1][ia] = r.d[kCmq];
    }
  }

  AeroDatabase db = Header(opt);
  for (double a : alpha_deg) db.alpha_rad.push_back(a * kDegToRad);
  for (double b : beta_deg) db.beta_rad.push_back(b * kDegToRad);
  db.mach = g.mach;
  for (auto& c : db.statics) c = Table(db.NumNodes());
  const bool clp = rows_in.damping_present[kClp], cmq = rows_in.damping_present[kCmq];
  if (clp) db.damping[kClp] = Table(db.NumNodes());
  if (cmq) db.damping[kCmq] = db.damping[kCnr] = Table(db.NumNodes());
  for (std::size_t im = 0; im < db.mach.size(); ++im) {
    for (std::size_t ib = 0; ib < beta_deg.size(); ++ib) {
      for (std::size_t ia = 0; ia < alpha_deg.size(); ++ia) {
        const SinCos a = SinCosDeg(alpha_deg[ia]), b = SinCosDeg(beta_deg[ib]);
        const double v = b.s, w = a.s * b.c;
        const double r = std::hypot(v, w);
        const double alpha_t = TotalAngleOfAttackDeg(alpha_deg[ia], beta_deg[ib]);
        const double sin_phi = r > 0.0 ? v / r : 0.0, cos_phi = r > 0.0 ? w / r : 1.0;
        const auto& s = sweep[im];
        auto at = [&](std::size_t k) { return Interp(g.alpha, s[k], alpha_t); };
        const double cx = at(kCX), cz = at(kCZ), cm = at(kCm);
        const std::size_t node = db.NodeIndex(ia, ib, im);
        db.statics[kCX].table[node] = cx + 0.0;
        db.statics[kCY].table[node] = cz * sin_phi + 0.0;  // -CN sin phi with CN = -CZ
        db.statics[kCZ].table[node] = cz * cos_phi + 0.0;
        db.statics[kCl].table[node] = at(kCl) + 0.0;
        db.statics[kCm].table[node] = cm * cos_phi + 0.0;
        db.statics[kCn].table[node] = -cm * sin_phi + 0.0;
        if (clp) db.damping[kClp].table[node] = at(kNumStaticCoefs) + 0.0;
        if (cmq) db.damping[kCmq].table[node] = db.damping[kCnr].table[node] = at(kNumStaticCoefs + 1) + 0.0;
      }
    }
  }
  return db;
}

}  // namespace dtraj::aero
