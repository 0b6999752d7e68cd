// A CgnsField as bytes and back (io/cgns_file.hpp ToBytes, FromBytes): how a
// read done in a child process reaches the caller. Native byte order and
// sizes (both ends are the same binary); every length is checked against the
// bytes left, so a short buffer is an error, not an overrun.
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "io/cgns_file.hpp"

namespace dtraj::cgns {

namespace {

class Out {
 public:
  explicit Out(std::string* b) : b_(b) {}
  template <class T>
  void Pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    b_->append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void Str(const std::string& s) {
    Pod(static_cast<std::uint64_t>(s.size()));
    b_->append(s);
  }
  template <class T>
  void Vec(const std::vector<T>& v) {
    Pod(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) b_->append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void Strs(const std::vector<std::string>& v) {
    Pod(static_cast<std::uint64_t>(v.size()));
    for (const std::string& s : v) Str(s);
  }

 private:
  std::string* b_;
};

class In {
 public:
  In(const char* p, std::size_t n) : p_(p), left_(n) {}
  template <class T>
  void Pod(T* v) {
    static_assert(std::is_trivially_copyable_v<T>);
    Take(v, sizeof(T));
  }
  std::size_t Count(std::size_t element) {
    std::uint64_t n = 0;
    Pod(&n);
    if (element > 0 && n > left_ / element) throw std::runtime_error("CGNS transfer: a length past the end");
    return static_cast<std::size_t>(n);
  }
  void Str(std::string* s) {
    s->resize(Count(1));
    Take(s->data(), s->size());
  }
  template <class T>
  void Vec(std::vector<T>* v) {
    v->resize(Count(sizeof(T)));
    Take(v->data(), v->size() * sizeof(T));
  }
  void Strs(std::vector<std::string>* v) {
    v->resize(Count(sizeof(std::uint64_t)));
    for (std::string& s : *v) Str(&s);
  }
  bool done() const { return left_ == 0; }

 private:
  void Take(void* dst, std::size_t n) {
    if (n > left_) throw std::runtime_error("CGNS transfer: the bytes end early");
    if (n) std::memcpy(dst, p_, n);
    p_ += n, left_ -= n;
  }
  const char* p_;
  std::size_t left_;
};

}  // namespace

std::string ToBytes(const CgnsField& f) {
  std::string b;
  Out o(&b);
  o.Str(f.path), o.Str(f.storage), o.Pod(f.version), o.Str(f.base);
  o.Pod(f.cell_dim), o.Pod(f.phys_dim), o.Pod(f.num_bases);
  o.Vec(f.times_s), o.Pod(f.nondimensional), o.Pod(f.gamma), o.Pod(f.R_JpkgK);
  o.Strs(f.variables), o.Strs(f.warnings);
  o.Pod(static_cast<std::uint64_t>(f.zones.size()));
  for (const CgnsZone& z : f.zones) {
    o.Str(z.name), o.Pod(z.kind), o.Pod(z.num_nodes), o.Pod(z.num_cells);
    const StructuredBlock& k = z.block;
    o.Pod(k.ni), o.Pod(k.nj), o.Pod(k.nk), o.Pod(k.planar), o.Vec(k.p_W), o.Vec(k.iblank);
    const PolyMesh& m = z.mesh;
    o.Vec(m.p_W), o.Vec(m.face_offsets), o.Vec(m.face_nodes), o.Vec(m.face_cl), o.Vec(m.face_cr), o.Pod(m.num_cells);
    o.Pod(z.untagged_tag), o.Pod(z.untagged_faces), o.Vec(z.node_iblank);
    o.Pod(static_cast<std::uint64_t>(z.sections.size()));
    for (const CgnsSection& s : z.sections)
      o.Str(s.name), o.Str(s.type), o.Pod(s.first), o.Pod(s.last), o.Pod(s.boundary), o.Pod(s.offsets);
    o.Pod(z.num_tet), o.Pod(z.num_pyramid), o.Pod(z.num_prism), o.Pod(z.num_hex), o.Pod(z.num_polyhedra);
    o.Pod(static_cast<std::uint64_t>(z.boundaries.size()));
    for (const CgnsBoundary& c : z.boundaries)
      o.Str(c.name), o.Str(c.family), o.Str(c.type), o.Pod(c.num_faces), o.Pod(c.tag), o.Pod(c.lo), o.Pod(c.hi);
    o.Pod(static_cast<std::uint64_t>(z.gas.size()));
    for (const NodalGas& g : z.gas) {
      for (const auto* v : {&g.rho_kgpm3, &g.p_Pa, &g.T_K, &g.a_mps, &g.vx_mps, &g.vy_mps, &g.vz_mps}) o.Vec(*v);
    }
    o.Strs(z.solution_names);
    o.Pod(static_cast<std::uint64_t>(z.p_snapshots.size()));
    for (const std::vector<Vec3d>& p : z.p_snapshots) o.Vec(p);
  }
  return b;
}

CgnsField FromBytes(const std::string& bytes) {
  CgnsField f;
  In i(bytes.data(), bytes.size());
  i.Str(&f.path), i.Str(&f.storage), i.Pod(&f.version), i.Str(&f.base);
  i.Pod(&f.cell_dim), i.Pod(&f.phys_dim), i.Pod(&f.num_bases);
  i.Vec(&f.times_s), i.Pod(&f.nondimensional), i.Pod(&f.gamma), i.Pod(&f.R_JpkgK);
  i.Strs(&f.variables), i.Strs(&f.warnings);
  f.zones.resize(i.Count(1));
  for (CgnsZone& z : f.zones) {
    i.Str(&z.name), i.Pod(&z.kind), i.Pod(&z.num_nodes), i.Pod(&z.num_cells);
    StructuredBlock& k = z.block;
    i.Pod(&k.ni), i.Pod(&k.nj), i.Pod(&k.nk), i.Pod(&k.planar), i.Vec(&k.p_W), i.Vec(&k.iblank);
    PolyMesh& m = z.mesh;
    i.Vec(&m.p_W), i.Vec(&m.face_offsets), i.Vec(&m.face_nodes), i.Vec(&m.face_cl), i.Vec(&m.face_cr), i.Pod(&m.num_cells);
    i.Pod(&z.untagged_tag), i.Pod(&z.untagged_faces), i.Vec(&z.node_iblank);
    z.sections.resize(i.Count(1));
    for (CgnsSection& s : z.sections)
      i.Str(&s.name), i.Str(&s.type), i.Pod(&s.first), i.Pod(&s.last), i.Pod(&s.boundary), i.Pod(&s.offsets);
    i.Pod(&z.num_tet), i.Pod(&z.num_pyramid), i.Pod(&z.num_prism), i.Pod(&z.num_hex), i.Pod(&z.num_polyhedra);
    z.boundaries.resize(i.Count(1));
    for (CgnsBoundary& c : z.boundaries)
      i.Str(&c.name), i.Str(&c.family), i.Str(&c.type), i.Pod(&c.num_faces), i.Pod(&c.tag), i.Pod(&c.lo), i.Pod(&c.hi);
    z.gas.resize(i.Count(1));
    for (NodalGas& g : z.gas)
      for (auto* v : {&g.rho_kgpm3, &g.p_Pa, &g.T_K, &g.a_mps, &g.vx_mps, &g.vy_mps, &g.vz_mps}) i.Vec(v);
    i.Strs(&z.solution_names);
    z.p_snapshots.resize(i.Count(1));
    for (std::vector<Vec3d>& p : z.p_snapshots) i.Vec(&p);
  }
  if (!i.done()) throw std::runtime_error("CGNS transfer: bytes left over");
  return f;
}

}  // namespace dtraj::cgns
