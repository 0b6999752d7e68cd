#include "aero/forces_to_coefficients.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "aero/symmetry.hpp"
#include "io/csv_table.hpp"
#include "io/output_writers.hpp"

namespace dtraj::aero {
namespace {

double Component(const Vec3d& v, int i) { return i == 0 ? v.x : i == 1 ? v.y : v.z; }
void SetComponent(Vec3d* v, int i, double x) { (i == 0 ? v->x : i == 1 ? v->y : v->z) = x; }

}  // namespace

double AxisConvention::Det() const {
  // det of a signed permutation: product of signs times the permutation's parity
  int inversions = 0;
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) inversions += axis[static_cast<std::size_t>(i)] > axis[static_cast<std::size_t>(j)];
  }
  return sign[0] * sign[1] * sign[2] * (inversions % 2 ? -1.0 : 1.0);
}

Vec3d AxisConvention::Polar(const Vec3d& v_file) const {
  Vec3d v_B{0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    SetComponent(&v_B, axis[static_cast<std::size_t>(i)], sign[static_cast<std::size_t>(i)] * Component(v_file, i));
  }
  return v_B;
}

Vec3d AxisConvention::Axial(const Vec3d& v_file) const { return Det() * Polar(v_file); }

AxisConvention ParseAxes(std::string_view text) {
  if (text == "body") return {};
  if (text == "cfd") return AxisConvention{{0, 1, 2}, {-1, 1, -1}};
  const std::string t(text);
  auto bad = [&]() {
    throw std::invalid_argument("axes: expected body, cfd or three signed axes such as -x,+y,-z "
                                "(the body axes the file's x, y and z point along), got '" + t + "'");
  };
  AxisConvention a;
  std::size_t pos = 0;
  bool used[3] = {false, false, false};
  for (int i = 0; i < 3; ++i) {
    const std::size_t end = i < 2 ? t.find(',', pos) : t.size();
    if (end == std::string::npos) bad();
    std::string w = t.substr(pos, end - pos);
    pos = end + 1;
    if (w.size() != 2 || (w[0] != '+' && w[0] != '-')) bad();
    const int k = w[1] == 'x' ? 0 : w[1] == 'y' ? 1 : w[1] == 'z' ? 2 : -1;
    if (k < 0 || used[k]) bad();
    used[k] = true;
    a.axis[static_cast<std::size_t>(i)] = k;
    a.sign[static_cast<std::size_t>(i)] = w[0] == '-' ? -1.0 : 1.0;
  }
  return a;
}

std::array<double, kNumStaticCoefs> TransferMomentReference(const std::array<double, kNumStaticCoefs>& c,
                                                            const Vec3d& d, double length_m) {
  std::array<double, kNumStaticCoefs> out = c;
  out[kCl] = c[kCl] + (d.y * c[kCZ] - d.z * c[kCY]) / length_m;
  out[kCm] = c[kCm] + (d.z * c[kCX] - d.x * c[kCZ]) / length_m;
  out[kCn] = c[kCn] + (d.x * c[kCY] - d.y * c[kCX]) / length_m;
  return out;
}

std::array<double, kNumStaticCoefs> ForcesToCoefficients(const Vec3d& F_file_N, const Vec3d& M_file_Nm, double qbar_Pa,
                                                         const ReferenceValues& ref) {
  const Vec3d F_B = ref.axes.Polar(F_file_N);
  const Vec3d M_B = ref.axes.Axial(M_file_Nm);
  const double qs = qbar_Pa * ref.area_m2, qsl = qs * ref.length_m;
  const std::array<double, kNumStaticCoefs> c = {F_B.x / qs, F_B.y / qs, F_B.z / qs,
                                                 M_B.x / qsl, M_B.y / qsl, M_B.z / qsl};
  // moments about the moment point -> about the origin: delta = r_ref - 0
  return TransferMomentReference(c, ref.axes.Polar(ref.p_MomentRef_file_m), ref.length_m);
}

void TransferDatabaseReference(AeroDatabase* db, const Vec3d& p_NewRef_B_m) {
  const Vec3d d = db->p_Ref_B_m - p_NewRef_B_m;
  std::array<CoefficientData, kNumStaticCoefs>& s = db->statics;
  bool any_table = false;
  for (const CoefficientData& c : s) any_table = any_table || !c.constant;
  if (any_table) {
    for (CoefficientData& c : s) {
      if (c.constant) {
        c.table.assign(db->NumNodes(), c.value);
        c.constant = false;
      }
    }
  }
  const std::size_t n = any_table ? db->NumNodes() : 1;
  for (std::size_t node = 0; node < n; ++node) {
    std::array<double, kNumStaticCoefs> c{};
    for (std::size_t k = 0; k < kNumStaticCoefs; ++k) c[k] = any_table ? s[k].table[node] : s[k].value;
    c = TransferMomentReference(c, d, db->ref_length_m);
    for (std::size_t k = 0; k < kNumStaticCoefs; ++k) (any_table ? s[k].table[node] : s[k].value) = c[k] + 0.0;
  }
  db->p_Ref_B_m = p_NewRef_B_m;
}

CoefficientRows ReadCoefficientCsv(const std::string& path, const ReferenceValues& ref) {
  const CsvTable t = CsvTable::Read(path);
  const std::vector<std::string> loads = {"fx", "fy", "fz", "mx", "my", "mz"};
  const std::vector<std::string> coefs = {"cx", "cy", "cz", "cl", "cm", "cn"};
  const std::vector<std::string> damp = {"clp", "cmq", "cnr", "clr", "cnp"};
  std::vector<std::string> allowed = {"alpha", "alpha_deg", "beta", "beta_deg", "mach", "qbar", "qbar_pa"};
  for (const auto* l : {&loads, &coefs, &damp}) allowed.insert(allowed.end(), l->begin(), l->end());
  t.CheckColumns(allowed);
  auto either = [&](const char* a, const char* b) {
    const int ia = t.Find(a), ib = t.Find(b);
    if (ia >= 0 && ib >= 0) t.Fail(t.header_line(), std::string("give ") + a + " or " + b + ", not both");
    return ia >= 0 ? ia : ib;
  };
  const int c_alpha = either("alpha", "alpha_deg"), c_beta = either("beta", "beta_deg");
  const int c_mach = t.Find("mach"), c_qbar = either("qbar", "qbar_pa");
  if (c_alpha < 0 || c_mach < 0) t.Fail(t.header_line(), "expected the columns alpha and mach (and beta, Fx Fy Fz Mx My Mz or CX CY CZ Cl Cm Cn)");
  auto find_all = [&](const std::vector<std::string>& names, std::vector<int>* cols) {
    int n = 0;
    for (const std::string& s : names) {
      cols->push_back(t.Find(s));
      n += cols->back() >= 0;
    }
    return n;
  };
  std::vector<int> c_loads, c_coefs, c_damp;
  const int n_loads = find_all(loads, &c_loads), n_coefs = find_all(coefs, &c_coefs);
  find_all(damp, &c_damp);
  const std::string want = "expected either all six loads Fx Fy Fz Mx My Mz or all six coefficients CX CY CZ Cl Cm Cn";
  if ((n_loads > 0) == (n_coefs > 0) || (n_loads > 0 && n_loads != 6) || (n_coefs > 0 && n_coefs != 6)) {
    t.Fail(t.header_line(), want + " (found " + std::to_string(n_loads) + " loads and " + std::to_string(n_coefs) +
                                " coefficients)");
  }
  const bool from_loads = n_loads == 6;
  if (from_loads && c_qbar < 0 && !(ref.qbar_Pa > 0.0)) {
    t.Fail(t.header_line(), "loads need the dynamic pressure: give a qbar column [Pa] or the qbar option");
  }
  CoefficientRows out;
  out.source = path;
  for (std::size_t d = 0; d < damp.size(); ++d) out.damping_present[d] = c_damp[d] >= 0;
  bool any_damping = false;
  for (bool b : out.damping_present) any_damping = any_damping || b;
  if (any_damping && ref.axes.Permutes()) {
    t.Fail(t.header_line(), "damping columns need an axis convention that only flips signs (no swapped axes)");
  }
  for (const CsvTable::Row& row : t.rows()) {
    auto need = [&](int col, const std::string& name) {
      const std::optional<double> v = t.Number(row, col);
      if (!v) t.Fail(row.line, "empty field: column " + name + " needs a number");
      return *v;
    };
    CoefficientRow r;
    r.line = row.line;
    r.alpha_deg = need(c_alpha, "alpha");
    r.beta_deg = c_beta >= 0 ? need(c_beta, "beta") : 0.0;
    r.mach = need(c_mach, "mach");
    if (!(r.alpha_deg >= -180.0 && r.alpha_deg <= 180.0)) t.Fail(row.line, "alpha: expected degrees in [-180, 180], got " + FormatNumber(r.alpha_deg));
    if (!(r.beta_deg >= -90.0 && r.beta_deg <= 90.0)) t.Fail(row.line, "beta: expected degrees in [-90, 90], got " + FormatNumber(r.beta_deg));
    if (r.mach < 0.0) t.Fail(row.line, "mach: expected a number >= 0, got " + FormatNumber(r.mach));
    std::array<double, 6> v{};
    const std::vector<int>& cols = from_loads ? c_loads : c_coefs;
    const std::vector<std::string>& names = from_loads ? loads : coefs;
    for (std::size_t k = 0; k < 6; ++k) v[k] = need(cols[k], names[k]);
    if (from_loads) {
      double qbar = ref.qbar_Pa;
      if (c_qbar >= 0) {
        if (const std::optional<double> q = t.Number(row, c_qbar)) qbar = *q;
      }
      if (!(qbar > 0.0)) t.Fail(row.line, "qbar: expected a dynamic pressure > 0 Pa, got " + FormatNumber(qbar));
      r.c = ForcesToCoefficients({v[0], v[1], v[2]}, {v[3], v[4], v[5]}, qbar, ref);
    } else {
      const Vec3d F_B = ref.axes.Polar({v[0], v[1], v[2]}), M_B = ref.axes.Axial({v[3], v[4], v[5]});
      r.c = TransferMomentReference({F_B.x, F_B.y, F_B.z, M_B.x, M_B.y, M_B.z}, ref.axes.Polar(ref.p_MomentRef_file_m),
                                    ref.length_m);
    }
    for (std::size_t d = 0; d < damp.size(); ++d) {
      if (!out.damping_present[d]) continue;
      // dC_i/dk^ with C_i and k axial: signs det s_i and det s_k, so s_i s_k
      const int ci = kDampingCoef[d] - kCl, ki = kDampingRate[d];
      r.d[d] = ref.axes.sign[static_cast<std::size_t>(ci)] * ref.axes.sign[static_cast<std::size_t>(ki)] *
               need(c_damp[d], damp[d]);
    }
    out.rows.push_back(r);
  }
  if (out.rows.empty()) t.Fail(0, "no rows: expected at least one data row after the header");
  return out;
}

}  // namespace dtraj::aero
