#include "aero/estimate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "aero/check.hpp"
#include "io/csv_table.hpp"
#include "io/input_error.hpp"
#include "io/output_writers.hpp"
#include "io/units.hpp"
#include "kernel/aero_loads.hpp"
#include "kernel/trajectory.hpp"

namespace dtraj::aero {
namespace {

std::string Num(double x) { return FormatNumber(x); }

// Stencil half-width: rows i-2 .. i+2 (five points, fourth order).
constexpr int kHalf = 2;
// Stencils whose shortest time step is below this fraction of the longest are skipped.
constexpr double kMinSpacingRatio = 0.25;

}  // namespace

std::vector<double> DerivativeWeights(const std::vector<double>& x, double x0) {
  // Fornberg (1988), "Generation of finite difference formulas on arbitrarily
  // spaced grids", for the derivative orders 0 and 1 only
  const std::size_t n = x.size();
  std::vector<double> c0(n, 0.0), c1(n, 0.0);
  double a1 = 1.0, a4 = x[0] - x0;
  c0[0] = 1.0;
  for (std::size_t i = 1; i < n; ++i) {
    double a2 = 1.0;
    const double a5 = a4;
    a4 = x[i] - x0;
    for (std::size_t j = 0; j < i; ++j) {
      const double a3 = x[i] - x[j];
      a2 *= a3;
      if (j == i - 1) {
        c1[i] = a1 * (c0[i - 1] - a5 * c1[i - 1]) / a2;
        c0[i] = -a1 * a5 * c0[i - 1] / a2;
      }
      c1[j] = (a4 * c1[j] - c0[j]) / a3;
      c0[j] = a4 * c0[j] / a3;
    }
    a1 = a2;
  }
  return c1;
}

namespace {

HistorySamples FromTable(const CsvTable& t) {
  HistorySamples h;
  h.source = t.file();
  const bool us = t.Find("vx_ftps") >= 0;
  const Units u = UnitsOf(us ? UnitSystem::kUS : UnitSystem::kSI);
  if (t.Find("lat_deg") >= 0) {
    t.Fail(t.header_line(),
           "a history of the Earth model (column lat_deg): the estimator models a non-rotating flat Earth "
           "(rates and velocity in one frame W, gravity a constant vector); re-fly the case without [earth]");
  }
  const std::string vel = us ? "ftps" : "mps";
  const std::vector<std::string> need = {"t_s",  "vx_" + vel, "vy_" + vel, "vz_" + vel, "q0",        "q1",
                                         "q2",   "q3",        "p_degps",   "q_degps",   "r_degps",   "alpha_deg",
                                         "beta_deg", "mach",  us ? "qbar_psf" : "qbar_Pa"};
  std::vector<int> col;
  std::string missing;
  for (const std::string& c : need) {
    col.push_back(t.Find(c));
    if (col.back() < 0) missing += (missing.empty() ? "" : ", ") + c;
  }
  if (!missing.empty()) {
    std::string all;
    for (const std::string& c : need) all += (all.empty() ? "" : " ") + c;
    t.Fail(t.header_line(), "missing column(s) " + missing + ": a dtraj history (docs/case_format.md, "
                            "trajectories/<id>.csv) with the columns " + all + " is expected");
  }
  const double deg = kDegToRad;
  for (const CsvTable::Row& row : t.rows()) {
    double v[15];
    for (std::size_t k = 0; k < need.size(); ++k) {
      const std::optional<double> x = t.Number(row, col[k]);
      if (!x) t.Fail(row.line, "column '" + need[k] + "' (column " + std::to_string(col[k] + 1) + ") is empty");
      v[k] = *x;
    }
    if (!h.t_s.empty() && !(v[0] > h.t_s.back())) {
      t.Fail(row.line, "column 't_s': time " + Num(v[0]) + " s does not increase (the row on line " +
                           std::to_string(h.line.back()) + " has " + Num(h.t_s.back()) +
                           " s): the rows must be in strictly increasing time");
    }
    const Quatd q{v[4], v[5], v[6], v[7]};
    if (!(NormSq(q) > 0.25)) {
      t.Fail(row.line, "columns q0..q3: the quaternion (" + Num(v[4]) + ", " + Num(v[5]) + ", " + Num(v[6]) + ", " +
                           Num(v[7]) + ") is not a unit quaternion");
    }
    if (v[13] < 0.0) t.Fail(row.line, "column 'mach': expected a number >= 0, got " + Num(v[13]));
    if (v[14] < 0.0) t.Fail(row.line, "column '" + need[14] + "': expected a number >= 0, got " + Num(v[14]));
    h.line.push_back(row.line);
    h.t_s.push_back(v[0]);
    h.v_W_mps.push_back({u.velocity * v[1], u.velocity * v[2], u.velocity * v[3]});
    h.q_WB.push_back(Normalized(q));
    h.w_B_radps.push_back({deg * v[8], deg * v[9], deg * v[10]});
    h.alpha_rad.push_back(deg * v[11]);
    h.beta_rad.push_back(deg * v[12]);
    h.mach.push_back(v[13]);
    h.qbar_Pa.push_back(u.pressure * v[14]);
  }
  if (h.size() < 2 * kHalf + 1) {
    t.Fail(h.line.empty() ? t.header_line() : h.line.back(),
           "too few rows: " + std::to_string(h.size()) + " (the 5-point derivative needs at least " +
               std::to_string(2 * kHalf + 1) + ")");
  }
  return h;
}

}  // namespace

HistorySamples ReadHistoryCsv(const std::string& path) { return FromTable(CsvTable::Read(path)); }

HistorySamples ParseHistoryCsv(std::string_view text, const std::string& name_for_messages) {
  return FromTable(CsvTable::Parse(text, name_for_messages));
}

void CheckAxisymmetric(const AeroDatabase& db, double tolerance) {
  CheckOptions c;
  c.symmetry = Symmetry::kRevolution;
  c.tolerance = tolerance;
  c.max_listed = 1;
  const std::string file = db.source.empty() ? db.shape : db.source;
  for (const CheckResult& r : CheckDatabase(db, c)) {
    if (r.name.rfind("symmetry consistency", 0) != 0 || r.status != CheckStatus::kFail) continue;
    std::string msg = "the database is not a body of revolution about x within " + Num(tolerance) +
                      " (--axisymmetry-tolerance): " + r.detail;
    if (!r.where.empty()) msg += "; first: " + r.where.front();
    throw InputError({file, 0}, msg + "; the estimate reduces the loads to CA, CN, Cm in the plane of alpha_t");
  }
}

EstimateResult EstimateCoefficients(const HistorySamples& h, const AeroDatabase& db, const EstimateOptions& opt) {
  const std::string cmd = "aero estimate";
  if (!(opt.mass_kg > 0.0) || !std::isfinite(opt.mass_kg)) {
    throw std::invalid_argument(cmd + ": the mass must be a number > 0 [kg] (--mass), got " + Num(opt.mass_kg));
  }
  Mat3d I_inv;
  for (double m : opt.I_B.m) {
    if (!std::isfinite(m)) throw std::invalid_argument(cmd + ": the inertia must be finite (--inertia)");
  }
  if (!(opt.I_B.m[0] > 0.0 && opt.I_B.m[4] > 0.0 && opt.I_B.m[8] > 0.0) || !InvertMatrix(opt.I_B, &I_inv)) {
    throw std::invalid_argument(cmd + ": the inertia tensor must be positive definite (--inertia Ixx,Iyy,Izz [kg m^2])");
  }
  const double S = opt.ref_area_m2 > 0.0 ? opt.ref_area_m2 : db.ref_area_m2;
  const double L = opt.ref_length_m > 0.0 ? opt.ref_length_m : db.ref_length_m;
  if (!(S > 0.0) || !(L > 0.0) || !std::isfinite(S) || !std::isfinite(L)) {
    throw std::invalid_argument(cmd + ": the reference area and length must be > 0 (--ref-area, --ref-length)");
  }
  if (opt.cm_offset_B_m.y != 0.0 || opt.cm_offset_B_m.z != 0.0) {
    throw std::invalid_argument(cmd + ": the CM must lie on the body axis (--cm-offset x,0,0) for the axisymmetric "
                                      "reduction, got y = " + Num(opt.cm_offset_B_m.y) + ", z = " + Num(opt.cm_offset_B_m.z));
  }
  CheckAxisymmetric(db, opt.axisymmetry_tolerance);
  if (h.size() < 2 * kHalf + 1) {
    throw InputError({h.source, 0}, "too few rows: " + std::to_string(h.size()) + " (at least 5 are needed)");
  }

  // the engine's load model, one body
  AeroTableSet tables;
  const int id = tables.Add(db);
  BodyParams<double> body = MakeBodyParams(opt.mass_kg, opt.I_B, S, L, -opt.cm_offset_B_m, id, NAN);
  AeroSettings settings;
  settings.v_min_damping_mps = opt.v_min_damping_mps;

  EstimateResult res;
  res.skipped_ends = 2 * kHalf;
  const int n = static_cast<int>(h.size());
  for (int i = kHalf; i < n - kHalf; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const double qbar = h.qbar_Pa[k];
    const Mat3d R = ToMatrix(h.q_WB[k]);
    const Vec3d v_rel_B = RotateInv(R, h.v_W_mps[k] - opt.wind_W_mps);
    const double V = Norm(v_rel_B);
    if (!(qbar > opt.min_qbar_Pa) || !(qbar > 0.0) || !(V >= settings.v_zero_mps)) {
      ++res.skipped_low_qbar;
      continue;
    }

    // derivatives at t_i: 5-point weights on the local times (relative to t_i, for round-off)
    std::vector<double> x;
    for (int j = i - kHalf; j <= i + kHalf; ++j) x.push_back(h.t_s[static_cast<std::size_t>(j)] - h.t_s[k]);
    // a very uneven stencil (a last step cut short at the time limit) amplifies round-off
    double dt_min = x[1] - x[0], dt_max = dt_min;
    for (std::size_t j = 2; j < x.size(); ++j) {
      dt_min = std::min(dt_min, x[j] - x[j - 1]);
      dt_max = std::max(dt_max, x[j] - x[j - 1]);
    }
    if (dt_min < kMinSpacingRatio * dt_max) {
      ++res.skipped_uneven;
      continue;
    }
    const std::vector<double> w = DerivativeWeights(x, 0.0);
    Vec3d a_W{0, 0, 0}, wdot_B{0, 0, 0};
    for (int j = 0; j <= 2 * kHalf; ++j) {
      const std::size_t r = static_cast<std::size_t>(i - kHalf + j);
      // differences from row i keep the sums small (the weights add up to 0)
      a_W = a_W + w[static_cast<std::size_t>(j)] * (h.v_W_mps[r] - h.v_W_mps[k]);
      wdot_B = wdot_B + w[static_cast<std::size_t>(j)] * (h.w_B_radps[r] - h.w_B_radps[k]);
    }

    // loads from the motion: gravity removed in W, Euler's equations in B
    const Vec3d F_B = opt.mass_kg * RotateInv(R, a_W - opt.g_W_mps2);
    const Vec3d wb = h.w_B_radps[k];
    const Vec3d M_B = opt.I_B * wdot_B + Cross(wb, opt.I_B * wb);
    const double qS = qbar * S, qSL = qS * L;
    const Vec3d CF_est = (1.0 / qS) * F_B, CM_est = (1.0 / qSL) * M_B;

    // the table: the engine's loads at the row's flow direction, airspeed, Mach and qbar
    const double al = h.alpha_rad[k], be = h.beta_rad[k];
    const Vec3d dir{std::cos(al) * std::cos(be), std::sin(be), std::sin(al) * std::cos(be)};
    const double mismatch = std::acos(std::clamp(Dot(dir, (1.0 / V) * v_rel_B), -1.0, 1.0)) / kDegToRad;
    if (mismatch > res.max_flow_mismatch_deg) {
      res.max_flow_mismatch_deg = mismatch;
      res.max_flow_mismatch_line = h.line[k];
    }
    AirState<double> air{};
    air.rho = 2.0 * qbar / (V * V);
    air.a = h.mach[k] > 0.0 ? V / h.mach[k] : std::numeric_limits<double>::infinity();
    air.p = 0.0;
    air.T = 0.0;
    air.mu = 0.0;
    const AeroEval<double> e = AeroLoads(tables, settings, body, V * dir, wb, air);
    // the damping part alone: the same loads with the rates zeroed
    const AeroEval<double> e0 = AeroLoads(tables, settings, body, V * dir, Vec3d{0, 0, 0}, air);
    const Vec3d CF_tab = (1.0 / qS) * e.F_B, CM_tab = (1.0 / qSL) * e.M_B, CM_static = (1.0 / qSL) * e0.M_B;

    // reduction to the plane of alpha_t
    const double vy = dir.y, vz = dir.z, rr = std::hypot(vy, vz);
    const double sphi = rr > 0.0 ? vy / rr : 0.0, cphi = rr > 0.0 ? vz / rr : 1.0;
    EstimateRow row;
    row.line = h.line[k];
    row.t_s = h.t_s[k];
    row.alpha_t_deg = std::atan2(rr, dir.x) / kDegToRad;
    row.phi_a_deg = std::atan2(sphi, cphi) / kDegToRad;
    row.mach = h.mach[k];
    row.qbar_Pa = qbar;
    auto in_plane = [&](const Vec3d& cf, const Vec3d& cm, double* ca, double* cn, double* cmt, double* cn_out,
                        double* cm_out) {
      *ca = -cf.x;
      *cn = -(cf.y * sphi + cf.z * cphi);
      *cn_out = cf.y * cphi - cf.z * sphi;
      *cmt = cm.y * cphi - cm.z * sphi;
      *cm_out = cm.y * sphi + cm.z * cphi;
    };
    in_plane(CF_est, CM_est, &row.CA_est, &row.CN_est, &row.Cm_est, &row.CN_out_est, &row.Cm_out_est);
    in_plane(CF_tab, CM_tab, &row.CA_tab, &row.CN_tab, &row.Cm_tab, &row.CN_out_tab, &row.Cm_out_tab);
    row.Cm_damp_tab = row.Cm_tab - (CM_static.y * cphi - CM_static.z * sphi);
    row.out_of_table = e.out_of_table;
    if (row.out_of_table) ++res.out_of_table;
    res.rows.push_back(row);
  }

  // statistics
  auto stats = [&](auto diff) {
    ErrorStats s;
    double sum = 0.0;
    for (const EstimateRow& r : res.rows) {
      const double d = std::fabs(diff(r));
      sum += d * d;
      if (d > s.max || s.max_line == 0) {
        s.max = d;
        s.max_line = r.line;
      }
    }
    s.rms = res.rows.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(res.rows.size()));
    return s;
  };
  res.CA = stats([](const EstimateRow& r) { return r.CA_est - r.CA_tab; });
  res.CN = stats([](const EstimateRow& r) { return r.CN_est - r.CN_tab; });
  res.Cm = stats([](const EstimateRow& r) { return r.Cm_est - r.Cm_tab; });
  res.CN_out = stats([](const EstimateRow& r) { return r.CN_out_est - r.CN_out_tab; });
  res.Cm_out = stats([](const EstimateRow& r) { return r.Cm_out_est - r.Cm_out_tab; });

  if (res.max_flow_mismatch_deg > 0.01) {
    res.warnings.push_back("the flow direction of the history's alpha_deg, beta_deg differs from that of v - wind by up "
                           "to " + Num(res.max_flow_mismatch_deg) + " deg (line " +
                           std::to_string(res.max_flow_mismatch_line) +
                           "): the wind is not the uniform --wind given; the table's damping terms use the airspeed "
                           "|v - wind|");
  }
  if (res.out_of_table > 0) {
    res.warnings.push_back(std::to_string(res.out_of_table) + " rows lie outside the table range (clamped lookup)");
  }
  if (res.rows.empty()) {
    res.warnings.push_back("no row could be estimated (every row at the ends or with qbar <= " + Num(opt.min_qbar_Pa) +
                           " Pa)");
  }
  return res;
}

namespace {

std::string Fixed(double x, int width, int prec) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%*.*f", width, prec, x);
  return buf;
}
std::string Sci(double x, int width) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%*.2e", width, x);
  return buf;
}

}  // namespace

std::string FormatEstimateReport(const HistorySamples& h, const AeroDatabase& db, const EstimateResult& r,
                                 std::size_t every) {
  std::ostringstream os;
  const std::string dbname = db.source.empty() ? db.shape : db.source;
  os << "dtraj aero estimate: " << h.source << " (" << h.size() << " rows) against " << dbname << " (" << db.shape
     << ")\n";
  os << "method: 5-point finite differences of v_W and w_B (Fornberg weights on the row times, error O(h^4)); "
        "gravity removed; Euler's equations about the CM; the history's force and moment columns unused\n";
  os << "rows estimated: " << r.rows.size() << " (skipped: " << r.skipped_ends << " at the ends, "
     << r.skipped_low_qbar << " with too little qbar, " << r.skipped_uneven << " with uneven time steps)\n\n";
  if (!r.rows.empty()) {
    if (every == 0) every = std::max<std::size_t>(1, (r.rows.size() + 39) / 40);
    os << "  line      t_s  alpha_t   Mach    CA_est    CA_tab       dCA    CN_est    CN_tab       dCN"
          "    Cm_est    Cm_tab       dCm\n";
    for (std::size_t i = 0; i < r.rows.size(); i += every) {
      const EstimateRow& x = r.rows[i];
      os << std::to_string(x.line).insert(0, std::max<int>(0, 6 - int(std::to_string(x.line).size())), ' ')
         << Fixed(x.t_s, 9, 4) << Fixed(x.alpha_t_deg, 9, 3) << Fixed(x.mach, 7, 3) << Fixed(x.CA_est, 10, 5)
         << Fixed(x.CA_tab, 10, 5) << Sci(x.CA_est - x.CA_tab, 10) << Fixed(x.CN_est, 10, 5) << Fixed(x.CN_tab, 10, 5)
         << Sci(x.CN_est - x.CN_tab, 10) << Fixed(x.Cm_est, 10, 5) << Fixed(x.Cm_tab, 10, 5)
         << Sci(x.Cm_est - x.Cm_tab, 10) << (x.out_of_table ? "  (out of table)" : "") << "\n";
    }
    if (every > 1) os << "(every " << every << "th row shown; --every 1 or --out FILE for all)\n";
    os << "\n";
  }
  auto line = [&](const char* name, const ErrorStats& s) {
    os << "  " << name << ": RMS " << Sci(s.rms, 9) << "  max " << Sci(s.max, 9) << " (line " << s.max_line << ")\n";
  };
  os << "differences est - table over " << r.rows.size() << " rows:\n";
  line("CA    ", r.CA);
  line("CN    ", r.CN);
  line("Cm    ", r.Cm);
  line("CN_out", r.CN_out);
  line("Cm_out", r.Cm_out);
  for (const std::string& w : r.warnings) os << "warning: " << w << "\n";
  return os.str();
}

void WriteEstimateCsv(std::ostream& os, const EstimateResult& r) {
  os << "line,t_s,alpha_t_deg,phi_a_deg,mach,qbar_Pa,CA_est,CA_tab,dCA,CN_est,CN_tab,dCN,Cm_est,Cm_tab,dCm,"
        "Cm_damp_tab,CN_out_est,CN_out_tab,Cm_out_est,Cm_out_tab,out_of_table\n";
  for (const EstimateRow& x : r.rows) {
    os << x.line << ',' << Num(x.t_s) << ',' << Num(x.alpha_t_deg) << ',' << Num(x.phi_a_deg) << ',' << Num(x.mach)
       << ',' << Num(x.qbar_Pa) << ',' << Num(x.CA_est) << ',' << Num(x.CA_tab) << ',' << Num(x.CA_est - x.CA_tab)
       << ',' << Num(x.CN_est) << ',' << Num(x.CN_tab) << ',' << Num(x.CN_est - x.CN_tab) << ',' << Num(x.Cm_est)
       << ',' << Num(x.Cm_tab) << ',' << Num(x.Cm_est - x.Cm_tab) << ',' << Num(x.Cm_damp_tab) << ','
       << Num(x.CN_out_est) << ',' << Num(x.CN_out_tab) << ',' << Num(x.Cm_out_est) << ',' << Num(x.Cm_out_tab)
       << ',' << (x.out_of_table ? 1 : 0) << '\n';
  }
}

}  // namespace dtraj::aero
