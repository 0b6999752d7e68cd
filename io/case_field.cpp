// The case reader's CFD field and facility (io/case_parser.hpp): [field]
// with its layout hints and free-stream reference, loaded here (io/field_loader.hpp),
// and [[surfaces]], built into the facility here (io/facility_loader.hpp), so
// that their errors are load-time errors.
#include <array>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>

#include "io/case_parser.hpp"
#include "io/case_reader.hpp"
#include "io/cgns_reader.hpp"
#include "io/facility_loader.hpp"

namespace dtraj::case_io {
namespace fs = std::filesystem;

// [[surfaces]]: the facility; built here so that its errors are load-time errors.
void CaseParser::ReadSurfaces(const Section& top, const toml::table& root) {
  const toml::node* n = root.get("surfaces");
  if (!n) return;
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables() || a->empty())
    top.Fail("surfaces", std::string("expected [[surfaces]] tables, got ") + Shown(*n));
  for (std::size_t i = 0; i < a->size(); ++i) {
    const Section s(src_, *a->get(i)->as_table(), "surfaces[" + std::to_string(i + 1) + "]",
                    {"name", "mesh", "grid_boundary", "grid_wall", "role", "target_ends", "scale", "rotate_deg",
                     "translate", "rebound", "motion"});
    SurfaceSpec spec;
    spec.where = FileLoc{file_, s.TableLine()};
    spec.name = s.String("name").value_or("surface" + std::to_string(i + 1));
    for (const SurfaceSpec& other : sc_.surface_specs)
      if (other.name == spec.name) s.Fail("name", "surface name " + Quoted(spec.name) + " is used twice");
    const int sources = int(s.Has("mesh")) + int(s.Has("grid_boundary")) + int(s.Has("grid_wall"));
    if (sources != 1) s.FailTable("expected exactly one of mesh, grid_boundary, grid_wall");
    if (s.Has("mesh")) {
      spec.source = SurfaceSource::kMeshFile;
      const std::string mesh_name = *s.String("mesh");
      const auto held = inputs_ ? inputs_->meshes.find(mesh_name) : std::map<std::string, TriangleMesh>::const_iterator{};
      if (inputs_ && held != inputs_->meshes.end()) {
        spec.mesh = mesh_name;  // reported only
        spec.mesh_data = std::make_shared<const TriangleMesh>(held->second);
      } else {
        spec.mesh = ExistingFile(s, "mesh", mesh_name);
      }
      // mesh units -> the case's length unit -> m
      spec.scale = u_.length * s.Positive("scale", 1.0);
      spec.rotate_deg = s.Vector3("rotate_deg", "[yaw, pitch, roll] (deg)").value_or(Vec3d{0, 0, 0});
      spec.translate_W = u_.length * s.Vector3("translate", "[x, y, z] (m)").value_or(Vec3d{0, 0, 0});
    } else {
      for (const char* k : {"scale", "rotate_deg", "translate"})
        s.Forbid(k, "only used with mesh (grid surfaces are placed as the [field] is)");
      if (s.Has("grid_boundary")) {
        spec.source = SurfaceSource::kLociBoundary;
        spec.boundary = *s.String("grid_boundary");
      } else {
        spec.source = SurfaceSource::kPlot3dWall;
        const toml::table* w = s.Table("grid_wall");
        if (!w) s.Fail("grid_wall", "expected a table { block = B, axis = \"i\"|\"j\"|\"k\", index = N }");
        const Section g(src_, *w, s.Key("grid_wall"), {"block", "axis", "index"});
        const long long block = g.Integer("block").value_or(1);
        if (block < 1) g.Fail("block", "expected a block number >= 1, got " + std::to_string(block));
        spec.block = static_cast<int>(block - 1);
        spec.axis = "ijk"[g.Choice("axis", {"i", "j", "k"}, 2)];
        const long long index = g.Integer("index").value_or(0);
        if (index < -1 || index > std::numeric_limits<int>::max())
          g.Fail("index", "expected a plane index >= 0 (or -1: the last), got " + std::to_string(index));
        spec.index = static_cast<int>(index);
      }
    }
    spec.motion = MotionKey(s, "motion");
    if (spec.motion >= 0 && spec.source != SurfaceSource::kMeshFile)
      s.Fail("motion", "only a mesh surface takes a motion (a grid surface moves as its [field] does)");
    const int role = s.Choice("role", {"rebound", "absorb", "target"}, 0);
    spec.behaviour.role = role == 0 ? SurfaceRole::kRebound : role == 1 ? SurfaceRole::kAbsorb : SurfaceRole::kTarget;
    if (spec.behaviour.role != SurfaceRole::kTarget) s.Forbid("target_ends", "only used with role = \"target\"");
    spec.behaviour.target_ends = s.Bool("target_ends", true);
    if (spec.behaviour.role != SurfaceRole::kRebound) s.Forbid("rebound", "only used with role = \"rebound\"");
    else spec.behaviour.rebound = ReadRebound(s);
    sc_.surface_specs.push_back(std::move(spec));
  }
  LoadedFacility loaded = LoadFacility(sc_.surface_specs, sc_.field_spec.get(), sc_.motions, field_motion_);
  sc_.facility = std::move(loaded.facility);
  sc_.warnings.insert(sc_.warnings.end(), loaded.warnings.begin(), loaded.warnings.end());
}

// [surfaces.rebound]: the rebound model of one surface (default: generic, e = 0.5).
ReboundModel CaseParser::ReadRebound(const Section& surface) {
  const toml::table* t = surface.Table("rebound");
  const toml::table empty;
  const Section s(src_, t ? *t : empty, surface.Key("rebound"),
                  {"model", "e", "tangential", "e_t", "mu", "v_rest", "rates", "rate_scale", "body_modulus",
                   "body_poisson", "body_density", "surface_modulus", "surface_poisson", "yield_stress",
                   "yield_pressure"});
  ReboundOptions o;
  const int tang = s.Choice("tangential", {"keep", "restitution", "friction"}, 0);
  o.tangential.rule = tang == 0 ? TangentialRule::kKeep : tang == 1 ? TangentialRule::kRestitution : TangentialRule::kCoulomb;
  if (tang != 1) s.Forbid("e_t", "only used with tangential = \"restitution\"");
  if (tang != 2) s.Forbid("mu", "only used with tangential = \"friction\"");
  o.tangential.e_t = s.NonNegative("e_t", 1.0);
  o.tangential.mu = s.NonNegative("mu", 0.0);
  o.v_rest_m_s = NonNegativeIn(s, "v_rest", 0.05, u_.velocity);
  const int rates = s.Choice("rates", {"keep", "zero", "scale"}, 0);
  o.rates.rule = rates == 0 ? RateRule::kKeep : rates == 1 ? RateRule::kZero : RateRule::kScale;
  if (rates != 2) s.Forbid("rate_scale", "only used with rates = \"scale\"");
  o.rates.factor = s.Number("rate_scale", 1.0);
  const bool thornton = s.Choice("model", {"generic", "thornton"}, 0) == 1;
  const std::vector<std::string> materials = {"body_modulus", "body_poisson", "body_density", "surface_modulus",
                                              "surface_poisson", "yield_stress", "yield_pressure"};
  try {
    if (!thornton) {
      for (const std::string& k : materials) s.Forbid(k, "only used with model = \"thornton\"");
      return MakeGenericRebound(s.Number("e", 0.5), o);
    }
    s.Forbid("e", "not used with model = \"thornton\" (e follows from the materials and the impact speed)");
    ThorntonMaterials m;
    for (const char* k : {"body_modulus", "body_poisson", "body_density", "surface_modulus", "surface_poisson"}) s.Require(k);
    if (s.Has("yield_stress") == s.Has("yield_pressure")) s.FailTable("expected one of yield_stress, yield_pressure [Pa]");
    m.E_body_Pa = u_.pressure * s.Positive("body_modulus", 0.0);
    m.nu_body = s.Number("body_poisson", 0.3);
    m.rho_body_kg_m3 = u_.density * s.Positive("body_density", 0.0);
    m.E_surface_Pa = u_.pressure * s.Positive("surface_modulus", 0.0);
    m.nu_surface = s.Number("surface_poisson", 0.3);
    if (s.Has("yield_stress")) m.yield_stress_Pa = u_.pressure * s.Positive("yield_stress", 0.0);
    if (s.Has("yield_pressure")) m.p_y_Pa = u_.pressure * s.Positive("yield_pressure", 0.0);
    return MakeThorntonRebound(m, o);
  } catch (const std::invalid_argument& e) {
    s.FailTable(e.what());
  }
}

// [field]: a CFD flow field; loaded here so that its errors are load-time errors.
void CaseParser::ReadField(const Section& top) {
  const toml::table* t = top.Table("field");
  if (!t) return;
  const Section s(src_, *t, "field",
                  {"format", "grid", "solutions", "meta", "times", "length_unit", "origin", "layout", "reference",
                   "output", "case_name", "iterations", "pambient", "motion", "velocity_frame", "motion_blocks"});
  FieldSpec f;
  f.where = FileLoc{file_, s.TableLine()};
  // a CGNS grid tells what it is by itself; Plot3D and Loci files are named
  const bool cgns_grid = !s.Has("format") && s.String("grid") && IsCgnsFile(Resolve(*s.String("grid")).string());
  if (!cgns_grid) s.Require("format");
  f.format = cgns_grid ? FieldFormat::kCgns
                       : std::array{FieldFormat::kPlot3d, FieldFormat::kLoci, FieldFormat::kCgns}[static_cast<std::size_t>(
                             s.Choice("format", {"plot3d", "loci", "cgns"}, 0))];
  // grid units -> the case's length unit (m, or ft with units = "US") -> m
  f.length_unit_m = u_.length * s.Positive("length_unit", 1.0);
  f.origin_W = u_.length * s.Vector3("origin").value_or(Vec3d{0, 0, 0});
  if (const auto times = s.NumberArray("times")) f.times_s = *times;
  auto strings = [&](std::string_view key) {
    std::vector<std::string> out;
    const toml::node* n = s.Get(key);
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) s.Fail(key, std::string("expected an array of strings, got ") + Shown(*n));
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto* str = a->get(i)->as_string();
      if (!str) s.Fail(key, "element " + std::to_string(i + 1) + ": expected a string, got " + Shown(*a->get(i)));
      out.push_back(str->get());
    }
    return out;
  };
  if (f.format == FieldFormat::kPlot3d) {
    for (const char* k : {"output", "case_name", "iterations", "pambient"})
      s.Forbid(k, "only used with format = \"loci\"");
    if (const auto meta = s.String("meta")) {
      for (const char* k : {"grid", "solutions"}) s.Forbid(k, "not used with field.meta (the meta file lists the files)");
      f.meta = ExistingFile(s, "meta", *meta);
    } else {
      s.Require("grid");
      s.Require("solutions");
      f.grid = ExistingFile(s, "grid", *s.String("grid"));
      for (const std::string& q : strings("solutions")) f.solutions.push_back(ExistingFile(s, "solutions", q));
      if (f.solutions.empty()) s.Fail("solutions", "expected at least one Q file, got an empty array");
    }
    ReadPlot3dLayout(s, &f.hints);
    ReadReference(s, &f.reference);
  } else if (f.format == FieldFormat::kCgns) {
    for (const char* k : {"solutions", "meta", "layout"})
      s.Forbid(k, "not used with format = \"cgns\" (the file holds its grid, solutions and times)");
    for (const char* k : {"output", "case_name", "iterations", "pambient"})
      s.Forbid(k, "only used with format = \"loci\"");
    s.Require("grid");
    f.grid = ExistingFile(s, "grid", *s.String("grid"));
    // optional: converts nondimensional solutions without a ReferenceState of their own
    if (const toml::table* rt = s.Table("reference")) {
      // the file's ReferenceState says how its numbers scale, and its free-stream check runs on the zones' outer nodes
      for (const char* k : {"scaling", "allow_unnormalised", "freestream_box"})
        if (rt->contains(k))
          s.Fail("reference", std::string("field.reference.") + k +
                                  " is not used with format = \"cgns\" (the file's ReferenceState sets the scaling; the "
                                  "free-stream check uses each zone's outer nodes)");
      ReadReference(s, &f.reference);
      f.reference_given = true;
    }
  } else {
    for (const char* k : {"solutions", "meta", "layout", "reference"})
      s.Forbid(k, "only used with format = \"plot3d\"");
    s.Require("grid");
    s.Require("output");
    f.grid = ExistingFile(s, "grid", *s.String("grid"));
    f.output_dir = Resolve(*s.String("output")).string();
    sc_.inputs.push_back(f.output_dir);
    std::error_code ec;
    if (!fs::is_directory(f.output_dir, ec)) s.Fail("output", "directory " + Quoted(f.output_dir) + " not found");
    f.case_name = s.String("case_name").value_or("");
    f.iterations = strings("iterations");
    if (s.Has("pambient")) f.pambient_Pa = u_.pressure * s.Positive("pambient", 0.0);
  }
  f.motion = MotionKey(s, "motion");
  f.velocity_frame = s.Choice("velocity_frame", {"world", "grid"}, 0) == 1 ? GasVelocityFrame::kGrid
                                                                           : GasVelocityFrame::kWorld;
  if (const auto blocks = s.NumberArray("motion_blocks")) {
    if (f.format != FieldFormat::kPlot3d) s.Fail("motion_blocks", "only used with format = \"plot3d\"");
    if (f.motion < 0) s.Fail("motion_blocks", "give field.motion too (the motion the blocks move with)");
    for (double b : *blocks) {
      if (!(b >= 1 && b == std::floor(b) && b <= 1e6)) s.Fail("motion_blocks", "expected block numbers >= 1, got " + Num(b));
      f.motion_blocks.push_back(static_cast<int>(b) - 1);
    }
  }
  LoadedField loaded = LoadField(f, sc_.motions);
  field_motion_ = loaded.motion;
  sc_.field = std::move(loaded.field);
  sc_.warnings.insert(sc_.warnings.end(), loaded.warnings.begin(), loaded.warnings.end());
  sc_.field_spec = std::make_shared<const FieldSpec>(std::move(f));
}

// [field.layout]: Plot3D layout hints (any subset; the rest is detected).
void CaseParser::ReadPlot3dLayout(const Section& field, Plot3dHints* h) {
  const toml::table* t = field.Table("layout");
  if (!t) return;
  const Section s(src_, *t, "field.layout",
                  {"encoding", "byte_order", "record_markers", "multi_grid", "dims", "precision", "iblank", "records"});
  if (s.Has("encoding"))
    h->encoding = std::array{Plot3dEncoding::kFortran, Plot3dEncoding::kC, Plot3dEncoding::kAscii}[static_cast<std::size_t>(
        s.Choice("encoding", {"fortran", "c", "ascii"}, 0))];
  if (s.Has("byte_order")) h->byte_order = s.Choice("byte_order", {"little", "big"}, 0) == 0 ? ByteOrder::kLittle : ByteOrder::kBig;
  if (const auto m = s.Integer("record_markers")) {
    if (*m != 4 && *m != 8) s.Fail("record_markers", "expected 4 or 8 (bytes), got " + std::to_string(*m));
    h->marker_bytes = static_cast<int>(*m);
  }
  if (s.Has("multi_grid")) h->multi = s.Bool("multi_grid", true);
  if (const auto d = s.Integer("dims")) {
    if (*d != 2 && *d != 3) s.Fail("dims", "expected 2 or 3, got " + std::to_string(*d));
    h->ndim = static_cast<int>(*d);
  }
  if (const auto p = s.Integer("precision")) {
    if (*p != 32 && *p != 64) s.Fail("precision", "expected 32 or 64 (bits), got " + std::to_string(*p));
    h->real_bytes = static_cast<int>(*p / 8);
  }
  if (s.Has("iblank")) h->iblank = s.Bool("iblank", false);
  if (s.Has("records")) h->planes = s.Choice("records", {"whole", "planes"}, 0) == 1;
}

// [field.reference]: the free-stream state that scales a nondimensional Q.
void CaseParser::ReadReference(const Section& field, ReferenceState* r) {
  const toml::table* t = field.Table("reference");
  if (!t) field.FailTable("missing [field.reference]: the free-stream state that scales the Q files "
                          "(two of pressure, temperature, density, speed_of_sound)");
  const Section s(src_, *t, "field.reference",
                  {"pressure", "temperature", "density", "speed_of_sound", "gamma", "gas_constant", "mach",
                   "scaling", "allow_unnormalised", "freestream_box"});
  r->gamma = s.Positive("gamma", 1.4);
  if (!(r->gamma > 1.0)) s.Fail("gamma", "expected a ratio of specific heats > 1, got " + Num(r->gamma));
  // R in J/(kg K), or ft lbf/(slug R) = ft^2/(s^2 R) with units = "US"
  r->R_JpkgK = PositiveIn(s, "gas_constant", 287.05, u_.velocity * u_.velocity / u_.temperature);
  int given = 0;
  auto opt = [&](const char* key, double* dst, double unit) {
    if (!s.Has(key)) return;
    *dst = unit * s.Positive(key, 0.0);
    ++given;
  };
  opt("pressure", &r->p_inf_Pa, u_.pressure);
  opt("temperature", &r->T_inf_K, u_.temperature);
  opt("density", &r->rho_inf_kgpm3, u_.density);
  opt("speed_of_sound", &r->a_inf_mps, u_.velocity);
  if (given != 2)
    s.FailTable("expected exactly two of pressure, temperature, density, speed_of_sound, got " + std::to_string(given));
  if (s.Has("mach")) r->mach_inf = s.Positive("mach", 0.0);
  r->scaling = s.Choice("scaling", {"speed_of_sound", "freestream_velocity"}, 0) == 0 ? QScaling::kSpeedOfSound
                                                                                    : QScaling::kFreeStreamVelocity;
  if (r->scaling == QScaling::kFreeStreamVelocity && !s.Has("mach"))
    s.FailTable("scaling = \"freestream_velocity\" needs mach (U_inf = M a_inf)");
  r->allow_unnormalised = s.Bool("allow_unnormalised", false);
  ReadFreeStreamBox(s, r);
}

// field.reference.freestream_box: where the free-stream check takes its
// medians instead of the outer faces; in grid units, as the grid file holds
// them (length_unit and origin are not applied). A box holding no valid grid
// point is an error when the field is loaded (CheckFreeStreamBox).
void CaseParser::ReadFreeStreamBox(const Section& s, ReferenceState* r) {
  const char* key = "freestream_box";
  const std::optional<std::vector<Vec3d>> corners =
      s.Vector3Rows(key, 2, "expected two corners [[x0, y0, z0], [x1, y1, z1]] in grid units");
  if (!corners) return;
  FreeStreamBox box;
  box.lo_grid = (*corners)[0];
  box.hi_grid = (*corners)[1];
  // a flat box is allowed: a plane of grid points in the free stream
  const std::string why = BoxCornersOutOfOrder(box.lo_grid, box.hi_grid, true);
  if (!why.empty()) s.Fail(key, "expected the first corner <= the second in every component, but " + why);
  box.where = FileLoc{file_, s.Line(key)};
  box.name = s.Key(key);
  r->freestream_box = std::move(box);
}

}  // namespace dtraj::case_io
