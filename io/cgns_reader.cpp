// The CGNS reader's walk of a file (docs/field_formats.md §3): the first
// base, its reference state, gas model and time values, and each zone's
// coordinates (moving grids included), solutions, blanking and boundary
// patches. Unstructured element sections are io/cgns_unstructured.cpp's,
// units and dimensional conversion io/cgns_gas.cpp's.
#include "io/cgns_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <sstream>

#include "io/cgns_file.hpp"
#include "io/hdf5_util.hpp"

namespace dtraj {

namespace {

using cgns::File;
using cgns::NodeClass;

std::string Name(const char* s) { return Printable(std::string(s, strnlen(s, 33))); }

// A numeric DataArray_t of the current node, as doubles, and its own class.
struct Array {
  std::string name;
  std::vector<cgsize_t> dims;
  std::size_t count = 0;  // values the array holds (read only when at most the reader's max_count)
  std::vector<double> values;
  std::string text;  // Character arrays
  bool character = false;
};

// Every DataArray_t of the node cg_goto went to last. `go_child(A)` must
// cg_goto the A-th array (its DataClass, units, DataConversion); `cls` is
// the node's class. Numeric arrays are dimensionalised when `dimensionalise`.
// Arrays of more than `max_count` values keep no values (a damaged count
// allocates nothing; callers that need them see count != values.size()).
template <class GoChild>
std::vector<Array> ReadArraysHere(const File& f, const std::string& where, const NodeClass& cls, GoChild go_child,
                                  bool dimensionalise, std::vector<bool>* nondimensional = nullptr,
                                  std::size_t max_count = std::size_t{1} << 31) {
  int n = 0;
  f.Check(cg_narrays(&n), where, "the number of DataArray_t nodes");
  std::vector<Array> out;
  for (int A = 1; A <= n; ++A) {
    char name[33] = {};
    CGNS_ENUMT(DataType_t) type{};
    int ndim = 0;
    cgsize_t dims[12] = {};
    f.Check(cg_array_info(A, name, &type, &ndim, dims), where, "DataArray_t " + std::to_string(A));
    Array a;
    a.name = Name(name);
    if (ndim < 1 || ndim > 12) f.Fail(where, a.name + ": " + std::to_string(ndim) + " dimensions");
    std::size_t count = 1;
    for (int d = 0; d < ndim; ++d) {
      if (dims[d] < 0) f.Fail(where, a.name + ": a negative dimension");
      count *= static_cast<std::size_t>(dims[d]);
      a.dims.push_back(dims[d]);
    }
    a.count = count;
    if (count > max_count) {
      a.character = type == CGNS_ENUMV(Character);
      out.push_back(std::move(a));
      continue;
    }
    if (count > (std::size_t{1} << 31)) f.Fail(where, a.name + ": " + std::to_string(count) + " values (too many)");
    if (type == CGNS_ENUMV(Character)) {
      a.character = true;
      a.text.assign(count, '\0');
      if (count) f.Check(cg_array_read(A, a.text.data()), where, a.name);
      out.push_back(std::move(a));
      continue;
    }
    a.values.assign(count, 0.0);
    if (count) f.Check(cg_array_read_as(A, CGNS_ENUMV(RealDouble), a.values.data()), where, a.name);
    out.push_back(std::move(a));
  }
  // (after the reads: going to an array moves the library's current node)
  if (nondimensional) nondimensional->assign(out.size(), false);
  for (std::size_t k = 0; dimensionalise && k < out.size(); ++k) {
    if (out[k].character || out[k].count > max_count) continue;
    const std::string sub = where + "/" + out[k].name;
    go_child(static_cast<int>(k) + 1);
    const NodeClass c = cgns::ClassHere(f, cls, sub, true);
    bool nd = false;
    cgns::Dimensionalise(f, sub, out[k].name, c, &out[k].values, &nd);
    if (nondimensional) (*nondimensional)[k] = nd;
  }
  return out;
}

const Array* Find(const std::vector<Array>& v, const std::string& name) {
  for (const Array& a : v)
    if (a.name == name) return &a;
  return nullptr;
}

// A Character array of fixed-width names (32 per entry) as trimmed strings.
std::vector<std::string> Names32(const Array& a) {
  std::vector<std::string> out;
  const std::size_t width = a.dims.empty() ? 32 : static_cast<std::size_t>(a.dims[0]);
  for (std::size_t o = 0; width > 0 && o + width <= a.text.size(); o += width) {
    std::string s = a.text.substr(o, width);
    s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
    while (!s.empty() && s.back() == ' ') s.pop_back();
    out.push_back(s);
  }
  return out;
}

// --- the base ---------------------------------------------------------------

struct Base {
  int B = 1;
  std::string where;
  NodeClass cls;
  // the file's ReferenceState: values (dimensional when ref_dimensional) by SIDS name
  std::map<std::string, double> ref;
  bool ref_dimensional = false;
  std::vector<double> times;
  int nsteps = 0;
};

void ReadGasModel(const File& f, Base* b, const CgnsOptions& opt, CgnsField* out) {
  out->gamma = opt.reference.gamma, out->R_JpkgK = opt.reference.R_JpkgK;
  if (cg_goto(f.fn(), b->B, "FlowEquationSet_t", 1, "end") != CG_OK) return;
  // the FlowEquationSet may state the class and units of its models
  const NodeClass set_cls = cgns::ClassHere(f, b->cls, b->where + "/FlowEquationSet");
  if (cg_goto(f.fn(), b->B, "FlowEquationSet_t", 1, "GasModel_t", 1, "end") != CG_OK) return;
  const std::string where = b->where + "/FlowEquationSet/GasModel";
  const NodeClass cls = cgns::ClassHere(f, set_cls, where);
  std::vector<bool> nd;
  // only scalars are read (SpecificHeatRatio, IdealGasConstant)
  const std::vector<Array> arrays = ReadArraysHere(
      f, where, cls, [&](int A) { cg_goto(f.fn(), b->B, "FlowEquationSet_t", 1, "GasModel_t", 1, "DataArray_t", A, "end"); },
      true, &nd, 1);
  for (std::size_t k = 0; k < arrays.size(); ++k) {
    const Array& a = arrays[k];
    if (a.values.size() != 1) continue;
    const double v = a.values[0];
    if (a.name == "SpecificHeatRatio") {
      if (!(v > 1 && v < 10)) f.Fail(where, "SpecificHeatRatio = " + std::to_string(v) + ", expected a ratio > 1");
      out->gamma = v;
    } else if (a.name == "IdealGasConstant") {
      if (nd[k]) {
        out->warnings.push_back(f.path() + ": " + where + ": IdealGasConstant is nondimensional; R = " +
                                std::to_string(out->R_JpkgK) + " J/(kg K) of the case is used");
        continue;
      }
      if (!(v > 0 && std::isfinite(v))) f.Fail(where, "IdealGasConstant must be positive");
      out->R_JpkgK = v;
    }
  }
}

void ReadReferenceState(const File& f, Base* b) {
  if (cg_goto(f.fn(), b->B, "ReferenceState_t", 1, "end") != CG_OK) return;
  const std::string where = b->where + "/ReferenceState";
  const NodeClass cls = cgns::ClassHere(f, b->cls, where);
  std::vector<bool> nd;
  const std::vector<Array> arrays = ReadArraysHere(
      f, where, cls, [&](int A) { cg_goto(f.fn(), b->B, "ReferenceState_t", 1, "DataArray_t", A, "end"); }, true, &nd, 1);
  bool any_dim = false, any_nd = false;
  for (std::size_t k = 0; k < arrays.size(); ++k) {
    const Array& a = arrays[k];
    if (a.character || a.values.size() != 1 || !cgns::SidsDims().count(a.name)) continue;
    if (!std::isfinite(a.values[0])) f.Fail(where, a.name + " is not finite");
    b->ref[a.name] = a.values[0];
    const cgns::Dims d = cgns::SidsDims().at(a.name);
    // Mach, SpecificHeatRatio: dimensionless, whatever class they state
    if (d.mass == 0 && d.length == 0 && d.time == 0 && d.temperature == 0) continue;
    (nd[k] ? any_nd : any_dim) = true;
  }
  if (any_dim && any_nd)
    f.Fail(where, "the reference values mix dimensional and nondimensional data (DataClass); dtraj needs one or the other");
  b->ref_dimensional = any_dim;
}

void ReadTimes(const File& f, Base* b) {
  char name[33] = {};
  int nsteps = 0;
  const int ier = cg_biter_read(f.fn(), b->B, name, &nsteps);
  if (ier == CG_NODE_NOT_FOUND) return;
  f.Check(ier, b->where, "BaseIterativeData");
  b->nsteps = nsteps;
  const std::string where = b->where + "/" + Name(name);
  f.Check(cg_goto(f.fn(), b->B, "BaseIterativeData_t", 1, "end"), where, "BaseIterativeData");
  const std::vector<Array> arrays = ReadArraysHere(f, where, b->cls, [](int) {}, false);
  if (const Array* t = Find(arrays, "TimeValues")) {
    if (t->values.size() != static_cast<std::size_t>(nsteps))
      f.Fail(where, "TimeValues holds " + std::to_string(t->values.size()) + " values for NumberOfSteps " +
                        std::to_string(nsteps));
    b->times = t->values;
  }
}

// --- zones ------------------------------------------------------------------

struct ZoneCtx {
  int Z = 0;
  std::string where;
  NodeClass cls;
  int index_dim = 3;
  std::array<int, 3> n{1, 1, 1};  // structured: vertices per direction; unstructured: n[0] = vertices
};

std::size_t NumNodes(const ZoneCtx& z) {
  return static_cast<std::size_t>(z.n[0]) * static_cast<std::size_t>(z.n[1]) * static_cast<std::size_t>(z.n[2]);
}

// The rind planes of the current node (zeros when it has none).
std::array<int, 6> RindHere(const File& f, const ZoneCtx& z, const std::string& where) {
  std::array<int, 6> r{0, 0, 0, 0, 0, 0};
  int buf[6] = {0, 0, 0, 0, 0, 0};
  const int ier = cg_rind_read(buf);
  if (ier == CG_NODE_NOT_FOUND) return r;
  f.Check(ier, where, "Rind");
  for (int d = 0; d < 2 * z.index_dim; ++d) {
    if (buf[d] < 0 || buf[d] > 1000) f.Fail(where, "Rind: " + std::to_string(buf[d]) + " planes");
    r[static_cast<std::size_t>(d)] = buf[d];
  }
  return r;
}

// The core values (rind planes dropped) of an array stored with rind `r`.
std::vector<double> DropRind(const File& f, const std::string& where, const ZoneCtx& z, const std::array<int, 6>& r,
                             const Array& a) {
  std::size_t s[3] = {1, 1, 1};
  std::size_t total = 1;
  for (int d = 0; d < z.index_dim; ++d) {
    s[d] = static_cast<std::size_t>(z.n[static_cast<std::size_t>(d)] + r[2 * static_cast<std::size_t>(d)] + r[2 * static_cast<std::size_t>(d) + 1]);
    total *= s[d];
  }
  if (a.values.size() != total)
    f.Fail(where, a.name + " holds " + std::to_string(a.values.size()) + " values, expected " + std::to_string(total) +
                      " (the zone's vertices" + std::string(total == NumNodes(z) ? "" : " with rind planes") + ")");
  if (total == NumNodes(z)) return a.values;
  std::vector<double> out;
  out.reserve(NumNodes(z));
  for (int k = 0; k < z.n[2]; ++k)
    for (int j = 0; j < z.n[1]; ++j)
      for (int i = 0; i < z.n[0]; ++i)
        out.push_back(a.values[static_cast<std::size_t>(i + r[0]) +
                               s[0] * (static_cast<std::size_t>(j + r[2]) + s[1] * static_cast<std::size_t>(k + r[4]))]);
  return out;
}

// The node positions of GridCoordinates_t node G, in m where the file states
// units (as stored otherwise).
std::vector<Vec3d> ReadCoordinates(const File& f, int B, const ZoneCtx& z, int G, int phys_dim) {
  char gname[33] = {};
  f.Check(cg_grid_read(f.fn(), B, z.Z, G, gname), z.where, "GridCoordinates_t " + std::to_string(G));
  const std::string where = z.where + "/" + Name(gname);
  f.Check(cg_goto(f.fn(), B, "Zone_t", z.Z, "GridCoordinates_t", G, "end"), where, "the grid coordinates");
  const NodeClass cls = cgns::ClassHere(f, z.cls, where);
  const std::array<int, 6> rind = RindHere(f, z, where);
  f.Check(cg_goto(f.fn(), B, "Zone_t", z.Z, "GridCoordinates_t", G, "end"), where, "the grid coordinates");
  std::vector<bool> nd;
  const std::vector<Array> arrays = ReadArraysHere(
      f, where, cls, [&](int A) { cg_goto(f.fn(), B, "Zone_t", z.Z, "GridCoordinates_t", G, "DataArray_t", A, "end"); },
      true, &nd);
  for (const Array& a : arrays)
    if (a.name == "CoordinateR" || a.name == "CoordinateTheta" || a.name == "CoordinateXi")
      f.Fail(where, a.name + ": only Cartesian coordinates (CoordinateX, CoordinateY, CoordinateZ) are read");
  const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
  std::vector<Vec3d> p(NumNodes(z), Vec3d{0, 0, 0});
  for (int c = 0; c < phys_dim; ++c) {
    const Array* a = Find(arrays, names[c]);
    if (!a) f.Fail(where, std::string("no ") + names[c] + " (the zone's node positions)");
    const std::vector<double> v = DropRind(f, where, z, rind, *a);
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i])) f.Fail(where, std::string(names[c]) + " at node " + std::to_string(i + 1) + " is not finite");
      (c == 0 ? p[i].x : c == 1 ? p[i].y : p[i].z) = v[i];
    }
  }
  return p;
}

// One FlowSolution_t node's fields by name (core values), each with its class.
struct Solution {
  int S = 0;
  std::string name;
  CGNS_ENUMT(GridLocation_t) location{};
  std::map<std::string, std::vector<double>> fields;  // SI, or nondimensional where nd[name]
  std::map<std::string, bool> nd;
  std::vector<std::int32_t> iblank;
};

// The solution fields the gas state is made of (Mach, VelocityMagnitude,
// turbulence and such are not read: their classes do not matter).
bool GasField(const std::string& name) {
  static const std::set<std::string> names = {"Density",   "VelocityX",   "VelocityY",    "VelocityZ",
                                              "MomentumX", "MomentumY",   "MomentumZ",    "Pressure",
                                              "Temperature", "SpeedOfSound", "EnergyStagnationDensity"};
  return names.count(name) > 0;
}

bool HasGas(const Solution& s) {
  return s.fields.count("Density") || s.fields.count("Pressure") || s.fields.count("MomentumX") ||
         s.fields.count("VelocityX");
}

Solution ReadSolution(const File& f, int B, const ZoneCtx& z, int S) {
  Solution s;
  s.S = S;
  char name[33] = {};
  f.Check(cg_sol_info(f.fn(), B, z.Z, S, name, &s.location), z.where, "FlowSolution_t " + std::to_string(S));
  s.name = Name(name);
  const std::string where = z.where + "/" + s.name;
  if (s.location != CGNS_ENUMV(Vertex)) return s;  // the caller says what it does with other locations
  CGNS_ENUMT(PointSetType_t) ptset{};
  cgsize_t npnts = 0;
  if (cg_sol_ptset_info(f.fn(), B, z.Z, S, &ptset, &npnts) == CG_OK && ptset != CGNS_ENUMV(PointSetTypeNull))
    f.Fail(where, "a solution on a point set (PointRange/PointList) covers part of the zone; dtraj needs every vertex");
  f.Check(cg_goto(f.fn(), B, "Zone_t", z.Z, "FlowSolution_t", S, "end"), where, "the solution");
  const NodeClass cls = cgns::ClassHere(f, z.cls, where);
  int nfields = 0;
  f.Check(cg_nfields(f.fn(), B, z.Z, S, &nfields), where, "its fields");
  cgsize_t lo[3] = {1, 1, 1}, hi[3] = {z.n[0], z.n[1], z.n[2]};
  for (int F = 1; F <= nfields; ++F) {
    CGNS_ENUMT(DataType_t) type{};
    char fname[33] = {};
    f.Check(cg_field_info(f.fn(), B, z.Z, S, F, &type, fname), where, "field " + std::to_string(F));
    const std::string field = Name(fname);
    const std::string fw = where + "/" + field;
    const bool iblank = field == "Iblank" || field == "IBlank";
    if (!iblank && !GasField(field)) continue;
    std::vector<double> v(NumNodes(z));
    f.Check(cg_field_read(f.fn(), B, z.Z, S, fname, CGNS_ENUMV(RealDouble), lo, hi, v.data()), fw,
            "the field's values at the zone's vertices");
    if (iblank) {
      s.iblank.resize(v.size());
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (!(std::abs(v[i]) < 2e9) || v[i] != std::floor(v[i]))
          f.Fail(fw, "node " + std::to_string(i + 1) + ": an iblank must be an integer");
        s.iblank[i] = static_cast<std::int32_t>(v[i]);
      }
      continue;
    }
    f.Check(cg_goto(f.fn(), B, "Zone_t", z.Z, "FlowSolution_t", S, "DataArray_t", F, "end"), fw, "the field");
    const NodeClass c = cgns::ClassHere(f, cls, fw, true);
    bool nd = false;
    cgns::Dimensionalise(f, fw, field, c, &v, &nd);
    s.nd[field] = nd;
    s.fields[field] = std::move(v);
  }
  return s;
}

// Which FlowSolution_t nodes are the snapshots, in time order.
std::vector<int> SnapshotSolutions(const File& f, int B, const ZoneCtx& z, const Base& base,
                                   const std::vector<Solution>& sols, std::vector<std::string>* grid_pointers,
                                   std::vector<std::string>* warnings) {
  std::vector<int> gas;  // vertex solutions with gas fields
  for (const Solution& s : sols)
    if (s.location == CGNS_ENUMV(Vertex) && HasGas(s)) gas.push_back(s.S);
  char zit[33] = {};
  const int ier = cg_ziter_read(f.fn(), B, z.Z, zit);
  if (ier != CG_NODE_NOT_FOUND) f.Check(ier, z.where, "ZoneIterativeData");
  if (ier == CG_OK) {
    const std::string where = z.where + "/" + Name(zit);
    f.Check(cg_goto(f.fn(), B, "Zone_t", z.Z, "ZoneIterativeData_t", 1, "end"), where, "ZoneIterativeData");
    const std::vector<Array> arrays = ReadArraysHere(f, where, z.cls, [](int) {}, false);
    if (const Array* g = Find(arrays, "GridCoordinatesPointers")) *grid_pointers = Names32(*g);
    if (const Array* p = Find(arrays, "FlowSolutionPointers")) {
      std::vector<int> out;
      for (const std::string& n : Names32(*p)) {
        const auto it = std::find_if(sols.begin(), sols.end(), [&](const Solution& s) { return s.name == n; });
        if (it == sols.end()) f.Fail(where, "FlowSolutionPointers names '" + Printable(n) + "', which the zone does not have");
        if (it->location != CGNS_ENUMV(Vertex))
          f.Fail(where + "/" + it->name, std::string("a solution at ") + cg_GridLocationName(it->location) +
                                             "; dtraj reads vertex solutions only (cell-centred data is not averaged to nodes)");
        if (!HasGas(*it)) f.Fail(where + "/" + it->name, "the solution has no gas state (Density, Pressure, ...)");
        out.push_back(it->S);
      }
      if (base.nsteps > 0 && out.size() != static_cast<std::size_t>(base.nsteps))
        f.Fail(where, "FlowSolutionPointers names " + std::to_string(out.size()) + " solutions for NumberOfSteps " +
                          std::to_string(base.nsteps));
      if (grid_pointers->size() && grid_pointers->size() != out.size())
        f.Fail(where, "GridCoordinatesPointers names " + std::to_string(grid_pointers->size()) + " grids for " +
                          std::to_string(out.size()) + " solutions");
      if (!out.empty()) return out;
    }
  }
  if (gas.empty()) {
    for (const Solution& s : sols)
      if (s.location != CGNS_ENUMV(Vertex))
        f.Fail(z.where + "/" + s.name, std::string("a solution at ") + cg_GridLocationName(s.location) +
                                           " and none at Vertex; dtraj reads vertex solutions only (cell-centred data is not "
                                           "averaged to nodes: write the solution at the vertices)");
    f.Fail(z.where, "no FlowSolution_t with a gas state (Density, Pressure, MomentumX or VelocityX at Vertex)");
  }
  for (const Solution& s : sols)
    if (s.location != CGNS_ENUMV(Vertex))
      warnings->push_back(f.path() + ": " + z.where + "/" + s.name + ": a solution at " + cg_GridLocationName(s.location) +
                          " is not read (vertex solutions only)");
  if (gas.size() == 1) {
    if (base.nsteps > 1)
      warnings->push_back(f.path() + ": " + z.where + ": BaseIterativeData has " + std::to_string(base.nsteps) +
                          " steps but the zone one solution and no FlowSolutionPointers: one snapshot");
    return gas;
  }
  if (base.nsteps == static_cast<int>(gas.size())) return gas;
  std::string names;
  for (int S : gas) names += (names.empty() ? "" : ", ") + sols[static_cast<std::size_t>(S - 1)].name;
  f.Fail(z.where, std::to_string(gas.size()) + " vertex solutions (" + names +
                      ") and no ZoneIterativeData FlowSolutionPointers or BaseIterativeData with as many steps saying "
                      "which is which snapshot");
}

// The dimensional gas from one solution's fields (docs/field_formats.md §3.3).
struct Reference {
  bool nondimensional = false;
  double rho_scale = 1, v_scale = 1;  // nondimensional -> SI
};

NodalGas GasOf(const File& f, const std::string& where, const Solution& s, std::size_t n, int phys_dim, double gamma,
               double R, const Reference& ref) {
  auto get = [&](const char* name) -> const std::vector<double>* {
    const auto it = s.fields.find(name);
    return it == s.fields.end() ? nullptr : &it->second;
  };
  const bool nd = ref.nondimensional;
  const double rs = ref.rho_scale, vs = ref.v_scale, ps = rs * vs * vs;
  const auto *rho = get("Density"), *p = get("Pressure"), *T = get("Temperature"), *a = get("SpeedOfSound"),
             *E = get("EnergyStagnationDensity");
  const std::vector<double>* vel[3] = {get("VelocityX"), get("VelocityY"), get("VelocityZ")};
  const std::vector<double>* mom[3] = {get("MomentumX"), get("MomentumY"), get("MomentumZ")};
  if (nd) T = nullptr, a = nullptr;  // derived from p and rho with the gas model
  if (!rho && !(p && T)) f.Fail(where, "no Density (nor Pressure and Temperature to derive it)");
  NodalGas g;
  g.Resize(n);
  for (std::size_t i = 0; i < n; ++i) g.rho_kgpm3[i] = rho ? (*rho)[i] * (nd ? rs : 1) : (*p)[i] / (R * (*T)[i]);
  double* v_out[3] = {g.vx_mps.data(), g.vy_mps.data(), g.vz_mps.data()};
  for (int c = 0; c < 3; ++c) {
    if (vel[c] && mom[c]) f.Fail(where, std::string("both Velocity and Momentum ") + "XYZ"[c] + "; give one");
    if (!vel[c] && !mom[c]) {
      if (c < phys_dim) f.Fail(where, std::string("no Velocity") + "XYZ"[c] + " or Momentum" + "XYZ"[c]);
      continue;  // a 2D solution: no z component
    }
    for (std::size_t i = 0; i < n; ++i)
      v_out[c][i] = vel[c] ? (*vel[c])[i] * (nd ? vs : 1) : (*mom[c])[i] * (nd ? rs * vs : 1) / g.rho_kgpm3[i];
  }
  for (std::size_t i = 0; i < n; ++i) {
    double pi;
    if (p) {
      pi = (*p)[i] * (nd ? ps : 1);
    } else if (E) {
      const double v2 = g.vx_mps[i] * g.vx_mps[i] + g.vy_mps[i] * g.vy_mps[i] + g.vz_mps[i] * g.vz_mps[i];
      pi = (gamma - 1) * ((*E)[i] * (nd ? ps : 1) - 0.5 * g.rho_kgpm3[i] * v2);
    } else if (T) {
      pi = g.rho_kgpm3[i] * R * (*T)[i];
    } else {
      f.Fail(where, "no Pressure, EnergyStagnationDensity or Temperature");
    }
    g.p_Pa[i] = pi;
    g.T_K[i] = T ? (*T)[i] : pi / (g.rho_kgpm3[i] * R);
    g.a_mps[i] = a ? (*a)[i] : std::sqrt(gamma * pi / g.rho_kgpm3[i]);
  }
  return g;
}

// True where the zone's blanking says node i is no field point.
bool Blanked(const CgnsZone& z, std::size_t i) {
  if (z.kind == CgnsZoneKind::kStructured) return !z.block.iblank.empty() && z.block.iblank[i] == 0;
  return !z.node_iblank.empty() && z.node_iblank[i] != 0;
}

// The nodes on the zone's boundary, for the free-stream medians: a
// structured zone's outer faces, an unstructured zone's boundary faces.
std::vector<std::size_t> OuterNodes(const CgnsZone& z, bool planar) {
  std::vector<std::size_t> out;
  if (z.kind == CgnsZoneKind::kStructured) {
    const StructuredBlock& b = z.block;
    for (int k = 0; k < b.nk; ++k)
      for (int j = 0; j < b.nj; ++j)
        for (int i = 0; i < b.ni; ++i)
          if (i == 0 || j == 0 || i == b.ni - 1 || j == b.nj - 1 || (!planar && (k == 0 || k == b.nk - 1)))
            out.push_back(b.Index(i, j, k));
    return out;
  }
  std::vector<bool> on(z.mesh.num_nodes(), false);
  for (std::size_t fc = 0; fc < z.mesh.num_faces(); ++fc)
    if (z.mesh.face_cr[fc] < 0)
      for (std::int64_t o = z.mesh.face_offsets[fc]; o < z.mesh.face_offsets[fc + 1]; ++o)
        on[static_cast<std::size_t>(z.mesh.face_nodes[static_cast<std::size_t>(o)])] = true;
  for (std::size_t i = 0; i < on.size(); ++i)
    if (on[i]) out.push_back(i);
  return out;
}

double MedianOf(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

std::string Fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

// Free-stream check of a nondimensional solution (§3.3): on the zone's outer
// nodes the medians of density, pressure and speed (the dimensional values
// divided by the free stream's) should be about 1.
void CheckFreeStream(const std::string& where, const CgnsZone& z, const NodalGas& g, bool planar, double rho_inf,
                     double p_inf, double speed_inf, std::vector<std::string>* out) {
  std::vector<double> rho, p, speed;
  const std::vector<std::size_t> nodes = OuterNodes(z, planar);
  for (std::size_t i : nodes) {
    if (Blanked(z, i)) continue;
    rho.push_back(g.rho_kgpm3[i] / rho_inf);
    p.push_back(g.p_Pa[i] / p_inf);
    if (std::isfinite(speed_inf) && speed_inf > 0)
      speed.push_back(std::sqrt(g.vx_mps[i] * g.vx_mps[i] + g.vy_mps[i] * g.vy_mps[i] + g.vz_mps[i] * g.vz_mps[i]) / speed_inf);
  }
  auto check = [&](const std::vector<double>& r, double tol, const char* what) {
    const double m = MedianOf(r);
    if (!r.empty() && !(std::abs(m - 1) <= tol))
      out->push_back(where + ": outer-node median " + what + " = " + Fmt(m) + " of the free stream's, expected about 1");
  };
  check(rho, 0.05, "density");
  check(p, 0.05, "pressure");
  check(speed, 0.10, "speed");
}

// Structured ZoneBC patches as node ranges on a face of the block.
void ReadStructuredBcs(const File& f, int B, const ZoneCtx& z, CgnsZone* zone) {
  int nbocos = 0;
  f.Check(cg_nbocos(f.fn(), B, z.Z, &nbocos), z.where, "ZoneBC");
  for (int BC = 1; BC <= nbocos; ++BC) {
    char name[33] = {};
    CGNS_ENUMT(BCType_t) type{};
    CGNS_ENUMT(PointSetType_t) ptset{};
    cgsize_t npnts = 0, normal_size = 0;
    int normal_index[3] = {0, 0, 0}, ndataset = 0;
    CGNS_ENUMT(DataType_t) normal_type{};
    f.Check(cg_boco_info(f.fn(), B, z.Z, BC, name, &type, &ptset, &npnts, normal_index, &normal_size, &normal_type, &ndataset),
            z.where, "BC_t " + std::to_string(BC));
    CgnsBoundary bc;
    bc.name = Name(name);
    bc.type = cg_BCTypeName(type);
    const std::string where = z.where + "/ZoneBC/" + bc.name;
    CGNS_ENUMT(GridLocation_t) loc = CGNS_ENUMV(Vertex);
    f.Check(cg_boco_gridlocation_read(f.fn(), B, z.Z, BC, &loc), where, "GridLocation");
    // a range is two points; a list holds at most a face's nodes (checked before anything of its size is allocated)
    const bool range = ptset == CGNS_ENUMV(PointRange) || ptset == CGNS_ENUMV(ElementRange);
    cgsize_t max_face = 1;
    for (int a = 0; a < z.index_dim; ++a) {
      cgsize_t face = 1;
      for (int d = 0; d < z.index_dim; ++d)
        if (d != a) face *= z.n[static_cast<std::size_t>(d)];
      max_face = std::max(max_face, face);
    }
    if (range ? npnts != 2 : npnts < 1 || npnts > max_face)
      f.Fail(where, std::string(cg_PointSetTypeName(ptset)) + " of " + std::to_string(npnts) + " points; expected " +
                        (range ? std::string("2") : "1 to " + std::to_string(max_face) + " (a face of the block)"));
    std::vector<cgsize_t> pts(static_cast<std::size_t>(npnts) * static_cast<std::size_t>(z.index_dim));
    // (the normals are not used: not read, whatever their stated size)
    f.Check(cg_boco_read(f.fn(), B, z.Z, BC, pts.data(), nullptr), where, "the points");
    std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};
    for (int d = 0; d < z.index_dim; ++d) lo[static_cast<std::size_t>(d)] = 1 << 30, hi[static_cast<std::size_t>(d)] = -1;
    for (std::size_t q = 0; q < static_cast<std::size_t>(npnts); ++q)
      for (int d = 0; d < z.index_dim; ++d) {
        const auto v = static_cast<int>(pts[q * static_cast<std::size_t>(z.index_dim) + static_cast<std::size_t>(d)]) - 1;
        lo[static_cast<std::size_t>(d)] = std::min(lo[static_cast<std::size_t>(d)], v);
        hi[static_cast<std::size_t>(d)] = std::max(hi[static_cast<std::size_t>(d)], v);
      }
    // face-centred ranges count faces: their node ranges reach one further on the face's own axes
    // (a 2D block's faces are its edges: the library allows only EdgeCenter there)
    const bool faces = loc == CGNS_ENUMV(FaceCenter) || loc == CGNS_ENUMV(IFaceCenter) || loc == CGNS_ENUMV(JFaceCenter) ||
                       loc == CGNS_ENUMV(KFaceCenter) || (z.index_dim == 2 && loc == CGNS_ENUMV(EdgeCenter));
    if (!faces && loc != CGNS_ENUMV(Vertex))
      f.Fail(where, std::string("GridLocation ") + cg_GridLocationName(loc) + "; a structured patch must be at Vertex or a FaceCenter");
    int axis = -1;
    if (loc == CGNS_ENUMV(IFaceCenter)) axis = 0;
    if (loc == CGNS_ENUMV(JFaceCenter)) axis = 1;
    if (loc == CGNS_ENUMV(KFaceCenter)) axis = 2;
    for (int d = 0; axis < 0 && d < z.index_dim; ++d) {
      const auto u = static_cast<std::size_t>(d);
      if (lo[u] == hi[u] && (lo[u] == 0 || lo[u] == z.n[u] - 1 || (faces && lo[u] == z.n[u] - 1))) axis = d;
    }
    if (axis < 0 && faces)
      for (int d = 0; d < z.index_dim; ++d) {
        const auto u = static_cast<std::size_t>(d);
        if (lo[u] == hi[u]) axis = d;
      }
    if (axis < 0) f.Fail(where, "the patch lies on no face of the block (no index constant at its first or last plane)");
    std::int64_t count = 1;
    for (int d = 0; d < z.index_dim; ++d) {
      const auto u = static_cast<std::size_t>(d);
      if (d != axis && faces) hi[u] += 1;
      if (lo[u] < 0 || hi[u] > z.n[u] - 1 || lo[u] > hi[u])
        f.Fail(where, "the patch's range leaves the block (index " + std::to_string(d + 1) + ": " + std::to_string(lo[u] + 1) +
                          ".." + std::to_string(hi[u] + 1) + " of 1.." + std::to_string(z.n[u]) + ")");
      if (d != axis) count *= hi[u] - lo[u];
    }
    const auto ua = static_cast<std::size_t>(axis);
    if (lo[ua] != hi[ua] || (lo[ua] != 0 && lo[ua] != z.n[ua] - 1))
      f.Fail(where, "the patch is not on a face of the block (index " + std::to_string(axis + 1) + " at " +
                        std::to_string(lo[ua] + 1) + ", the faces are at 1 and " + std::to_string(z.n[ua]) + ")");
    if (!range) {
      // every point of the rectangle once (a count alone lets a repeated point stand in for a missing one)
      std::int64_t nodes = 1;
      std::array<std::int64_t, 3> stride{0, 0, 0};
      for (int d = 0; d < z.index_dim; ++d)
        if (d != axis) {
          stride[static_cast<std::size_t>(d)] = nodes;
          nodes *= hi[static_cast<std::size_t>(d)] - lo[static_cast<std::size_t>(d)] + (faces ? 0 : 1);
        }
      std::vector<bool> seen(nodes == npnts ? static_cast<std::size_t>(nodes) : 0, false);
      bool whole = nodes == npnts;
      for (std::size_t q = 0; whole && q < static_cast<std::size_t>(npnts); ++q) {
        std::int64_t at = 0;
        for (int d = 0; d < z.index_dim; ++d) {
          const auto u = static_cast<std::size_t>(d);
          at += (pts[q * static_cast<std::size_t>(z.index_dim) + u] - 1 - lo[u]) * stride[u];
        }
        whole = !seen[static_cast<std::size_t>(at)];
        seen[static_cast<std::size_t>(at)] = true;
      }
      if (!whole) f.Fail(where, "the PointList is not a whole rectangle of the face; give a PointRange");
    }
    bc.lo = lo, bc.hi = hi;
    bc.num_faces = count;
    if (cg_goto(f.fn(), B, "Zone_t", z.Z, "ZoneBC_t", 1, "BC_t", BC, "end") == CG_OK) {
      char fam[33] = {};
      if (cg_famname_read(fam) == CG_OK) bc.family = Name(fam);
    }
    zone->boundaries.push_back(std::move(bc));
  }
}

// Overset holes (OversetHoles_t at Vertex) as iblank 0.
void ReadHoles(const File& f, int B, const ZoneCtx& z, std::vector<std::int32_t>* iblank) {
  int nholes = 0;
  f.Check(cg_nholes(f.fn(), B, z.Z, &nholes), z.where, "OversetHoles");
  for (int I = 1; I <= nholes; ++I) {
    char name[33] = {};
    CGNS_ENUMT(GridLocation_t) loc{};
    CGNS_ENUMT(PointSetType_t) ptset{};
    int nptsets = 0;
    cgsize_t npnts = 0;
    f.Check(cg_hole_info(f.fn(), B, z.Z, I, name, &loc, &ptset, &nptsets, &npnts), z.where, "OversetHoles " + std::to_string(I));
    const std::string where = z.where + "/" + Name(name);
    if (loc != CGNS_ENUMV(Vertex))
      f.Fail(where, std::string("OversetHoles at ") + cg_GridLocationName(loc) + "; dtraj reads holes at Vertex");
    // at most one point per node of the zone, one range per node (before anything of that size is allocated)
    const bool range = ptset == CGNS_ENUMV(PointRange);
    if (!range && ptset != CGNS_ENUMV(PointList)) f.Fail(where, "OversetHoles must be given by PointRange or PointList");
    if (range ? nptsets < 1 || static_cast<std::size_t>(nptsets) > NumNodes(z)
              : npnts < 0 || static_cast<std::size_t>(npnts) > NumNodes(z))
      f.Fail(where, std::to_string(range ? nptsets : npnts) + (range ? " point ranges" : " points") + " in a zone of " +
                        std::to_string(NumNodes(z)) + " nodes");
    const std::size_t per = range ? 2 * static_cast<std::size_t>(nptsets) : static_cast<std::size_t>(npnts);
    std::vector<cgsize_t> pts(per * static_cast<std::size_t>(z.index_dim) + 1);
    f.Check(cg_hole_read(f.fn(), B, z.Z, I, pts.data()), where, "the points");
    if (iblank->empty()) iblank->assign(NumNodes(z), 1);
    auto blank = [&](const cgsize_t* q) {
      std::size_t idx = 0, stride = 1;
      for (int d = 0; d < z.index_dim; ++d) {
        const auto u = static_cast<std::size_t>(d);
        if (q[d] < 1 || q[d] > z.n[u]) f.Fail(where, "a hole point outside the zone");
        idx += static_cast<std::size_t>(q[d] - 1) * stride;
        stride *= static_cast<std::size_t>(z.n[u]);
      }
      (*iblank)[idx] = 0;
    };
    const auto D = static_cast<std::size_t>(z.index_dim);
    if (ptset == CGNS_ENUMV(PointRange)) {
      for (int r = 0; r < nptsets; ++r) {
        const cgsize_t* a = &pts[2 * D * static_cast<std::size_t>(r)];
        // a range may run either way
        cgsize_t lo[3] = {1, 1, 1}, hi[3] = {1, 1, 1};
        for (std::size_t d = 0; d < D; ++d) lo[d] = std::min(a[d], a[D + d]), hi[d] = std::max(a[d], a[D + d]);
        cgsize_t q[3] = {1, 1, 1};
        const cgsize_t klo = D > 2 ? lo[2] : 1, khi = D > 2 ? hi[2] : 1, jlo = D > 1 ? lo[1] : 1, jhi = D > 1 ? hi[1] : 1;
        for (q[2] = klo; q[2] <= khi; ++q[2])
          for (q[1] = jlo; q[1] <= jhi; ++q[1])
            for (q[0] = lo[0]; q[0] <= hi[0]; ++q[0]) blank(q);
      }
    } else {
      for (std::size_t q = 0; q < static_cast<std::size_t>(npnts); ++q) blank(&pts[q * D]);
    }
  }
}

}  // namespace

namespace {

CgnsField Read(const std::string& path, const CgnsOptions& opt) {
  File f(path);
  CgnsField out;
  out.path = path;
  out.storage = cgns::SniffStorage(path) == cgns::Storage::kHdf5 ? "HDF5" : "ADF";
  f.Check(cg_version(f.fn(), &out.version), "", "CGNSLibraryVersion");
  f.Check(cg_nbases(f.fn(), &out.num_bases), "", "the bases");
  if (out.num_bases < 1) f.Fail("", "no CGNSBase_t (the file holds no grid)");
  Base base;
  char bname[33] = {};
  f.Check(cg_base_read(f.fn(), 1, bname, &out.cell_dim, &out.phys_dim), "", "the first base");
  out.base = Name(bname);
  base.where = "base '" + out.base + "'";
  if (out.num_bases > 1) {
    std::string others;
    for (int B = 2; B <= out.num_bases; ++B) {
      char other[33] = {};
      int cd = 0, pd = 0;
      f.Check(cg_base_read(f.fn(), B, other, &cd, &pd), "", "base " + std::to_string(B));
      others += (B > 2 ? ", '" : "'") + Name(other) + "'";
    }
    out.warnings.push_back(path + ": " + std::to_string(out.num_bases) + " bases; only the first ('" + out.base +
                           "') is read, not " + others);
  }
  if (out.cell_dim < 2 || out.cell_dim > 3 || out.phys_dim < 2 || out.phys_dim > 3 || out.cell_dim > out.phys_dim)
    f.Fail(base.where, "CellDimension " + std::to_string(out.cell_dim) + ", PhysicalDimension " + std::to_string(out.phys_dim) +
                           "; a flow field is 3D (3, 3) or 2D (2, 2)");
  if (out.cell_dim == 2 && out.phys_dim == 3)
    f.Fail(base.where, "CellDimension 2 in PhysicalDimension 3 is a surface, not a flow field");
  f.Check(cg_goto(f.fn(), 1, "end"), base.where, "the base");
  base.cls = cgns::ClassHere(f, NodeClass{}, base.where);
  ReadGasModel(f, &base, opt, &out);
  ReadReferenceState(f, &base);
  ReadTimes(f, &base);
  const bool planar = out.cell_dim == 2;

  int nzones = 0;
  f.Check(cg_nzones(f.fn(), 1, &nzones), base.where, "the zones");
  if (nzones < 1) f.Fail(base.where, "no Zone_t");
  std::vector<std::vector<Solution>> zone_sols;
  std::vector<std::vector<int>> zone_snaps;
  std::set<std::string> variables;
  for (int Z = 1; Z <= nzones; ++Z) {
    CgnsZone zone;
    ZoneCtx z;
    z.Z = Z;
    char zname[33] = {};
    cgsize_t size[9] = {};
    f.Check(cg_zone_read(f.fn(), 1, Z, zname, size), base.where, "zone " + std::to_string(Z));
    zone.name = Name(zname);
    z.where = cgns::ZoneWhere(out.base, zone.name);
    CGNS_ENUMT(ZoneType_t) ztype{};
    f.Check(cg_zone_type(f.fn(), 1, Z, &ztype), z.where, "ZoneType");
    f.Check(cg_goto(f.fn(), 1, "Zone_t", Z, "end"), z.where, "the zone");
    z.cls = cgns::ClassHere(f, base.cls, z.where);
    if (ztype == CGNS_ENUMV(Structured)) {
      zone.kind = CgnsZoneKind::kStructured;
      z.index_dim = out.cell_dim;
      for (int d = 0; d < z.index_dim; ++d) {
        if (size[d] < 2 || size[d] > (1 << 24))
          f.Fail(z.where, "VertexSize " + std::to_string(size[d]) + " in index " + std::to_string(d + 1) + " (at least 2)");
        z.n[static_cast<std::size_t>(d)] = static_cast<int>(size[d]);
      }
      if (static_cast<double>(z.n[0]) * z.n[1] * z.n[2] > 2e9) f.Fail(z.where, "too many vertices");
      zone.num_cells = static_cast<std::int64_t>(z.n[0] - 1) * (z.n[1] - 1) * std::max(z.n[2] - 1, 1);
    } else if (ztype == CGNS_ENUMV(Unstructured)) {
      zone.kind = CgnsZoneKind::kUnstructured;
      if (out.cell_dim != 3) f.Fail(z.where, "a 2D unstructured zone; dtraj reads 3D unstructured zones");
      z.index_dim = 1;
      if (size[0] < 4 || size[0] > (cgsize_t{1} << 30)) f.Fail(z.where, "VertexSize " + std::to_string(size[0]));
      z.n[0] = static_cast<int>(size[0]);
    } else {
      f.Fail(z.where, "ZoneType is neither Structured nor Unstructured");
    }
    zone.num_nodes = NumNodes(z);

    int ngrids = 0;
    f.Check(cg_ngrids(f.fn(), 1, Z, &ngrids), z.where, "GridCoordinates");
    if (ngrids < 1) f.Fail(z.where, "no GridCoordinates (the zone's node positions)");
    std::vector<Vec3d> p = ReadCoordinates(f, 1, z, 1, out.phys_dim);

    std::vector<Solution> sols;
    int nsols = 0;
    f.Check(cg_nsols(f.fn(), 1, Z, &nsols), z.where, "the solutions");
    if (nsols < 1) f.Fail(z.where, "no FlowSolution_t (the gas state)");
    for (int S = 1; S <= nsols; ++S) sols.push_back(ReadSolution(f, 1, z, S));
    std::vector<std::string> grid_pointers;
    const std::vector<int> snaps = SnapshotSolutions(f, 1, z, base, sols, &grid_pointers, &out.warnings);
    if (!zone_snaps.empty() && snaps.size() != zone_snaps.front().size())
      f.Fail(z.where, std::to_string(snaps.size()) + " snapshots, zone '" + out.zones.front().name + "' " +
                          std::to_string(zone_snaps.front().size()));
    // node positions per snapshot (GridCoordinatesPointers)
    if (!grid_pointers.empty() && grid_pointers.size() != snaps.size())
      f.Fail(z.where, "GridCoordinatesPointers names " + std::to_string(grid_pointers.size()) + " grids for " +
                          std::to_string(snaps.size()) + " snapshot" + (snaps.size() == 1 ? "" : "s"));
    if (!grid_pointers.empty()) {
      std::vector<std::vector<Vec3d>> ps;
      bool moves = false;
      for (const std::string& gname : grid_pointers) {
        int G = 0;
        for (int g = 1; g <= ngrids && G == 0; ++g) {
          char n[33] = {};
          f.Check(cg_grid_read(f.fn(), 1, Z, g, n), z.where, "GridCoordinates_t " + std::to_string(g));
          if (Name(n) == gname) G = g;
        }
        if (G == 0) f.Fail(z.where, "GridCoordinatesPointers names '" + Printable(gname) + "', which the zone does not have");
        ps.push_back(ReadCoordinates(f, 1, z, G, out.phys_dim));
        moves = moves || !std::equal(ps.back().begin(), ps.back().end(), ps.front().begin(), ps.front().end(),
                                     [](const Vec3d& a, const Vec3d& b) { return a.x == b.x && a.y == b.y && a.z == b.z; });
      }
      p = ps.front();
      if (moves) zone.p_snapshots = std::move(ps);
    }
    // blanking: an Iblank field of the first snapshot's solution (or any vertex solution), and OversetHoles
    std::vector<std::int32_t> iblank;
    for (int S : snaps)
      if (!sols[static_cast<std::size_t>(S - 1)].iblank.empty()) {
        if (!iblank.empty() && iblank != sols[static_cast<std::size_t>(S - 1)].iblank)
          f.Fail(z.where, "the Iblank differs between snapshots; a moving overset assembly is not supported");
        iblank = sols[static_cast<std::size_t>(S - 1)].iblank;
      }
    if (iblank.empty())
      for (const Solution& s : sols)
        if (!s.iblank.empty() && s.location == CGNS_ENUMV(Vertex)) iblank = s.iblank;
    ReadHoles(f, 1, z, &iblank);

    if (zone.kind == CgnsZoneKind::kStructured) {
      zone.block.ni = z.n[0], zone.block.nj = z.n[1], zone.block.nk = z.n[2];
      zone.block.planar = planar;
      zone.block.p_W = std::move(p);
      zone.block.iblank = std::move(iblank);
      ReadStructuredBcs(f, 1, z, &zone);
    } else {
      zone.mesh.p_W = std::move(p);
      cgns::ReadUnstructuredZone(f, 1, Z, z.where, &zone);
      if (!iblank.empty()) {
        zone.node_iblank.resize(iblank.size());
        for (std::size_t i = 0; i < iblank.size(); ++i) zone.node_iblank[i] = iblank[i] == 0 ? kLociBlankedIblank : 0;
      }
    }
    for (int S : snaps) {
      zone.solution_names.push_back(sols[static_cast<std::size_t>(S - 1)].name);
      for (const auto& [name, v] : sols[static_cast<std::size_t>(S - 1)].fields) variables.insert(name);
    }
    zone_sols.push_back(std::move(sols));
    zone_snaps.push_back(snaps);
    out.zones.push_back(std::move(zone));
  }
  out.variables.assign(variables.begin(), variables.end());

  // nondimensional solutions: every gas field of every zone alike
  bool any_nd = false, any_dim = false;
  for (const auto& sols : zone_sols)
    for (const Solution& s : sols)
      for (const auto& [name, nd] : s.nd) (nd ? any_nd : any_dim) = true;
  if (any_nd && any_dim)
    f.Fail(base.where, "the solutions mix dimensional and nondimensional fields (DataClass); dtraj needs one or the other");
  Reference ref;
  double rho_nd = 1, a_nd = 1, p_nd = 0, mach = std::nan("");
  if (any_nd) {
    ref.nondimensional = true;
    out.nondimensional = true;
    auto file_ref = [&](const char* name, double fallback) {
      const auto it = base.ref.find(name);
      return it == base.ref.end() ? fallback : it->second;
    };
    mach = file_ref("Mach", opt.reference.mach_inf);
    if (std::isfinite(opt.reference.mach_inf) && base.ref.count("Mach") &&
        std::abs(opt.reference.mach_inf - base.ref.at("Mach")) > 1e-6 * std::max(1.0, std::abs(opt.reference.mach_inf)))
      out.warnings.push_back(path + ": " + base.where + "/ReferenceState: Mach = " + Fmt(base.ref.at("Mach")) +
                             ", the case's field.reference.mach = " + Fmt(opt.reference.mach_inf));
    const double g = out.gamma, R = out.R_JpkgK;
    if (opt.reference_given) {
      // the case's dimensional free stream; the file's ReferenceState says what it is in the solution's numbers
      if (base.ref_dimensional)
        out.warnings.push_back(path + ": " + base.where +
                               "/ReferenceState is dimensional; the case's field.reference converts the solution instead");
      const ReferenceState& r = opt.reference;
      double rho = r.rho_inf_kgpm3, p = r.p_inf_Pa, T = r.T_inf_K, a = r.a_inf_mps;
      if (!std::isfinite(rho) && std::isfinite(p) && std::isfinite(T)) rho = p / (R * T);
      if (!std::isfinite(a) && std::isfinite(T)) a = std::sqrt(g * R * T);
      if (!std::isfinite(a) && std::isfinite(p) && std::isfinite(rho)) a = std::sqrt(g * p / rho);
      if (!std::isfinite(rho) && std::isfinite(p) && std::isfinite(a)) rho = g * p / (a * a);
      if (!std::isfinite(rho) && std::isfinite(T) && std::isfinite(a)) f.Fail(base.where, "field.reference: temperature and speed_of_sound do not fix the density; give pressure or density");
      if (!(rho > 0) || !(a > 0))
        throw InputError({path, 0}, "nondimensional solution: field.reference needs two of pressure, temperature, density, speed_of_sound");
      const bool file_ref_dim = base.ref_dimensional;
      rho_nd = file_ref_dim ? 1 : file_ref("Density", 1);
      a_nd = file_ref_dim ? 1 : file_ref("VelocitySound", base.ref.count("Pressure") && base.ref.count("Density")
                                                                ? std::sqrt(g * base.ref.at("Pressure") / base.ref.at("Density"))
                                                                : 1);
      ref.rho_scale = rho / rho_nd, ref.v_scale = a / a_nd;
    } else if (base.ref_dimensional) {
      // solution values are fractions of the file's dimensional reference values
      const double rho = file_ref("Density", std::nan(""));
      double a = file_ref("VelocitySound", std::nan(""));
      if (!std::isfinite(a) && base.ref.count("Pressure")) a = std::sqrt(g * base.ref.at("Pressure") / rho);
      if (!(rho > 0) || !(a > 0))
        f.Fail(base.where + "/ReferenceState", "a nondimensional solution needs Density and VelocitySound (or Pressure) here");
      ref.rho_scale = rho, ref.v_scale = a;
    } else {
      throw InputError({path, 0}, base.where +
                                      ": the solution is nondimensional (DataClass NormalizedByUnknownDimensional) and "
                                      "the file has no dimensional ReferenceState: give [field.reference] (two of "
                                      "pressure, temperature, density, speed_of_sound) in the case");
    }
    p_nd = file_ref("Pressure", rho_nd * a_nd * a_nd / g);
  }
  for (std::size_t zi = 0; zi < out.zones.size(); ++zi) {
    CgnsZone& zone = out.zones[zi];
    const std::string where = cgns::ZoneWhere(out.base, zone.name);
    for (int S : zone_snaps[zi]) {
      const Solution& s = zone_sols[zi][static_cast<std::size_t>(S - 1)];
      NodalGas g = GasOf(f, where + "/" + s.name, s, zone.num_nodes, out.phys_dim, out.gamma, out.R_JpkgK, ref);
      // finite and physical at every node that is served
      for (std::size_t i = 0; i < g.size(); ++i) {
        if (Blanked(zone, i)) continue;
        const bool ok = g.rho_kgpm3[i] > 0 && g.p_Pa[i] > 0 && g.T_K[i] > 0 && g.a_mps[i] > 0 && std::isfinite(g.rho_kgpm3[i]) &&
                        std::isfinite(g.p_Pa[i]) && std::isfinite(g.T_K[i]) && std::isfinite(g.a_mps[i]) &&
                        std::isfinite(g.vx_mps[i]) && std::isfinite(g.vy_mps[i]) && std::isfinite(g.vz_mps[i]);
        if (!ok) {
          std::ostringstream m;
          m.precision(6);
          m << "node " << i + 1 << ": density " << g.rho_kgpm3[i] << " kg/m^3, pressure " << g.p_Pa[i] << " Pa, temperature "
            << g.T_K[i] << " K, speed of sound " << g.a_mps[i] << " m/s; expected positive, finite values";
          f.Fail(where + "/" + s.name, m.str());
        }
      }
      if (ref.nondimensional && S == zone_snaps[zi].front()) {
        const double rho_inf = rho_nd * ref.rho_scale, p_inf = p_nd * ref.rho_scale * ref.v_scale * ref.v_scale;
        CheckFreeStream(f.path() + ": " + where + "/" + s.name, zone, g, planar, rho_inf, p_inf,
                        std::isfinite(mach) ? mach * a_nd * ref.v_scale : std::nan(""), &out.warnings);
      }
      zone.gas.push_back(std::move(g));
    }
  }
  if (base.times.size() == zone_snaps.front().size() && base.times.size() > 1) out.times_s = base.times;
  return out;
}

}  // namespace

CgnsField ReadCgns(const std::string& path, const CgnsOptions& opt) {
  (void)cgns::SniffStorage(path);  // a missing or foreign file: said here, without a child
  return cgns::ReadInChild(path, [&] { return Read(path, opt); });
}

bool IsCgnsFile(const std::string& path) {
  // by the first bytes only: the library's own test (cg_is_cgns) is what can crash on a damaged ADF file
  try {
    if (cgns::SniffStorage(path) == cgns::Storage::kAdf) return true;
    // an HDF5 file is CGNS when its root holds the library version node (a Loci .vog does not)
    const h5::File f(path);
    return f.Exists("/CGNSLibraryVersion");
  } catch (const InputError&) {
    return false;
  }
}

std::string DescribeCgns(const CgnsField& field) {
  std::ostringstream o;
  o.precision(6);
  o << "CGNS " << field.path << " (" << field.storage << ", version " << field.version << ")\n";
  o << "base '" << field.base << "': cell dimension " << field.cell_dim << ", physical dimension " << field.phys_dim;
  if (field.num_bases > 1) o << " (the first of " << field.num_bases << " bases)";
  o << "\n";
  o << "gas: gamma " << field.gamma << ", R " << field.R_JpkgK << " J/(kg K); solution "
    << (field.nondimensional ? "nondimensional (converted with the reference state)" : "dimensional") << "\n";
  const std::size_t snaps = field.zones.empty() ? 0 : field.zones.front().gas.size();
  o << "snapshots: " << snaps;
  if (!field.times_s.empty()) o << ", t " << field.times_s.front() << " .. " << field.times_s.back() << " s";
  o << "\n";
  Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const CgnsZone& z : field.zones) {
    o << "zone '" << z.name << "': ";
    const std::vector<Vec3d>& p = z.kind == CgnsZoneKind::kStructured ? z.block.p_W : z.mesh.p_W;
    for (const Vec3d& q : p) {
      lo = {std::min(lo.x, q.x), std::min(lo.y, q.y), std::min(lo.z, q.z)};
      hi = {std::max(hi.x, q.x), std::max(hi.y, q.y), std::max(hi.z, q.z)};
    }
    if (z.kind == CgnsZoneKind::kStructured) {
      const StructuredBlock& b = z.block;
      o << "structured " << b.ni << " x " << b.nj;
      if (!b.planar) o << " x " << b.nk;
      o << ", " << z.num_nodes << " nodes, " << z.num_cells << " cells";
      if (!b.iblank.empty()) o << ", " << std::count(b.iblank.begin(), b.iblank.end(), 0) << " blanked nodes";
    } else {
      o << "unstructured, " << z.num_nodes << " nodes, " << z.num_cells << " cells (tetra " << z.num_tet << ", pyramid "
        << z.num_pyramid << ", prism " << z.num_prism << ", hexa " << z.num_hex << ", polyhedra " << z.num_polyhedra << ")";
      if (!z.node_iblank.empty())
        o << ", " << std::count(z.node_iblank.begin(), z.node_iblank.end(), kLociBlankedIblank) << " blanked nodes";
    }
    if (!z.p_snapshots.empty()) o << ", grid moves between snapshots";
    o << "\n";
    for (const CgnsSection& s : z.sections)
      o << "  section '" << s.name << "' " << s.type << " " << s.first << ".." << s.last << (s.boundary ? " (faces)" : "")
        << (s.offsets ? " [ElementStartOffset]" : "") << "\n";
    o << "  solutions:";
    for (const std::string& n : z.solution_names) o << " " << n;
    o << "\n";
    for (const CgnsBoundary& b : z.boundaries) {
      o << "  boundary '" << b.name << "' " << b.type;
      if (!b.family.empty()) o << ", family '" << b.family << "'";
      o << ", " << b.num_faces << " faces";
      if (z.kind == CgnsZoneKind::kStructured)
        o << ", nodes " << b.lo[0] + 1 << ".." << b.hi[0] + 1 << " x " << b.lo[1] + 1 << ".." << b.hi[1] + 1 << " x "
          << b.lo[2] + 1 << ".." << b.hi[2] + 1;
      else
        o << ", tag " << b.tag;
      o << "\n";
    }
    if (z.untagged_faces > 0) o << "  boundary faces in no patch: " << z.untagged_faces << " (tag " << z.untagged_tag << ")\n";
  }
  o << "bounds (file units): x [" << lo.x << ", " << hi.x << "] y [" << lo.y << ", " << hi.y << "] z [" << lo.z << ", "
    << hi.z << "]\n";
  o << "fields read:";
  for (const std::string& v : field.variables) o << " " << v;
  o << "\n";
  struct Var {
    const char* name;
    std::vector<double> NodalGas::*v;
  };
  const Var vars[] = {{"density [kg/m^3]", &NodalGas::rho_kgpm3}, {"pressure [Pa]", &NodalGas::p_Pa},
                      {"temperature [K]", &NodalGas::T_K},        {"speed of sound [m/s]", &NodalGas::a_mps},
                      {"vx [m/s]", &NodalGas::vx_mps},            {"vy [m/s]", &NodalGas::vy_mps},
                      {"vz [m/s]", &NodalGas::vz_mps}};
  for (const Var& v : vars) {
    double mn = 1e300, mx = -1e300;
    for (const CgnsZone& z : field.zones)
      for (const NodalGas& g : z.gas)
        for (std::size_t i = 0; i < g.size(); ++i) {
          if (Blanked(z, i)) continue;
          mn = std::min(mn, (g.*v.v)[i]), mx = std::max(mx, (g.*v.v)[i]);
        }
    if (mn <= mx) o << "  " << v.name << ": [" << mn << ", " << mx << "]\n";
  }
  for (const std::string& w : field.warnings) o << "warning: " << w << "\n";
  return o.str();
}

}  // namespace dtraj
