// `dtraj aero sphere` (build a sphere database from CD or CD(M)),
// `dtraj aero info` (describe and check a database), `dtraj aero expand`
// (symmetry expansion of CFD data), `dtraj aero newtonian` (tables from a
// mesh), `dtraj aero check` (consistency checks) and `dtraj aero estimate`
// (coefficients estimated from a trajectory history, against the table).
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <iostream>
#include <stdexcept>
#include <vector>

#include "aero/check.hpp"
#include "aero/estimate.hpp"
#include "aero/expand_config.hpp"
#include "aero/forces_to_coefficients.hpp"
#include "aero/newtonian.hpp"
#include "aero/symmetry.hpp"
#include "app/commands.hpp"
#include "io/aero_db_io.hpp"
#include "io/csv_table.hpp"
#include "io/mesh_reader.hpp"
#include "io/output_writers.hpp"
#include "kernel/aero_sphere.hpp"
#include "kernel/config.hpp"

namespace dtraj::cli {

namespace {

// The drag curve of a --cd-table file: columns mach and cd, Mach strictly
// increasing, CD >= 0; errors name the file and line.
void ReadCdTable(const std::string& path, std::vector<double>* mach, std::vector<double>* cd) {
  const CsvTable t = CsvTable::Read(path);
  t.CheckColumns({"mach", "cd"});
  const int c_mach = t.Find("mach"), c_cd = t.Find("cd");
  if (c_mach < 0 || c_cd < 0) t.Fail(t.header_line(), "expected the columns mach and cd");
  for (const CsvTable::Row& row : t.rows()) {
    const std::optional<double> m = t.Number(row, c_mach), d = t.Number(row, c_cd);
    if (!m || !d) t.Fail(row.line, "empty field: every row needs mach and cd");
    if (*m < 0.0) t.Fail(row.line, "mach: expected a number >= 0, got " + FormatNumber(*m));
    if (!mach->empty() && !(*m > mach->back())) {
      t.Fail(row.line, "mach values must be strictly increasing, but " + FormatNumber(*m) + " follows " +
                           FormatNumber(mach->back()));
    }
    if (*d < 0.0) t.Fail(row.line, "cd: expected a number >= 0, got " + FormatNumber(*d));
    mach->push_back(*m);
    cd->push_back(*d);
  }
  if (mach->empty()) t.Fail(0, "no rows: expected at least one (mach, cd) row after the header");
}

[[noreturn]] void Bad(const std::string& what) { throw std::invalid_argument("aero sphere: " + what); }

}  // namespace

int AeroSphere(const SphereOptions& o) {
  std::vector<double> mach, cd;
  std::string provenance = o.provenance;
  if (!o.cd_table.empty()) {
    ReadCdTable(o.cd_table, &mach, &cd);
    if (provenance.empty()) provenance = "dtraj aero sphere: CD(Mach) from " + o.cd_table;
  } else {
    if (!std::isfinite(o.cd) || o.cd < 0.0) Bad("--cd: expected a number >= 0, got " + FormatNumber(o.cd));
    mach = {0.0};
    cd = {o.cd};
    if (provenance.empty()) provenance = "dtraj aero sphere: constant CD = " + FormatNumber(o.cd);
  }
  if (provenance.find_first_of("#\r\n") != std::string::npos) {
    Bad("--provenance: the text may not contain '#' or line breaks");
  }
  double area = o.area_m2, length = o.length_m;
  if (o.diameter_m != 0.0) {
    if (!(o.diameter_m > 0.0) || !std::isfinite(o.diameter_m)) {
      Bad("--diameter: expected a number > 0, got " + FormatNumber(o.diameter_m));
    }
    area = kPi / 4.0 * o.diameter_m * o.diameter_m;
    length = o.diameter_m;
  }
  if (!(area > 0.0) || !std::isfinite(area)) Bad("--area: expected a number > 0, got " + FormatNumber(area));
  if (!(length > 0.0) || !std::isfinite(length)) Bad("--length: expected a number > 0, got " + FormatNumber(length));

  const AeroDatabase db = MakeSphereDatabase(mach, cd, area, length, o.alpha_step_deg, o.beta_step_deg, provenance);
  WriteAeroDatabaseFile(db, o.out);
  std::cout << "dtraj: wrote " << o.out << " (sphere, S = " << FormatNumber(area) << " m^2, L = "
            << FormatNumber(length) << " m, " << db.alpha_rad.size() << " x " << db.beta_rad.size() << " x "
            << db.mach.size() << " alpha x beta x Mach nodes)\n";
  return 0;
}

int AeroInfo(const std::string& path) {
  std::cout << DescribeAeroDatabase(ReadAeroDatabase(path));
  return 0;
}

namespace {

// "x,y,z": three finite numbers.
Vec3d ParseVec3(const std::string& text, const std::string& what) {
  double v[3] = {0, 0, 0};
  std::size_t pos = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t end = i < 2 ? text.find(',', pos) : text.size();
    if (end == std::string::npos || !ParseFiniteNumber(text.substr(pos, end - pos), &v[i])) {
      throw std::invalid_argument(what + ": expected three numbers x,y,z [m], got '" + text + "'");
    }
    pos = end + 1;
  }
  return {v[0], v[1], v[2]};
}

std::string Vec3Text(const std::array<double, 3>& v) {
  return FormatNumber(v[0]) + "," + FormatNumber(v[1]) + "," + FormatNumber(v[2]);
}

void CheckProvenance(const std::string& p, const std::string& cmd) {
  if (p.find_first_of("#\r\n") != std::string::npos) {
    throw std::invalid_argument(cmd + ": --provenance: the text may not contain '#' or line breaks");
  }
}

std::string Summary(const AeroDatabase& db) {
  return std::to_string(db.alpha_rad.size()) + " x " + std::to_string(db.beta_rad.size()) + " x " +
         std::to_string(db.mach.size()) + " alpha x beta x Mach nodes, S = " + FormatNumber(db.ref_area_m2) +
         " m^2, L = " + FormatNumber(db.ref_length_m) + " m";
}

}  // namespace

int AeroExpand(const ExpandCliOptions& o) {
  const std::string cmd = "aero expand";
  aero::ExpandConfig cfg;
  if (!o.config.empty()) cfg = aero::ReadExpandConfig(o.config);
  auto text = [](const std::string& cli, const std::optional<std::string>& c, const std::string& def) {
    return !cli.empty() ? cli : c ? *c : def;
  };
  auto number = [](double cli, const std::optional<double>& c, double def) { return !std::isnan(cli) ? cli : c ? *c : def; };
  const std::string sym = text(o.symmetry, cfg.symmetry, "");
  if (sym.empty()) throw std::invalid_argument(cmd + ": give --symmetry octant|revolution (or symmetry in --config)");
  aero::ExpandOptions e;
  e.symmetry = aero::ParseSymmetry(sym);
  e.ref_area_m2 = number(o.ref_area, cfg.ref_area, 0.0);
  e.ref_length_m = number(o.ref_length, cfg.ref_length, 0.0);
  if (!(e.ref_area_m2 > 0.0) || !std::isfinite(e.ref_area_m2)) {
    throw std::invalid_argument(cmd + ": give the reference area, --ref-area S > 0 [m^2] (or ref_area in --config)");
  }
  if (!(e.ref_length_m > 0.0) || !std::isfinite(e.ref_length_m)) {
    throw std::invalid_argument(cmd + ": give the reference length, --ref-length L > 0 [m] (or ref_length in --config)");
  }
  e.tolerance = number(o.tolerance, cfg.tolerance, 1e-6);
  e.alpha_step_deg = number(o.alpha_step, cfg.alpha_step, 5.0);
  e.beta_step_deg = number(o.beta_step, cfg.beta_step, 5.0);
  e.shape = text(o.shape, cfg.shape, "");
  aero::ReferenceValues ref;
  ref.area_m2 = e.ref_area_m2;
  ref.length_m = e.ref_length_m;
  ref.qbar_Pa = number(o.qbar, cfg.qbar, 0.0);
  if (!std::isfinite(ref.qbar_Pa) || ref.qbar_Pa < 0.0) throw std::invalid_argument(cmd + ": --qbar: expected a number > 0 [Pa]");
  const std::string axes = text(o.axes, cfg.axes, "body");
  ref.axes = aero::ParseAxes(axes);
  const std::string mref = !o.moment_ref.empty() ? o.moment_ref : cfg.moment_ref ? Vec3Text(*cfg.moment_ref) : "0,0,0";
  ref.p_MomentRef_file_m = ParseVec3(mref, "--moment-ref");
  const std::string oref = !o.out_ref.empty() ? o.out_ref : cfg.out_ref ? Vec3Text(*cfg.out_ref) : "";

  const aero::CoefficientRows rows = aero::ReadCoefficientCsv(o.csv, ref);
  if (e.shape.empty()) e.shape = std::filesystem::path(o.csv).stem().string();
  std::string prov = text(o.provenance, cfg.provenance, "");
  if (prov.empty()) {
    prov = "dtraj aero expand " + o.csv + ": " + sym + " symmetry (docs/physics.md 10." + (sym == "octant" ? "1" : "2") +
           "), axes " + axes + ", moments from " + mref + (oref.empty() ? "" : " to " + oref) +
           (ref.qbar_Pa > 0.0 ? ", qbar " + FormatNumber(ref.qbar_Pa) + " Pa" : "");
  }
  CheckProvenance(prov, cmd);
  e.provenance = prov;
  AeroDatabase db = e.symmetry == aero::Symmetry::kOctant ? aero::ExpandOctant(rows, e) : aero::ExpandRevolution(rows, e);
  if (!oref.empty()) aero::TransferDatabaseReference(&db, ParseVec3(oref, "--out-ref"));
  WriteAeroDatabaseFile(db, o.out);
  std::cout << "dtraj: wrote " << o.out << " (" << e.shape << ", " << sym << " expansion of " << rows.rows.size()
            << " rows, " << Summary(db) << ")\n";
  return 0;
}

int AeroNewtonian(const NewtonianCliOptions& o) {
  const std::string cmd = "aero newtonian";
  std::vector<std::string> warnings;
  const TriangleMesh mesh = ReadMesh(o.mesh, &warnings);
  for (const std::string& w : warnings) std::cerr << "dtraj: warning: " << o.mesh << ": " << w << "\n";
  const aero::NewtonianBody body = aero::MakeNewtonianBody(mesh, o.mesh);
  aero::NewtonianOptions n;
  n.alpha_step_deg = o.alpha_step;
  n.beta_step_deg = o.beta_step;
  n.mach = o.mach;
  if (o.cp_max != 0.0) n.cp_max = o.cp_max;
  if (o.ref_area < 0.0 || o.ref_length < 0.0) throw std::invalid_argument(cmd + ": --ref-area and --ref-length must be > 0");
  n.ref_area_m2 = o.ref_area;
  n.ref_length_m = o.ref_length;
  if (!o.ref_point.empty()) n.p_Ref_B_m = ParseVec3(o.ref_point, "--ref-point");
  n.damping = !o.no_damping;
  n.shape = o.shape.empty() ? mesh.name : o.shape;
  std::string prov = o.provenance;
  if (prov.empty()) {
    // appends only: GCC 12 at -O3 gives a false -Wrestrict on "..." + string&&
    prov = "dtraj aero newtonian ";
    prov += o.mesh;
    prov += " --alpha-step ";
    prov += FormatNumber(o.alpha_step);
    prov += " --beta-step ";
    prov += FormatNumber(o.beta_step);
    prov += " --mach ";
    for (std::size_t i = 0; i < o.mach.size(); ++i) {
      if (i > 0) prov += ',';
      prov += FormatNumber(o.mach[i]);
    }
    auto opt = [&](bool given, const char* flag, const std::string& value) {
      if (!given) return;
      prov += flag;
      prov += value;
    };
    opt(o.cp_max != 0.0, " --cp-max ", FormatNumber(o.cp_max));
    opt(o.ref_area > 0.0, " --ref-area ", FormatNumber(o.ref_area));
    opt(o.ref_length > 0.0, " --ref-length ", FormatNumber(o.ref_length));
    opt(!o.ref_point.empty(), " --ref-point ", o.ref_point);
    opt(o.no_damping, " --no-damping", "");
    prov += ": modified Newtonian theory (docs/physics.md 10.3), no shielding, ";
    prov += std::to_string(body.panels.size());
    prov += " panels";
  }
  CheckProvenance(prov, cmd);
  n.provenance = prov;
  const AeroDatabase db = aero::MakeNewtonianDatabase(body, n);
  WriteAeroDatabaseFile(db, o.out);
  std::cout << "dtraj: wrote " << o.out << " (" << db.shape << ", approximate: modified Newtonian, " << Summary(db)
            << ")\n";
  return 0;
}

int AeroCheck(const CheckCliOptions& o) {
  const AeroDatabase db = ReadAeroDatabase(o.file);
  aero::CheckOptions c;
  if (!o.symmetry.empty() && o.symmetry != "none") c.symmetry = aero::ParseSymmetry(o.symmetry);
  if (!(o.tolerance >= 0.0) || !std::isfinite(o.tolerance)) {
    throw std::invalid_argument("aero check: --tolerance: expected a number >= 0, got " + FormatNumber(o.tolerance));
  }
  c.tolerance = o.tolerance;
  const std::vector<aero::CheckResult> r = aero::CheckDatabase(db, c);
  std::cout << aero::FormatCheckReport(o.file, r);
  return aero::AnyFailed(r) ? 1 : 0;
}

int AeroEstimate(const EstimateCliOptions& o) {
  const std::string cmd = "aero estimate";
  auto vec = [&](const std::string& text, const std::string& flag, const Vec3d& def) {
    return text.empty() ? def : ParseVec3(text, cmd + ": " + flag);
  };
  aero::EstimateOptions e;
  e.mass_kg = o.mass;
  const Vec3d I = vec(o.inertia, "--inertia", {0, 0, 0});
  const Vec3d P = vec(o.products, "--products", {0, 0, 0});
  // the case file's convention: products are the integrals, which enter negated
  e.I_B = {{I.x, -P.x, -P.y, -P.x, I.y, -P.z, -P.y, -P.z, I.z}};
  if (o.ref_area < 0.0 || o.ref_length < 0.0) throw std::invalid_argument(cmd + ": --ref-area and --ref-length must be > 0");
  e.ref_area_m2 = o.ref_area;
  e.ref_length_m = o.ref_length;
  e.cm_offset_B_m = vec(o.cm_offset, "--cm-offset", {0, 0, 0});
  e.g_W_mps2 = vec(o.gravity, "--gravity", {0, 0, -9.80665});
  e.wind_W_mps = vec(o.wind, "--wind", {0, 0, 0});
  if (!std::isfinite(o.min_qbar) || o.min_qbar < 0.0) throw std::invalid_argument(cmd + ": --min-qbar: expected a number >= 0 [Pa]");
  e.min_qbar_Pa = o.min_qbar;
  if (!std::isfinite(o.axisymmetry_tolerance) || !(o.axisymmetry_tolerance >= 0.0)) {
    throw std::invalid_argument(cmd + ": --axisymmetry-tolerance: expected a number >= 0");
  }
  e.axisymmetry_tolerance = o.axisymmetry_tolerance;
  if (!std::isfinite(o.v_min) || !(o.v_min >= 0.0)) {
    throw std::invalid_argument(cmd + ": --v-min: expected a number >= 0 [m/s], got " + std::to_string(o.v_min));
  }
  e.v_min_damping_mps = o.v_min;

  const AeroDatabase db = ReadAeroDatabase(o.db);
  const aero::HistorySamples h = aero::ReadHistoryCsv(o.history);
  const aero::EstimateResult r = aero::EstimateCoefficients(h, db, e);
  std::cout << aero::FormatEstimateReport(h, db, r, o.every);
  if (!o.out.empty()) {
    WriteFileAtomically(o.out, [&](std::ostream& os) { aero::WriteEstimateCsv(os, r); });
    std::cout << "dtraj: wrote " << o.out << " (" << r.rows.size() << " rows)\n";
  }
  return 0;
}

}  // namespace dtraj::cli
