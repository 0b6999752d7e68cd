#include "aero/check.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "io/aero_db_io.hpp"
#include "io/output_writers.hpp"
#include "kernel/config.hpp"

namespace dtraj::aero {
namespace {

constexpr double kSameAngleRad = 1e-9;  // ordinates closer than this are one direction

std::string Num(double x) { return FormatNumber(x); }

// All eleven values, statics then damping; `present` says which exist.
struct Coefs {
  const AeroDatabase& db;
  int Count() const { return int(kNumStaticCoefs) + int(kNumDampingCoefs); }
  const CoefficientData& Data(int k) const {
    return k < kNumStaticCoefs ? db.statics[static_cast<std::size_t>(k)]
                               : db.damping[static_cast<std::size_t>(k - kNumStaticCoefs)];
  }
  bool Present(int k) const { return k < kNumStaticCoefs || Data(k).present; }
  double At(int k, std::size_t node) const { return AeroDatabase::At(Data(k), node); }
  static const char* Name(int k) {
    return k < kNumStaticCoefs ? kStaticCoefNames[static_cast<std::size_t>(k)]
                               : kDampingCoefNames[static_cast<std::size_t>(k - kNumStaticCoefs)];
  }
};

std::string Node(const AeroDatabase& db, std::size_t ia, std::size_t ib, std::size_t im) {
  return "alpha = " + FormatDegrees(db.alpha_rad[ia]) + ", beta = " + FormatDegrees(db.beta_rad[ib]) +
         " deg, Mach " + Num(db.mach[im]);
}

// Index of the ordinate within kSameAngleRad of x, or -1.
long Find(const std::vector<double>& ord, double x) {
  const auto it = std::lower_bound(ord.begin(), ord.end(), x - kSameAngleRad);
  if (it != ord.end() && std::fabs(*it - x) <= kSameAngleRad) return it - ord.begin();
  return -1;
}

class Collector {
 public:
  Collector(CheckResult* r, const CheckOptions& o) : r_(r), o_(o) {}
  void Add(const std::string& line, double deviation) {
    ++r_->count;
    worst_ = std::max(worst_, deviation);
    if (r_->where.size() < o_.max_listed) r_->where.push_back(line);
  }
  double worst() const { return worst_; }

 private:
  CheckResult* r_;
  const CheckOptions& o_;
  double worst_ = 0.0;
};

// Whether any present coefficient is a table (not a constant): a constant is
// the same at every angle, so it needs no range, pole node or seam node.
bool AnyTable(const AeroDatabase& db) {
  const Coefs c{db};
  for (int k = 0; k < c.Count(); ++k) {
    if (c.Present(k) && !c.Data(k).constant) return true;
  }
  return false;
}

CheckResult Coverage(const AeroDatabase& db) {
  CheckResult r{"range coverage", CheckStatus::kPass, "", {}, 0};
  const double a0 = db.alpha_rad.front(), a1 = db.alpha_rad.back();
  const double b0 = db.beta_rad.front(), b1 = db.beta_rad.back();
  auto max_step = [](const std::vector<double>& v) {
    double s = 0.0;
    for (std::size_t i = 1; i < v.size(); ++i) s = std::max(s, v[i] - v[i - 1]);
    return std::round(s * kRadToDeg * 1e6) / 1e6;  // degrees, without the radian round-off
  };
  r.detail = "alpha " + FormatDegrees(a0) + " .. " + FormatDegrees(a1) + " deg (largest step " +
             Num(max_step(db.alpha_rad)) + "), beta " + FormatDegrees(b0) + " .. " + FormatDegrees(b1) +
             " deg (largest step " + Num(max_step(db.beta_rad)) + "), Mach " + Num(db.mach.front()) + " .. " +
             Num(db.mach.back()) + " (" + std::to_string(db.mach.size()) + " values)";
  // Only a table that varies along an axis needs that axis covered: a
  // coefficient given as a constant, or a table over a single ordinate of
  // the axis, is the same at every angle (the lookup clamps to it).
  const bool any_table = AnyTable(db);
  const bool alpha_varies = any_table && db.alpha_rad.size() > 1;
  const bool beta_varies = any_table && db.beta_rad.size() > 1;
  if (!any_table) r.detail += "; every coefficient is a constant, so no angle range is needed";
  const bool alpha_full = std::fabs(a0 + kPi) <= kSameAngleRad && std::fabs(a1 - kPi) <= kSameAngleRad;
  const bool beta_full = std::fabs(b0 + kPi / 2) <= kSameAngleRad && std::fabs(b1 - kPi / 2) <= kSameAngleRad;
  if (alpha_varies && !alpha_full)
    r.where.push_back("alpha must span -180 .. 180 deg for the full-sphere lookup (docs/physics.md 2.2)");
  if (beta_varies && !beta_full)
    r.where.push_back("beta must span -90 .. 90 deg for the full-sphere lookup (docs/physics.md 2.2)");
  r.count = r.where.size();
  if (r.count > 0) r.status = CheckStatus::kFail;
  return r;
}

CheckResult PoleIndependence(const AeroDatabase& db, const CheckOptions& o) {
  CheckResult r{"alpha-independence at beta = +-90 deg", CheckStatus::kPass, "", {}, 0};
  Collector col(&r, o);
  const Coefs c{db};
  int poles = 0;
  for (double pole : {-kPi / 2, kPi / 2}) {
    const long ib = Find(db.beta_rad, pole);
    if (ib < 0) continue;
    ++poles;
    for (std::size_t im = 0; im < db.mach.size(); ++im) {
      for (int k = 0; k < c.Count(); ++k) {
        if (!c.Present(k)) continue;
        const double v0 = c.At(k, db.NodeIndex(0, static_cast<std::size_t>(ib), im));
        for (std::size_t ia = 1; ia < db.alpha_rad.size(); ++ia) {
          const double v = c.At(k, db.NodeIndex(ia, static_cast<std::size_t>(ib), im));
          const double dev = std::fabs(v - v0);
          if (!(dev <= o.tolerance)) {
            col.Add(std::string(Coefs::Name(k)) + " = " + Num(v) + " at " + Node(db, ia, static_cast<std::size_t>(ib), im) +
                        ", but " + Num(v0) + " at alpha = " + FormatDegrees(db.alpha_rad[0]),
                    dev);
          }
        }
      }
    }
  }
  if (poles == 0 && !AnyTable(db)) {
    r.detail = "every coefficient is a constant, the same at every alpha";
  } else if (poles == 0) {
    r.status = CheckStatus::kWarn;
    r.detail = "no beta = +-90 deg node";
  } else if (r.count > 0) {
    r.status = CheckStatus::kFail;
    r.detail = std::to_string(r.count) + " values depend on alpha (largest deviation " + Num(col.worst()) +
               ", tolerance " + Num(o.tolerance) + "); alpha is undefined there (docs/conventions.md 6)";
  } else {
    r.detail = "within " + Num(o.tolerance);
  }
  return r;
}

// Mirror fixed points: which coefficients must vanish on which seam.
struct Seam {
  const char* name;
  bool on_alpha;  // seam is an alpha value (else beta = 0)
  double rad;
  std::vector<int> zero;  // coefficient ids (damping offset by kNumStaticCoefs)
};

CheckResult Seams(const AeroDatabase& db, const CheckOptions& o) {
  CheckResult r{"continuity across octant seams", CheckStatus::kPass, "", {}, 0};
  Collector col(&r, o);
  const Coefs c{db};
  const std::size_t na = db.alpha_rad.size(), nb = db.beta_rad.size();
  // alpha = -180 and +180 deg are one direction
  const long lo = Find(db.alpha_rad, -kPi), hi = Find(db.alpha_rad, kPi);
  int seams = 0;
  if (lo >= 0 && hi >= 0) {
    ++seams;
    for (std::size_t im = 0; im < db.mach.size(); ++im) {
      for (std::size_t ib = 0; ib < nb; ++ib) {
        for (int k = 0; k < c.Count(); ++k) {
          if (!c.Present(k)) continue;
          const double v0 = c.At(k, db.NodeIndex(static_cast<std::size_t>(lo), ib, im));
          const double v1 = c.At(k, db.NodeIndex(static_cast<std::size_t>(hi), ib, im));
          const double dev = std::fabs(v1 - v0);
          if (!(dev <= o.tolerance)) {
            col.Add(std::string(Coefs::Name(k)) + " jumps from " + Num(v0) + " at alpha = -180 to " + Num(v1) +
                        " at alpha = 180 deg (beta = " + FormatDegrees(db.beta_rad[ib]) + " deg, Mach " +
                        Num(db.mach[im]) + ")",
                    dev);
          }
        }
      }
    }
  }
  if (o.symmetry == Symmetry::kOctant) {
    const int d = kNumStaticCoefs;
    const std::vector<Seam> seam_list = {
        {"the xz plane", false, 0.0, {kCY, kCl, kCn}},
        {"the xy plane", true, 0.0, {kCZ, kCl, kCm, d + kClr, d + kCnp}},
        {"the xy plane", true, kPi, {kCZ, kCl, kCm, d + kClr, d + kCnp}},
        {"the xy plane", true, -kPi, {kCZ, kCl, kCm, d + kClr, d + kCnp}},
        {"the yz plane", true, kPi / 2, {kCX, kCm, kCn, d + kClr, d + kCnp}},
        {"the yz plane", true, -kPi / 2, {kCX, kCm, kCn, d + kClr, d + kCnp}},
    };
    for (const Seam& s : seam_list) {
      const long i = Find(s.on_alpha ? db.alpha_rad : db.beta_rad, s.rad);
      if (i < 0) continue;
      ++seams;
      for (std::size_t im = 0; im < db.mach.size(); ++im) {
        for (std::size_t j = 0; j < (s.on_alpha ? nb : na); ++j) {
          const std::size_t ia = s.on_alpha ? static_cast<std::size_t>(i) : j;
          const std::size_t ib = s.on_alpha ? j : static_cast<std::size_t>(i);
          for (int k : s.zero) {
            if (!c.Present(k)) continue;
            const double v = c.At(k, db.NodeIndex(ia, ib, im));
            if (!(std::fabs(v) <= o.tolerance)) {
              col.Add(std::string(Coefs::Name(k)) + " = " + Num(v) + " at " + Node(db, ia, ib, im) +
                          ": the mirror copies across " + s.name + " meet there only if it is 0",
                      std::fabs(v));
            }
          }
        }
      }
    }
  }
  if (seams == 0 && !AnyTable(db)) {
    r.detail = "every coefficient is a constant: nothing can jump across a seam";
  } else if (seams == 0) {
    r.status = CheckStatus::kWarn;
    r.detail = "no seam node (alpha = +-180 deg missing)";
  } else if (r.count > 0) {
    r.status = CheckStatus::kFail;
    r.detail = std::to_string(r.count) + " values jump across a seam (largest " + Num(col.worst()) + ", tolerance " +
               Num(o.tolerance) + ")";
  } else {
    r.detail = o.symmetry == Symmetry::kOctant ? "alpha = +-180 deg agree and the mirror planes' fixed-point values vanish"
                                               : "alpha = -180 and 180 deg agree";
  }
  return r;
}

// The mirror image of alpha under x -> -x, in (-180, 180].
double MirrorX(double a) { return a >= 0.0 ? kPi - a : -kPi - a; }

CheckResult OctantSymmetry(const AeroDatabase& db, const CheckOptions& o) {
  CheckResult r{"symmetry consistency (octant)", CheckStatus::kPass, "", {}, 0};
  Collector col(&r, o);
  const Coefs c{db};
  const MirrorSigns* mirrors[3] = {&kMirrorY, &kMirrorZ, &kMirrorX};
  const char* names[3] = {"xz", "xy", "yz"};
  std::size_t pairs = 0;
  for (std::size_t im = 0; im < db.mach.size(); ++im) {
    for (std::size_t ib = 0; ib < db.beta_rad.size(); ++ib) {
      for (std::size_t ia = 0; ia < db.alpha_rad.size(); ++ia) {
        const double a = db.alpha_rad[ia], b = db.beta_rad[ib];
        for (int m = 0; m < 3; ++m) {
          const long ja = m == 0 ? static_cast<long>(ia) : Find(db.alpha_rad, m == 1 ? -a : MirrorX(a));
          const long jb = m == 0 ? Find(db.beta_rad, -b) : static_cast<long>(ib);
          if (ja < 0 || jb < 0) continue;
          ++pairs;
          const std::size_t n0 = db.NodeIndex(ia, ib, im);
          const std::size_t n1 = db.NodeIndex(static_cast<std::size_t>(ja), static_cast<std::size_t>(jb), im);
          for (int k = 0; k < c.Count(); ++k) {
            if (!c.Present(k)) continue;
            const double s = k < kNumStaticCoefs ? mirrors[m]->s[static_cast<std::size_t>(k)]
                                                 : DampingSign(mirrors[m]->s, mirrors[m]->sr, k - kNumStaticCoefs);
            const double v0 = c.At(k, n0), v1 = c.At(k, n1);
            const double dev = std::fabs(v1 - s * v0);
            if (!(dev <= o.tolerance)) {
              col.Add(std::string(Coefs::Name(k)) + " = " + Num(v0) + " at " + Node(db, ia, ib, im) + " but " +
                          Num(v1) + " at its mirror image in the " + names[m] + " plane (" +
                          Node(db, static_cast<std::size_t>(ja), static_cast<std::size_t>(jb), im) + "), expected " +
                          Num(s * v0),
                      dev);
            }
          }
        }
      }
    }
  }
  if (r.count > 0) {
    r.status = CheckStatus::kFail;
    r.detail = std::to_string(r.count) + " values contradict the three mirror planes (largest deviation " +
               Num(col.worst()) + ", tolerance " + Num(o.tolerance) + ")";
  } else {
    r.detail = std::to_string(pairs) + " mirror pairs agree within " + Num(o.tolerance);
  }
  return r;
}

CheckResult RevolutionSymmetry(const AeroDatabase& db, const CheckOptions& o) {
  CheckResult r{"symmetry consistency (revolution)", CheckStatus::kPass, "", {}, 0};
  Collector col(&r, o);
  const long ib0 = Find(db.beta_rad, 0.0);
  if (ib0 < 0) {
    r.status = CheckStatus::kFail;
    r.detail = "no beta = 0 row: the sweep alpha_t = alpha at beta = 0 is the reference";
    return r;
  }
  const Coefs c{db};
  std::size_t compared = 0;
  for (std::size_t im = 0; im < db.mach.size(); ++im) {
    for (std::size_t ib = 0; ib < db.beta_rad.size(); ++ib) {
      for (std::size_t ia = 0; ia < db.alpha_rad.size(); ++ia) {
        const double ca = std::cos(db.alpha_rad[ia]), sa = std::sin(db.alpha_rad[ia]);
        const double cb = std::cos(db.beta_rad[ib]), sb = std::sin(db.beta_rad[ib]);
        const double v = sb, w = sa * cb, rr = std::hypot(v, w);
        const double alpha_t = std::atan2(rr, ca * cb);
        const long k0 = Find(db.alpha_rad, alpha_t);
        if (k0 < 0 || rr < 1e-12) continue;  // no sweep node there, or on the axis
        ++compared;
        const std::size_t ns = db.NodeIndex(static_cast<std::size_t>(k0), static_cast<std::size_t>(ib0), im);
        const std::size_t n = db.NodeIndex(ia, ib, im);
        const double sphi = v / rr, cphi = w / rr;
        const double cx = c.At(kCX, ns), cz = c.At(kCZ, ns), cl = c.At(kCl, ns), cm = c.At(kCm, ns);
        const double expect[kNumStaticCoefs] = {cx, cz * sphi, cz * cphi, cl, cm * cphi, -cm * sphi};
        for (int k = 0; k < kNumStaticCoefs; ++k) {
          const double got = c.At(k, n);
          const double dev = std::fabs(got - expect[k]);
          if (!(dev <= o.tolerance)) {
            col.Add(std::string(Coefs::Name(k)) + " = " + Num(got) + " at " + Node(db, ia, ib, im) + ", expected " +
                        Num(expect[k]) + " from the beta = 0 sweep at alpha_t = " + FormatDegrees(alpha_t) + " deg",
                    dev);
          }
        }
      }
    }
  }
  if (r.count > 0) {
    r.status = CheckStatus::kFail;
    r.detail = std::to_string(r.count) + " values contradict rotational symmetry about x (largest deviation " +
               Num(col.worst()) + ", tolerance " + Num(o.tolerance) + ")";
  } else {
    r.detail = std::to_string(compared) + " nodes whose alpha_t is a sweep node agree within " + Num(o.tolerance);
  }
  return r;
}

CheckResult DampingSigns(const AeroDatabase& db, const CheckOptions& o) {
  CheckResult r{"damping signs (Clp, Cmq, Cnr <= 0)", CheckStatus::kPass, "", {}, 0};
  Collector col(&r, o);
  int present = 0;
  for (int k : {kClp, kCmq, kCnr}) {
    const CoefficientData& d = db.damping[static_cast<std::size_t>(k)];
    if (!d.present) continue;
    ++present;
    const std::size_t n = d.constant ? 1 : d.table.size();
    for (std::size_t i = 0; i < n; ++i) {
      const double v = d.constant ? d.value : d.table[i];
      if (v > o.tolerance) {
        const std::size_t na = db.alpha_rad.size(), nb = db.beta_rad.size();
        col.Add(std::string(kDampingCoefNames[static_cast<std::size_t>(k)]) + " = " + Num(v) +
                    (d.constant ? std::string(" (constant)") : " at " + Node(db, i % na, (i / na) % nb, i / (na * nb))),
                v);
      }
    }
  }
  if (present == 0) {
    r.status = CheckStatus::kSkip;
    r.detail = "no damping derivatives";
  } else if (r.count > 0) {
    r.status = CheckStatus::kWarn;
    r.detail = std::to_string(r.count) + " positive values (anti-damping)";
  } else {
    r.detail = "all <= 0";
  }
  return r;
}

}  // namespace

std::vector<CheckResult> CheckDatabase(const AeroDatabase& db, const CheckOptions& o) {
  std::vector<CheckResult> out;
  out.push_back(Coverage(db));
  out.push_back(PoleIndependence(db, o));
  out.push_back(Seams(db, o));
  if (o.symmetry == Symmetry::kOctant) {
    out.push_back(OctantSymmetry(db, o));
  } else if (o.symmetry == Symmetry::kRevolution) {
    out.push_back(RevolutionSymmetry(db, o));
  } else {
    out.push_back({"symmetry consistency", CheckStatus::kSkip, "no symmetry declared (give --symmetry octant|revolution)", {}, 0});
  }
  out.push_back(DampingSigns(db, o));
  return out;
}

std::string FormatCheckReport(const std::string& file, const std::vector<CheckResult>& results) {
  std::ostringstream os;
  os << file << ":\n";
  int fails = 0, warns = 0;
  for (const CheckResult& r : results) {
    const char* tag = r.status == CheckStatus::kPass   ? "PASS"
                      : r.status == CheckStatus::kSkip ? "SKIP"
                      : r.status == CheckStatus::kWarn ? "WARN"
                                                       : "FAIL";
    fails += r.status == CheckStatus::kFail;
    warns += r.status == CheckStatus::kWarn;
    os << "  " << tag << " " << r.name << ": " << r.detail << "\n";
    for (const std::string& w : r.where) os << "       " << w << "\n";
    if (r.count > r.where.size()) os << "       ... and " << (r.count - r.where.size()) << " more\n";
  }
  os << (fails > 0 ? "FAILED" : "OK") << ": " << fails << " check" << (fails == 1 ? "" : "s") << " failed, " << warns
     << " warning" << (warns == 1 ? "" : "s") << "\n";
  return os.str();
}

bool AnyFailed(const std::vector<CheckResult>& results) {
  return std::any_of(results.begin(), results.end(), [](const CheckResult& r) { return r.status == CheckStatus::kFail; });
}

}  // namespace dtraj::aero
