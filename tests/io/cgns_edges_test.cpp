// The CGNS reader (io/cgns_reader.hpp) at its edges (docs/field_formats.md
// §3): every unit the reader converts, DataConversion and class inheritance,
// the gas model, single precision, structured patches by PointList and at
// every FaceCenter, 2D bases, time-series pointers, blanking, and damaged
// counts that must be refused before anything of their size is allocated.
// Each file is a few nodes, written with the CGNS library.
#include "io/cgns_reader.hpp"

#include <doctest/doctest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <new>

#include "support/cgns_structured_fixtures.hpp"
#include "support/cgns_unstructured_fixtures.hpp"
#include "support/errors.hpp"
#include "support/temp_dir.hpp"

namespace dtraj {
namespace {

using test::CgOk;
using test::CgStructured;
using test::LinearGas;
using test::Has;

bool Near(double a, double b, double rel = 1e-12) { return std::abs(a - b) <= rel * std::max(1.0, std::abs(b)); }

// A field of the tiny zone: raw values from the node position; `decorate`
// runs with the library at the field's DataArray_t (its class, units,
// DataConversion).
struct TinyField {
  std::string name;
  std::function<double(const Vec3d&)> raw;
  std::function<void()> decorate;
};

// One structured zone "Z" of ni x nj x nk nodes 1 m apart (2D: nk unused)
// with a vertex solution "Flow" of `fields` (default: the linear gas in SI).
struct Tiny {
  int cell_dim = 3;
  int ni = 2, nj = 2, nk = 2;
  CGNS_ENUMT(DataType_t) type = CGNS_ENUMV(RealDouble);  // of coordinates and fields
  std::array<double, 3> coord_raw_per_m{1, 1, 1};        // coordinate c written as p[c] * this
  std::function<void()> base_decorate;                   // at the base
  std::function<void(int c)> coord_decorate;             // at each coordinate's DataArray_t
  std::vector<TinyField> fields;
  std::function<void(int fn, int B, int Z)> extra;
};

std::vector<TinyField> LinearFields(bool z = true) {
  std::vector<TinyField> f = {{"Density", [](const Vec3d& p) { return LinearGas(p).rho; }, {}},
                              {"VelocityX", [](const Vec3d& p) { return LinearGas(p).vx; }, {}},
                              {"VelocityY", [](const Vec3d& p) { return LinearGas(p).vy; }, {}},
                              {"Pressure", [](const Vec3d& p) { return LinearGas(p).p; }, {}}};
  if (z) f.push_back({"VelocityZ", [](const Vec3d& p) { return LinearGas(p).vz; }, {}});
  return f;
}

std::vector<Vec3d> TinyNodes(const Tiny& t) {
  std::vector<Vec3d> p;
  const int nk = t.cell_dim == 2 ? 1 : t.nk;
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < t.nj; ++j)
      for (int i = 0; i < t.ni; ++i) p.push_back({double(i), double(j), double(k)});
  return p;
}

// Writes doubles or floats as t.type says.
void WriteValues(const Tiny& t, const std::function<int(const void*)>& write, const std::vector<double>& v) {
  if (t.type == CGNS_ENUMV(RealSingle)) {
    std::vector<float> f(v.begin(), v.end());
    CgOk(write(f.data()));
  } else {
    CgOk(write(v.data()));
  }
}

void WriteTiny(const std::string& path, const Tiny& t) {
  test::CgnsWriter w(path);
  const int fn = w.fn();
  int B = 0, Z = 0, C = 0, S = 0, F = 0;
  CgOk(cg_base_write(fn, "Base", t.cell_dim, t.cell_dim, &B));
  if (t.base_decorate) {
    CgOk(cg_goto(fn, B, "end"));
    t.base_decorate();
  }
  cgsize_t size[9] = {t.ni, t.nj, t.nk, t.ni - 1, t.nj - 1, t.nk - 1, 0, 0, 0};
  if (t.cell_dim == 2) {
    const cgsize_t s2[6] = {t.ni, t.nj, t.ni - 1, t.nj - 1, 0, 0};
    std::memcpy(size, s2, sizeof s2);
  }
  CgOk(cg_zone_write(fn, B, "Z", size, CGNS_ENUMV(Structured), &Z));
  const std::vector<Vec3d> p = TinyNodes(t);
  const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
  for (int c = 0; c < t.cell_dim; ++c) {
    std::vector<double> x;
    for (const Vec3d& q : p) x.push_back((c == 0 ? q.x : c == 1 ? q.y : q.z) * t.coord_raw_per_m[static_cast<std::size_t>(c)]);
    WriteValues(t, [&](const void* d) { return cg_coord_write(fn, B, Z, t.type, names[c], d, &C); }, x);
    if (t.coord_decorate) {
      CgOk(cg_goto(fn, B, "Zone_t", Z, "GridCoordinates_t", 1, "DataArray_t", C, "end"));
      t.coord_decorate(c);
    }
  }
  CgOk(cg_sol_write(fn, B, Z, "Flow", CGNS_ENUMV(Vertex), &S));
  const std::vector<TinyField> fields = t.fields.empty() ? LinearFields(t.cell_dim == 3) : t.fields;
  for (const TinyField& f : fields) {
    std::vector<double> v;
    for (const Vec3d& q : p) v.push_back(f.raw(q));
    WriteValues(t, [&](const void* d) { return cg_field_write(fn, B, Z, S, t.type, f.name.c_str(), d, &F); }, v);
    if (f.decorate) {
      CgOk(cg_goto(fn, B, "Zone_t", Z, "FlowSolution_t", S, "DataArray_t", F, "end"));
      f.decorate();
    }
  }
  if (t.extra) t.extra(fn, B, Z);
}

void Units(CGNS_ENUMT(MassUnits_t) m, CGNS_ENUMT(LengthUnits_t) l, CGNS_ENUMT(TemperatureUnits_t) T) {
  CgOk(cg_dataclass_write(CGNS_ENUMV(Dimensional)));
  CgOk(cg_units_write(m, l, CGNS_ENUMV(Second), T, CGNS_ENUMV(Radian)));
}

void Scalar(const char* name, double v) {
  const cgsize_t one = 1;
  CgOk(cg_array_write(name, CGNS_ENUMV(RealDouble), 1, &one, &v));
}

// A FlowEquationSet (its own class and units by `set_decorate`) with an
// ideal GasModel whose arrays `arrays` writes.
void WriteGasModel(int fn, int B, const std::function<void()>& set_decorate, const std::function<void()>& arrays) {
  CgOk(cg_goto(fn, B, "end"));
  CgOk(cg_equationset_write(3));
  CgOk(cg_goto(fn, B, "FlowEquationSet_t", 1, "end"));
  if (set_decorate) set_decorate();
  CgOk(cg_model_write("GasModel_t", CGNS_ENUMV(Ideal)));
  CgOk(cg_goto(fn, B, "FlowEquationSet_t", 1, "GasModel_t", 1, "end"));
  arrays();
}

// The error of reading `path`, which must name the file first and contain `part`.
void CheckError(const std::string& path, const std::string& part, const CgnsOptions& opt = {}) {
  const std::string e = test::ErrorOf([&] { (void)ReadCgns(path, opt); });
  CAPTURE(e);
  CHECK(e.rfind(path + ": ", 0) == 0);
  CHECK(Has(e, part));
}

// Every node of the tiny zone read as its position and the linear gas (SI).
void CheckLinear(const CgnsField& f, const Tiny& t, double rel = 1e-12) {
  const CgnsZone& z = f.zones[0];
  const std::vector<Vec3d> nodes = TinyNodes(t);
  REQUIRE(z.num_nodes == nodes.size());
  for (std::size_t n = 0; n < z.num_nodes; ++n) {
    CAPTURE(n);
    const Vec3d q = nodes[n];
    const test::CgGas e = LinearGas(q);
    const NodalGas& g = z.gas[0];
    CHECK(Near(z.block.p_W[n].x, q.x));
    CHECK(Near(z.block.p_W[n].y, q.y));
    CHECK(Near(z.block.p_W[n].z, q.z));
    CHECK(Near(g.rho_kgpm3[n], e.rho, rel));
    CHECK(Near(g.vx_mps[n], e.vx, rel));
    CHECK(Near(g.vz_mps[n], e.vz, rel));
    CHECK(Near(g.p_Pa[n], e.p, rel));
    CHECK(Near(g.T_K[n], e.T(), rel));
    CHECK(Near(g.a_mps[n], e.a(), rel));
  }
}

// --- units ------------------------------------------------------------------

TEST_CASE("cgns edges: Celsius and Fahrenheit temperatures get their offset; IdealGasConstant per degree does not") {
  test::TempDir dir("cgns_edge_temp");
  for (int fahrenheit = 0; fahrenheit < 2; ++fahrenheit) {
    CAPTURE(fahrenheit);
    Tiny t;
    const double T_K = 288.15, R_SI = 300.0;
    const double T_raw = fahrenheit ? T_K * 9.0 / 5.0 - 459.67 : T_K - 273.15;
    const double R_raw = fahrenheit ? R_SI * 5.0 / 9.0 : R_SI;  // J/(kg degF) and J/(kg degC)
    t.base_decorate = [&] {
      Units(CGNS_ENUMV(Kilogram), CGNS_ENUMV(Meter), fahrenheit ? CGNS_ENUMV(Fahrenheit) : CGNS_ENUMV(Celsius));
    };
    // Density and Temperature given: the pressure is rho R T in kelvin
    t.fields = {{"Density", [](const Vec3d&) { return 1.2; }, {}},
                {"Temperature", [&](const Vec3d&) { return T_raw; }, {}},
                {"VelocityX", [](const Vec3d&) { return 0.0; }, {}},
                {"VelocityY", [](const Vec3d&) { return 0.0; }, {}},
                {"VelocityZ", [](const Vec3d&) { return 0.0; }, {}}};
    t.extra = [&](int fn, int B, int) { WriteGasModel(fn, B, {}, [&] { Scalar("IdealGasConstant", R_raw); }); };
    const std::string path = dir / "t.cgns";
    WriteTiny(path, t);
    const CgnsField f = ReadCgns(path);
    CHECK(Near(f.R_JpkgK, R_SI));
    const NodalGas& g = f.zones[0].gas[0];
    CHECK(Near(g.T_K[0], T_K));
    CHECK(Near(g.p_Pa[0], 1.2 * R_SI * T_K));
  }
}

TEST_CASE("cgns edges: inch and centimetre lengths, gram mass") {
  test::TempDir dir("cgns_edge_len");
  // inch coordinates; the gas in gram, centimetre, second
  Tiny t;
  t.coord_raw_per_m = {1 / 0.0254, 1 / 0.0254, 1 / 0.0254};
  t.base_decorate = [] { Units(CGNS_ENUMV(Gram), CGNS_ENUMV(Centimeter), CGNS_ENUMV(Kelvin)); };
  t.extra = [](int fn, int B, int Z) {
    CgOk(cg_goto(fn, B, "Zone_t", Z, "GridCoordinates_t", 1, "end"));
    Units(CGNS_ENUMV(Kilogram), CGNS_ENUMV(Inch), CGNS_ENUMV(Kelvin));
  };
  // SI values written in g/cm^3 (x 1e-3), cm/s (x 100), g/(cm s^2) (x 10)
  t.fields = {{"Density", [](const Vec3d& p) { return LinearGas(p).rho * 1e-3; }, {}},
              {"VelocityX", [](const Vec3d& p) { return LinearGas(p).vx * 100; }, {}},
              {"VelocityY", [](const Vec3d& p) { return LinearGas(p).vy * 100; }, {}},
              {"VelocityZ", [](const Vec3d& p) { return LinearGas(p).vz * 100; }, {}},
              {"Pressure", [](const Vec3d& p) { return LinearGas(p).p * 10; }, {}}};
  const std::string path = dir / "u.cgns";
  WriteTiny(path, t);
  CheckLinear(ReadCgns(path), t);
}

TEST_CASE("cgns edges: DimensionalUnits on one DataArray override the base's") {
  test::TempDir dir("cgns_edge_override");
  Tiny t;
  t.base_decorate = [] { Units(CGNS_ENUMV(Kilogram), CGNS_ENUMV(Meter), CGNS_ENUMV(Kelvin)); };
  // CoordinateX alone in millimetres, Pressure alone in slug/(ft s^2)
  t.coord_raw_per_m = {1000, 1, 1};
  t.coord_decorate = [](int c) {
    if (c == 0) Units(CGNS_ENUMV(Kilogram), CGNS_ENUMV(Millimeter), CGNS_ENUMV(Kelvin));
  };
  t.fields = LinearFields();
  const double psf = 14.593902937206364 / 0.3048;  // Pa per slug/(ft s^2)
  t.fields[3].raw = [psf](const Vec3d& p) { return LinearGas(p).p / psf; };
  t.fields[3].decorate = [] { Units(CGNS_ENUMV(Slug), CGNS_ENUMV(Foot), CGNS_ENUMV(Rankine)); };
  const std::string path = dir / "o.cgns";
  WriteTiny(path, t);
  CheckLinear(ReadCgns(path), t);
}

TEST_CASE("cgns edges: DataConversion (scale and offset) on an array; NormalizedByDimensional needs one") {
  test::TempDir dir("cgns_edge_conv");
  Tiny t;
  t.fields = LinearFields();
  // Pressure stored as (p - 1e5) / 50 and converted back; Density normalised by 1.2 kg/m^3
  t.fields[3].raw = [](const Vec3d& p) { return (LinearGas(p).p - 1e5) / 50; };
  t.fields[3].decorate = [] {
    const double c[2] = {50, 1e5};
    CgOk(cg_conversion_write(CGNS_ENUMV(RealDouble), c));
  };
  t.fields[0].raw = [](const Vec3d& p) { return LinearGas(p).rho / 1.2; };
  t.fields[0].decorate = [] {
    CgOk(cg_dataclass_write(CGNS_ENUMV(NormalizedByDimensional)));
    const float c[2] = {1.2f, 0};
    CgOk(cg_conversion_write(CGNS_ENUMV(RealSingle), c));
  };
  const std::string path = dir / "c.cgns";
  WriteTiny(path, t);
  CheckLinear(ReadCgns(path), t, 1e-7);  // the density's scale is a float
  // NormalizedByDimensional without a DataConversion is refused at the array
  t.fields[0].decorate = [] { CgOk(cg_dataclass_write(CGNS_ENUMV(NormalizedByDimensional))); };
  WriteTiny(path, t);
  CheckError(path, "zone 'Z'/Flow/Density: Density: DataClass NormalizedByDimensional needs a DataConversion");
}

TEST_CASE("cgns edges: a UserDefined unit or DataClass is refused at its node") {
  test::TempDir dir("cgns_edge_user");
  Tiny t;
  t.fields = LinearFields();
  t.fields[3].decorate = [] {
    CgOk(cg_units_write(CGNS_ENUMV(Kilogram), CGNS_ENUMV(LengthUnitsUserDefined), CGNS_ENUMV(Second), CGNS_ENUMV(Kelvin),
                        CGNS_ENUMV(Radian)));
  };
  const std::string path = dir / "u.cgns";
  WriteTiny(path, t);
  CheckError(path, "zone 'Z'/Flow/Pressure: DimensionalUnits: UserDefined length units");
  t.fields[3].decorate = [] { CgOk(cg_dataclass_write(CGNS_ENUMV(DataClassUserDefined))); };
  WriteTiny(path, t);
  CheckError(path, "zone 'Z'/Flow/Pressure: Pressure: a UserDefined DataClass");
}

TEST_CASE("cgns edges: the GasModel's SpecificHeatRatio and IdealGasConstant give T and a") {
  test::TempDir dir("cgns_edge_gas");
  Tiny t;
  const double gamma = 1.3, R = 300;
  t.extra = [&](int fn, int B, int) {
    WriteGasModel(fn, B, {}, [&] {
      Scalar("SpecificHeatRatio", gamma);
      Scalar("IdealGasConstant", R);
    });
  };
  const std::string path = dir / "g.cgns";
  WriteTiny(path, t);
  const CgnsField f = ReadCgns(path);
  CHECK(f.gamma == gamma);
  CHECK(f.R_JpkgK == R);
  const NodalGas& g = f.zones[0].gas[0];
  const test::CgGas e = LinearGas({0, 0, 0});
  CHECK(Near(g.T_K[0], e.p / (e.rho * R)));
  CHECK(Near(g.a_mps[0], std::sqrt(gamma * e.p / e.rho)));
}

TEST_CASE("cgns edges: units stated on the FlowEquationSet reach its GasModel (the nearest node up the tree)") {
  test::TempDir dir("cgns_edge_gas_units");
  Tiny t;
  const double R_SI = 287.05, ft = 0.3048;  // ft^2/(s^2 R) = 0.3048^2 * 1.8 m^2/(s^2 K)
  t.extra = [&](int fn, int B, int) {
    WriteGasModel(
        fn, B, [] { Units(CGNS_ENUMV(Slug), CGNS_ENUMV(Foot), CGNS_ENUMV(Rankine)); },
        [&] { Scalar("IdealGasConstant", R_SI / (ft * ft * 1.8)); });
  };
  const std::string path = dir / "g.cgns";
  WriteTiny(path, t);
  CHECK(Near(ReadCgns(path).R_JpkgK, R_SI));
}

TEST_CASE("cgns edges: Pressure and Temperature without Density give the density") {
  test::TempDir dir("cgns_edge_pt");
  Tiny t;
  t.fields = LinearFields();
  t.fields[0] = {"Temperature", [](const Vec3d& p) { return LinearGas(p).T(); }, {}};
  const std::string path = dir / "pt.cgns";
  WriteTiny(path, t);
  CheckLinear(ReadCgns(path), t);
}

TEST_CASE("cgns edges: single-precision coordinates and fields") {
  test::TempDir dir("cgns_edge_single");
  Tiny t;
  t.type = CGNS_ENUMV(RealSingle);
  t.ni = 3;
  const std::string path = dir / "s.cgns";
  WriteTiny(path, t);
  const CgnsField f = ReadCgns(path);
  const CgnsZone& z = f.zones[0];
  REQUIRE(z.num_nodes == 12);
  for (std::size_t n = 0; n < z.num_nodes; ++n) {
    const Vec3d q = TinyNodes(t)[n];
    const test::CgGas e = LinearGas(q);
    CHECK(z.block.p_W[n].x == q.x);
    CHECK(z.gas[0].rho_kgpm3[n] == double(float(e.rho)));
    CHECK(z.gas[0].p_Pa[n] == double(float(e.p)));
    CHECK(z.gas[0].vz_mps[n] == double(float(e.vz)));
  }
}

// --- structured patches -----------------------------------------------------

// A 4 x 3 x 3 tiny zone with the patches `bcs` writes (fn, B, Z).
std::string PatchFile(const test::TempDir& dir, const std::function<void(int, int, int)>& bcs, int cell_dim = 3) {
  Tiny t;
  t.cell_dim = cell_dim;
  t.ni = 4, t.nj = 3, t.nk = 3;
  t.extra = bcs;
  const std::string path = dir / "bc.cgns";
  WriteTiny(path, t);
  return path;
}

int Boco(int fn, int B, int Z, const char* name, CGNS_ENUMT(PointSetType_t) ptset, const std::vector<cgsize_t>& pts,
         int index_dim = 3, CGNS_ENUMT(GridLocation_t) loc = CGNS_ENUMV(Vertex)) {
  int BC = 0;
  CgOk(cg_boco_write(fn, B, Z, name, CGNS_ENUMV(BCWall), ptset, static_cast<cgsize_t>(pts.size()) / index_dim, pts.data(),
                     &BC));
  if (loc != CGNS_ENUMV(Vertex)) CgOk(cg_boco_gridlocation_write(fn, B, Z, BC, loc));
  return BC;
}

TEST_CASE("cgns edges: a structured patch by PointList must be a whole rectangle of a face") {
  test::TempDir dir("cgns_edge_plist");
  // the 2 x 2 nodes i 2..3, j 1..2 on k = 1
  std::string path = PatchFile(dir, [](int fn, int B, int Z) {
    Boco(fn, B, Z, "rect", CGNS_ENUMV(PointList), {2, 1, 1, 3, 1, 1, 2, 2, 1, 3, 2, 1});
  });
  const CgnsField f = ReadCgns(path);
  REQUIRE(f.zones[0].boundaries.size() == 1);
  const CgnsBoundary& b = f.zones[0].boundaries[0];
  CHECK(b.lo == std::array<int, 3>{1, 0, 0});
  CHECK(b.hi == std::array<int, 3>{2, 1, 0});
  CHECK(b.num_faces == 1);
  // an L of three nodes
  path = PatchFile(dir, [](int fn, int B, int Z) {
    Boco(fn, B, Z, "ell", CGNS_ENUMV(PointList), {2, 1, 1, 3, 1, 1, 2, 2, 1});
  });
  CheckError(path, "zone 'Z'/ZoneBC/ell: the PointList is not a whole rectangle");
  // the same L with a node given twice has the rectangle's count, and is still no rectangle
  path = PatchFile(dir, [](int fn, int B, int Z) {
    Boco(fn, B, Z, "ell2", CGNS_ENUMV(PointList), {2, 1, 1, 3, 1, 1, 2, 2, 1, 2, 2, 1});
  });
  CheckError(path, "zone 'Z'/ZoneBC/ell2: the PointList is not a whole rectangle");
}

TEST_CASE("cgns edges: patches at JFaceCenter and KFaceCenter, on the max faces; a patch on no face is refused") {
  test::TempDir dir("cgns_edge_faces");
  const std::string path = PatchFile(dir, [](int fn, int B, int Z) {
    // j = nj (face index 3 of 1..3), faces i 1..3, k 1..2
    Boco(fn, B, Z, "jmax", CGNS_ENUMV(PointRange), {1, 3, 1, 3, 3, 2}, 3, CGNS_ENUMV(JFaceCenter));
    // k = 1, faces i 2..3, j 1..1
    Boco(fn, B, Z, "kmin", CGNS_ENUMV(PointRange), {2, 1, 1, 3, 1, 1}, 3, CGNS_ENUMV(KFaceCenter));
    // k = nk by vertices, i 1..4, j 2..3
    Boco(fn, B, Z, "kmax", CGNS_ENUMV(PointRange), {1, 2, 3, 4, 3, 3});
    // by face centres as a PointList: i = ni, faces (j, k) = (1, 1), (2, 1)
    Boco(fn, B, Z, "imax", CGNS_ENUMV(PointList), {4, 1, 1, 4, 2, 1}, 3, CGNS_ENUMV(IFaceCenter));
  });
  const CgnsField f = ReadCgns(path);
  const std::vector<CgnsBoundary>& b = f.zones[0].boundaries;
  REQUIRE(b.size() == 4);
  CHECK(b[0].lo == std::array<int, 3>{0, 2, 0});
  CHECK(b[0].hi == std::array<int, 3>{3, 2, 2});
  CHECK(b[0].num_faces == 6);
  CHECK(b[1].lo == std::array<int, 3>{1, 0, 0});
  CHECK(b[1].hi == std::array<int, 3>{3, 1, 0});
  CHECK(b[1].num_faces == 2);
  CHECK(b[2].lo == std::array<int, 3>{0, 1, 2});
  CHECK(b[2].hi == std::array<int, 3>{3, 2, 2});
  CHECK(b[2].num_faces == 3);
  CHECK(b[3].lo == std::array<int, 3>{3, 0, 0});
  CHECK(b[3].hi == std::array<int, 3>{3, 2, 1});
  CHECK(b[3].num_faces == 2);
  // the interior plane k = 2
  const std::string inner = PatchFile(dir, [](int fn, int B, int Z) {
    Boco(fn, B, Z, "inner", CGNS_ENUMV(PointRange), {1, 1, 2, 4, 3, 2});
  });
  CheckError(inner, "zone 'Z'/ZoneBC/inner: the patch lies on no face of the block");
  // a JFaceCenter patch whose j is inside the block
  const std::string jin = PatchFile(dir, [](int fn, int B, int Z) {
    Boco(fn, B, Z, "jin", CGNS_ENUMV(PointRange), {1, 2, 1, 3, 2, 2}, 3, CGNS_ENUMV(JFaceCenter));
  });
  CheckError(jin, "zone 'Z'/ZoneBC/jin: the patch is not on a face of the block");
  // a block of nodes (no index constant)
  const std::string solid = PatchFile(dir, [](int fn, int B, int Z) {
    Boco(fn, B, Z, "solid", CGNS_ENUMV(PointRange), {1, 1, 1, 2, 2, 2});
  });
  CheckError(solid, "zone 'Z'/ZoneBC/solid: the patch lies on no face");
}

TEST_CASE("cgns edges: a 2D base with patches (at EdgeCenter, its face centres) and OversetHoles by PointRange") {
  test::TempDir dir("cgns_edge_2d");
  const std::string path = PatchFile(
      dir,
      [](int fn, int B, int Z) {
        Boco(fn, B, Z, "ground", CGNS_ENUMV(PointRange), {1, 1, 4, 1}, 2);
        // the library refuses FaceCenter locations in 2D: a 2D block's faces are its edges
        Boco(fn, B, Z, "top", CGNS_ENUMV(PointRange), {1, 3, 3, 3}, 2, CGNS_ENUMV(EdgeCenter));
        int I = 0;
        const cgsize_t range[4] = {2, 2, 3, 2};
        CgOk(cg_hole_write(fn, B, Z, "hole", CGNS_ENUMV(Vertex), CGNS_ENUMV(PointRange), 1, 2, range, &I));
      },
      2);
  const CgnsField f = ReadCgns(path);
  CHECK(f.cell_dim == 2);
  const CgnsZone& z = f.zones[0];
  CHECK(z.block.planar);
  REQUIRE(z.boundaries.size() == 2);
  CHECK(z.boundaries[0].lo == std::array<int, 3>{0, 0, 0});
  CHECK(z.boundaries[0].hi == std::array<int, 3>{3, 0, 0});
  CHECK(z.boundaries[0].num_faces == 3);
  CHECK(z.boundaries[1].lo == std::array<int, 3>{0, 2, 0});
  CHECK(z.boundaries[1].hi == std::array<int, 3>{3, 2, 0});
  CHECK(z.boundaries[1].num_faces == 3);
  const StructuredBlock& b = z.block;
  REQUIRE(b.iblank.size() == 12);
  CHECK(b.iblank[b.Index(1, 1, 0)] == 0);
  CHECK(b.iblank[b.Index(2, 1, 0)] == 0);
  CHECK(std::count(b.iblank.begin(), b.iblank.end(), 0) == 2);
}

// --- bases, time series -----------------------------------------------------

TEST_CASE("cgns edges: two bases: the first is read, the warning names the others") {
  test::TempDir dir("cgns_edge_bases");
  const std::string path = dir / "b.cgns";
  test::WriteCgStructured(path, CgStructured{});
  {
    test::CgnsWriter w(path, CG_FILE_HDF5, CG_MODE_MODIFY);
    int B = 0;
    CgOk(cg_base_write(w.fn(), "Surfaces", 2, 3, &B));
  }
  const CgnsField f = ReadCgns(path);
  CHECK(f.base == "Base");
  CHECK(f.num_bases == 2);
  REQUIRE(f.warnings.size() == 1);
  CHECK(Has(f.warnings[0], "only the first ('Base') is read"));
  CHECK(Has(f.warnings[0], "'Surfaces'"));
}

// Replaces zone Z's ZoneIterativeData array `what` by `names`.
void SetPointers(const std::string& path, int Z, const char* what, const std::vector<std::string>& names) {
  test::CgnsWriter w(path, CG_FILE_HDF5, CG_MODE_MODIFY);
  if (cg_goto(w.fn(), 1, "Zone_t", Z, "ZoneIterativeData_t", 1, "end") != CG_OK) {
    CgOk(cg_ziter_write(w.fn(), 1, Z, "ZoneIterativeData"));
    CgOk(cg_goto(w.fn(), 1, "Zone_t", Z, "ZoneIterativeData_t", 1, "end"));
  }
  (void)cg_delete_node(what);
  std::string buf(32 * names.size(), ' ');
  for (std::size_t k = 0; k < names.size(); ++k) buf.replace(32 * k, names[k].size(), names[k]);
  const cgsize_t dims[2] = {32, static_cast<cgsize_t>(names.size())};
  CgOk(cg_array_write(what, CGNS_ENUMV(Character), 2, dims, buf.data()));
}

TEST_CASE("cgns edges: ZoneIterativeData pointers that name what the zone lacks, or disagree") {
  test::TempDir dir("cgns_edge_ptr");
  CgStructured s;
  s.snapshots = 2;
  const std::string path = dir / "t.cgns";
  test::WriteCgStructured(path, s);
  REQUIRE(ReadCgns(path).zones[0].gas.size() == 2);
  SetPointers(path, 1, "FlowSolutionPointers", {"FlowSolution1", "Nowhere"});
  CheckError(path, "zone 'Zone1'/ZoneIterativeData: FlowSolutionPointers names 'Nowhere', which the zone does not have");
  // a pointer to a cell-centred solution
  test::WriteCgStructured(path, s);
  {
    test::CgnsWriter w(path, CG_FILE_HDF5, CG_MODE_MODIFY);
    int S = 0, F = 0;
    CgOk(cg_sol_write(w.fn(), 1, 1, "Cells", CGNS_ENUMV(CellCenter), &S));
    const std::vector<double> v(3 * 2 * 2, 1.0);
    CgOk(cg_field_write(w.fn(), 1, 1, S, CGNS_ENUMV(RealDouble), "Density", v.data(), &F));
  }
  SetPointers(path, 1, "FlowSolutionPointers", {"FlowSolution1", "Cells"});
  CheckError(path, "zone 'Zone1'/ZoneIterativeData/Cells: a solution at CellCenter");
  // a grid pointer to a grid the zone lacks
  test::WriteCgStructured(path, s);
  SetPointers(path, 1, "GridCoordinatesPointers", {"GridCoordinates", "Moved"});
  CheckError(path, "zone 'Zone1': GridCoordinatesPointers names 'Moved', which the zone does not have");
  // the library checks the pointers' count against NumberOfSteps when it opens the file, and says where
  test::WriteCgStructured(path, s);
  SetPointers(path, 1, "FlowSolutionPointers", {"FlowSolution1"});
  CheckError(path, "ZoneIterativeData/FlowSolutionPointers");
  // and the file is closed after that refusal: it can be modified at once (HDF5 refuses a file still open)
  CHECK_NOTHROW(test::CgioFile{path});
  // no BaseIterativeData and one solution, but two (different) grids: one snapshot cannot have two grids
  CgStructured one;
  test::WriteCgStructured(path, one);
  {
    test::CgnsWriter w(path, CG_FILE_HDF5, CG_MODE_MODIFY);
    int G = 0;
    CgOk(cg_grid_write(w.fn(), 1, 1, "Moved", &G));
    CgOk(cg_goto(w.fn(), 1, "Zone_t", 1, "GridCoordinates_t", G, "end"));
    const cgsize_t dims[3] = {4, 3, 3};
    for (const char* c : {"CoordinateX", "CoordinateY", "CoordinateZ"}) {
      std::vector<double> v(36);
      for (std::size_t n = 0; n < v.size(); ++n) v[n] = c[10] == 'X' ? double(n % 4) + 1 : c[10] == 'Y' ? double(n / 4 % 3) : double(n / 12);
      CgOk(cg_array_write(c, CGNS_ENUMV(RealDouble), 3, dims, v.data()));
    }
  }
  SetPointers(path, 1, "GridCoordinatesPointers", {"GridCoordinates", "Moved"});
  CheckError(path, "zone 'Zone1': GridCoordinatesPointers names 2 grids for 1 snapshot");
}

TEST_CASE("cgns edges: zones with different snapshot counts are refused") {
  test::TempDir dir("cgns_edge_counts");
  CgStructured s;
  s.snapshots = 2;
  test::CgZone b;
  b.name = "second";
  b.origin_m = {5, 0, 0};
  s.zones.push_back(b);
  const std::string path = dir / "c.cgns";
  test::WriteCgStructured(path, s);
  {
    test::CgnsWriter w(path, CG_FILE_HDF5, CG_MODE_MODIFY);
    CgOk(cg_goto(w.fn(), 1, "Zone_t", 2, "end"));
    CgOk(cg_delete_node("ZoneIterativeData"));
    CgOk(cg_delete_node("FlowSolution2"));
  }
  // zone 'second' now has one solution (one snapshot, with a warning), zone 'Zone1' two
  CheckError(path, "zone 'second': 1 snapshots, zone 'Zone1' 2");
}

TEST_CASE("cgns edges: an Iblank that differs between snapshots is refused") {
  test::TempDir dir("cgns_edge_iblank_t");
  CgStructured s;
  s.snapshots = 2;
  s.iblank_field = true;
  const std::string path = dir / "i.cgns";
  test::WriteCgStructured(path, s);
  REQUIRE(ReadCgns(path).zones[0].block.iblank.size() == 36);
  {
    test::CgnsWriter w(path, CG_FILE_HDF5, CG_MODE_MODIFY);
    std::vector<double> ib(36, 1.0);
    ib[5] = 0;
    int F = 0;
    CgOk(cg_field_write(w.fn(), 1, 1, 2, CGNS_ENUMV(RealDouble), "Iblank", ib.data(), &F));
  }
  CheckError(path, "zone 'Zone1': the Iblank differs between snapshots");
}

// --- classes, blanking -------------------------------------------------------

TEST_CASE("cgns edges: a solution mixing dimensional and nondimensional gas fields is refused; a Mach field is no gas field") {
  test::TempDir dir("cgns_edge_mix");
  Tiny t;
  t.base_decorate = [] { Units(CGNS_ENUMV(Kilogram), CGNS_ENUMV(Meter), CGNS_ENUMV(Kelvin)); };
  t.fields = LinearFields();
  t.fields[3].decorate = [] { CgOk(cg_dataclass_write(CGNS_ENUMV(NormalizedByUnknownDimensional))); };
  const std::string path = dir / "m.cgns";
  WriteTiny(path, t);
  CheckError(path, "the solutions mix dimensional and nondimensional fields");
  // a dimensional solution with a Mach number field (NondimensionalParameter, as SIDS classes it)
  t.fields = LinearFields();
  t.fields.push_back({"Mach", [](const Vec3d&) { return 0.3; }, [] { CgOk(cg_dataclass_write(CGNS_ENUMV(NondimensionalParameter))); }});
  WriteTiny(path, t);
  const CgnsField f = ReadCgns(path);
  CHECK_FALSE(f.nondimensional);
  CHECK(Near(f.zones[0].gas[0].p_Pa[0], LinearGas({0, 0, 0}).p));
}

TEST_CASE("cgns edges: a dimensional ReferenceState may carry nondimensional parameters beside Mach") {
  test::TempDir dir("cgns_edge_refnd");
  CgStructured s;
  s.nondimensional = true, s.dimensional_reference = true;
  const std::string path = dir / "r.cgns";
  test::WriteCgStructured(path, s);
  {
    test::CgnsWriter w(path, CG_FILE_HDF5, CG_MODE_MODIFY);
    CgOk(cg_goto(w.fn(), 1, "ReferenceState_t", 1, "end"));
    Scalar("SpecificHeatRatio", 1.4);
    CgOk(cg_goto(w.fn(), 1, "ReferenceState_t", 1, "DataArray_t", 4, "end"));
    CgOk(cg_dataclass_write(CGNS_ENUMV(NondimensionalParameter)));
  }
  const CgnsField f = ReadCgns(path);
  CHECK(f.nondimensional);
  CHECK(Near(f.zones[0].gas[0].rho_kgpm3[0], LinearGas({0, 0, 0}).rho, 1e-12));
}

TEST_CASE("cgns edges: NaN at a blanked node is accepted, at a served node refused (structured and unstructured)") {
  test::TempDir dir("cgns_edge_nan");
  CgStructured s;
  s.nan_at_node0 = true, s.iblank_field = true;  // node 0 is both
  const std::string path = dir / "n.cgns";
  test::WriteCgStructured(path, s);
  CHECK(ReadCgns(path).zones[0].block.iblank[0] == 0);
  s.iblank_field = false;
  test::WriteCgStructured(path, s);
  CheckError(path, "zone 'Zone1'/FlowSolution: node 1: density nan");
  // unstructured: an Iblank 0 at node 1, a NaN density there
  const std::string u = dir / "u.cgns";
  for (int blanked = 1; blanked >= 0; --blanked) {
    CAPTURE(blanked);
    test::WriteMixedMesh(u, true);
    {
      test::CgnsWriter w(u, CG_FILE_HDF5, CG_MODE_MODIFY);
      char name[33] = {};
      cgsize_t size[3] = {};
      CgOk(cg_zone_read(w.fn(), 1, 1, name, size));
      const auto n = static_cast<std::size_t>(size[0]);
      int S = 0, F = 0;
      CgOk(cg_sol_write(w.fn(), 1, 1, "Flow", CGNS_ENUMV(Vertex), &S));
      std::vector<double> rho(n, 1.2), zero(n, 0.0), p(n, 1e5), ib(n, 1.0);
      rho[0] = std::nan(""), ib[0] = blanked ? 0 : 1;
      CgOk(cg_field_write(w.fn(), 1, 1, S, CGNS_ENUMV(RealDouble), "Density", rho.data(), &F));
      for (const char* v : {"VelocityX", "VelocityY", "VelocityZ"})
        CgOk(cg_field_write(w.fn(), 1, 1, S, CGNS_ENUMV(RealDouble), v, zero.data(), &F));
      CgOk(cg_field_write(w.fn(), 1, 1, S, CGNS_ENUMV(RealDouble), "Pressure", p.data(), &F));
      CgOk(cg_field_write(w.fn(), 1, 1, S, CGNS_ENUMV(RealDouble), "Iblank", ib.data(), &F));
    }
    if (blanked) {
      const CgnsField f = ReadCgns(u);
      CHECK(f.zones[0].node_iblank[0] == kLociBlankedIblank);
      CHECK(f.zones[0].gas[0].p_Pa[1] == 1e5);
    } else {
      CheckError(u, "zone 'mixed'/Flow: node 1: density nan");
    }
  }
}

TEST_CASE("cgns edges: a structured and an unstructured zone in one base") {
  test::TempDir dir("cgns_edge_multi");
  const std::string path = dir / "m.cgns";
  test::WriteMixedMesh(path, true);
  {
    test::CgnsWriter w(path, CG_FILE_HDF5, CG_MODE_MODIFY);
    char name[33] = {};
    cgsize_t size[3] = {};
    CgOk(cg_zone_read(w.fn(), 1, 1, name, size));
    std::vector<Vec3d> p(static_cast<std::size_t>(size[0]));
    {
      std::vector<double> xyz[3];
      cgsize_t lo = 1, hi = size[0];
      const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
      for (int c = 0; c < 3; ++c) {
        xyz[c].resize(p.size());
        CgOk(cg_coord_read(w.fn(), 1, 1, names[c], CGNS_ENUMV(RealDouble), &lo, &hi, xyz[c].data()));
      }
      for (std::size_t i = 0; i < p.size(); ++i) p[i] = {xyz[0][i], xyz[1][i], xyz[2][i]};
    }
    auto solution = [&](int Z, const std::vector<Vec3d>& q) {
      int S = 0, F = 0;
      CgOk(cg_sol_write(w.fn(), 1, Z, "Flow", CGNS_ENUMV(Vertex), &S));
      for (const TinyField& tf : LinearFields()) {
        std::vector<double> v;
        for (const Vec3d& x : q) v.push_back(tf.raw(x));
        CgOk(cg_field_write(w.fn(), 1, Z, S, CGNS_ENUMV(RealDouble), tf.name.c_str(), v.data(), &F));
      }
    };
    solution(1, p);
    const cgsize_t ssize[9] = {2, 2, 2, 1, 1, 1, 0, 0, 0};
    int Z = 0, C = 0;
    CgOk(cg_zone_write(w.fn(), 1, "block", ssize, CGNS_ENUMV(Structured), &Z));
    Tiny t;
    const std::vector<Vec3d> q = TinyNodes(t);
    std::vector<double> xyz[3];
    for (const Vec3d& x : q) xyz[0].push_back(x.x + 3), xyz[1].push_back(x.y), xyz[2].push_back(x.z);
    CgOk(cg_coord_write(w.fn(), 1, Z, CGNS_ENUMV(RealDouble), "CoordinateX", xyz[0].data(), &C));
    CgOk(cg_coord_write(w.fn(), 1, Z, CGNS_ENUMV(RealDouble), "CoordinateY", xyz[1].data(), &C));
    CgOk(cg_coord_write(w.fn(), 1, Z, CGNS_ENUMV(RealDouble), "CoordinateZ", xyz[2].data(), &C));
    std::vector<Vec3d> qs;
    for (const Vec3d& x : q) qs.push_back({x.x + 3, x.y, x.z});
    solution(Z, qs);
  }
  const CgnsField f = ReadCgns(path);
  REQUIRE(f.zones.size() == 2);
  const bool first_u = f.zones[0].name == "mixed";
  const CgnsZone& u = f.zones[first_u ? 0 : 1];
  const CgnsZone& s = f.zones[first_u ? 1 : 0];
  CHECK(u.kind == CgnsZoneKind::kUnstructured);
  CHECK(s.kind == CgnsZoneKind::kStructured);
  CHECK(s.name == "block");
  for (std::size_t i = 0; i < u.num_nodes; ++i) CHECK(Near(u.gas[0].p_Pa[i], LinearGas(u.mesh.p_W[i]).p));
  for (std::size_t i = 0; i < s.num_nodes; ++i) CHECK(Near(s.gas[0].p_Pa[i], LinearGas(s.block.p_W[i]).p));
  CHECK(s.block.p_W[1].x == 4);
}

// --- damaged counts ------------------------------------------------------------

// The outcome of ReadCgns(path) in a child process whose address space is
// capped at what it uses now plus 1 GiB: "ok", "InputError: ...", or what
// else happened (an allocation the cap refuses shows as bad_alloc).
std::string ReadCapped(const std::string& path) {
  int fds[2];
  REQUIRE(pipe(fds) == 0);
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    close(fds[0]);
    std::string out;
    long vm_kb = 0;
    {
      std::ifstream st("/proc/self/status");
      std::string line;
      while (std::getline(st, line))
        if (line.rfind("VmSize:", 0) == 0) vm_kb = std::stol(line.substr(7));
    }
    const rlimit lim{static_cast<rlim_t>(vm_kb) * 1024 + (rlim_t{1} << 30), static_cast<rlim_t>(vm_kb) * 1024 + (rlim_t{1} << 30)};
    setrlimit(RLIMIT_AS, &lim);
    try {
      (void)ReadCgns(path);
      out = "ok";
    } catch (const InputError& e) {
      out = std::string("InputError: ") + e.what();
    } catch (const std::bad_alloc&) {
      out = "bad_alloc";
    } catch (const std::exception& e) {
      out = std::string("exception: ") + e.what();
    }
    const ssize_t n = write(fds[1], out.data(), out.size());
    (void)n;
    close(fds[1]);
    _exit(0);
  }
  close(fds[1]);
  std::string got;
  char buf[4096];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) got.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status)) got += " (the child died with signal " + std::to_string(WTERMSIG(status)) + ")";
  return got;
}

TEST_CASE("cgns edges: a zero or huge VertexSize is refused before anything of its size is allocated") {
  test::TempDir dir("cgns_edge_size");
  const std::string path = dir / "s.cgns";
  for (const std::vector<int>& size : {std::vector<int>{0, 3, 3}, std::vector<int>{4, 3, 0}, std::vector<int>{1024, 1024, 1024},
                                       std::vector<int>{4, 3, 1 << 24}}) {
    CAPTURE(size[0]);
    CAPTURE(size[2]);
    test::WriteCgStructured(path, CgStructured{});
    {
      // VertexSize and CellSize in place (the node keeps its 3 x 3 shape)
      test::CgioFile c(path);
      const double id = c.Node("/Base/Zone1");
      std::vector<int> v = c.ReadInts(id);
      for (std::size_t d = 0; d < 3; ++d) v[d] = size[d], v[3 + d] = size[d] - 1;
      test::CgioOk(cgio_write_all_data(c.num(), id, v.data()), "zone size");
    }
    const std::string r = ReadCapped(path);
    CAPTURE(r);
    CHECK(r.rfind("InputError: " + path + ": ", 0) == 0);
  }
}

// The data node at `path` claims `dims` (its data gone, as cgio leaves it): a
// tiny file whose count says otherwise.
void Claim(const std::string& file, const std::string& path, const std::vector<cgsize_t>& dims) {
  test::CgioFile c(file);
  const double id = c.Node(path);
  char type[CGIO_MAX_DATATYPE_LENGTH + 1] = {};
  test::CgioOk(cgio_get_data_type(c.num(), id, type), "type");
  test::CgioOk(cgio_set_dimensions(c.num(), id, type, static_cast<int>(dims.size()), dims.data()), "dimensions");
}

TEST_CASE("cgns edges: a patch or hole point count a face or zone cannot hold is refused before it is allocated") {
  test::TempDir dir("cgns_edge_counts_huge");
  const std::string path = dir / "h.cgns";
  // a BC PointList claiming 2^27 points (the 4 x 3 x 3 block's faces have at most 12 nodes)
  CgStructured s;
  s.bcs = true;
  test::WriteCgStructured(path, s);
  {
    test::CgnsWriter w(path, CG_FILE_HDF5, CG_MODE_MODIFY);
    const cgsize_t pts[6] = {1, 1, 1, 2, 1, 1};
    int BC = 0;
    CgOk(cg_boco_write(w.fn(), 1, 1, "edge", CGNS_ENUMV(BCWall), CGNS_ENUMV(PointList), 2, pts, &BC));
  }
  Claim(path, "/Base/Zone1/ZoneBC/edge/PointList", {3, cgsize_t{1} << 27});
  std::string r = ReadCapped(path);
  CAPTURE(r);
  CHECK(r.rfind("InputError: " + path + ": base 'Base', zone 'Zone1'/ZoneBC/edge: ", 0) == 0);
  // an OversetHoles PointList claiming 2^27 points of a 36-node zone
  s.bcs = false, s.holes = true;
  test::WriteCgStructured(path, s);
  Claim(path, "/Base/Zone1/ZoneGridConnectivity/Hole/PointList", {3, cgsize_t{1} << 27});
  r = ReadCapped(path);
  CHECK(r.rfind("InputError: " + path + ": base 'Base', zone 'Zone1'/Hole: ", 0) == 0);
}

}  // namespace
}  // namespace dtraj
