// Unstructured CGNS zones (docs/field_formats.md §3): the element sections
// and ZoneBC patches of a zone as the face mesh of geometry/cell_faces.hpp.
//
// Volume elements of every order become cells by their corners (CGNS lists a
// higher-order element's corners first, in the linear element's order),
// NFACE_n polyhedra cells by their NGON_n faces; 2D elements (and NGON_n
// faces) are the faces BC patches name by element id.
//
// Storage layouts: CGNS 4 stores MIXED, NGON_n and NFACE_n as connectivity
// plus ElementStartOffset; CGNS 3 interleaved a count (NGON_n, NFACE_n) or
// the type (MIXED) before each element, with no offsets. The 3.4 library
// converts an old-layout section in memory only when the file's version is
// below 3.4; files labelled 3.4 exist in both layouts and it passes the old
// one through unconverted (and leaves the offsets unset). So a section with
// no ElementStartOffset node is read here, raw, through the library's own
// node I/O (cgio) and converted, whatever the version says.
#include <cgns_io.h>

#include <algorithm>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/cell_faces.hpp"
#include "io/cgns_file.hpp"

namespace dtraj::cgns {

namespace {

using ET = CGNS_ENUMT(ElementType_t);

// What an element type is to the mesh.
struct Kind {
  enum Role { kUnsupported, kIgnored, kCell, kFace } role = kUnsupported;
  CellShape shape = CellShape::kHexa;  // kCell
  int corners = 0;                      // kCell, kFace
};

Kind KindOf(int type) {
  switch (static_cast<ET>(type)) {
    // points and edges bound no cell and no face: listed, not used
    case CGNS_ENUMV(NODE): case CGNS_ENUMV(BAR_2): case CGNS_ENUMV(BAR_3): case CGNS_ENUMV(BAR_4):
    case CGNS_ENUMV(BAR_5):
      return {Kind::kIgnored};
    case CGNS_ENUMV(TRI_3): case CGNS_ENUMV(TRI_6): case CGNS_ENUMV(TRI_9): case CGNS_ENUMV(TRI_10):
    case CGNS_ENUMV(TRI_12): case CGNS_ENUMV(TRI_15):
      return {Kind::kFace, CellShape::kHexa, 3};
    case CGNS_ENUMV(QUAD_4): case CGNS_ENUMV(QUAD_8): case CGNS_ENUMV(QUAD_9): case CGNS_ENUMV(QUAD_12):
    case CGNS_ENUMV(QUAD_16): case CGNS_ENUMV(QUAD_P4_16): case CGNS_ENUMV(QUAD_25):
      return {Kind::kFace, CellShape::kHexa, 4};
    case CGNS_ENUMV(TETRA_4): case CGNS_ENUMV(TETRA_10): case CGNS_ENUMV(TETRA_16): case CGNS_ENUMV(TETRA_20):
    case CGNS_ENUMV(TETRA_22): case CGNS_ENUMV(TETRA_34): case CGNS_ENUMV(TETRA_35):
      return {Kind::kCell, CellShape::kTetra, 4};
    case CGNS_ENUMV(PYRA_5): case CGNS_ENUMV(PYRA_13): case CGNS_ENUMV(PYRA_14): case CGNS_ENUMV(PYRA_21):
    case CGNS_ENUMV(PYRA_29): case CGNS_ENUMV(PYRA_30): case CGNS_ENUMV(PYRA_P4_29): case CGNS_ENUMV(PYRA_50):
    case CGNS_ENUMV(PYRA_55):
      return {Kind::kCell, CellShape::kPyramid, 5};
    case CGNS_ENUMV(PENTA_6): case CGNS_ENUMV(PENTA_15): case CGNS_ENUMV(PENTA_18): case CGNS_ENUMV(PENTA_24):
    case CGNS_ENUMV(PENTA_38): case CGNS_ENUMV(PENTA_40): case CGNS_ENUMV(PENTA_33): case CGNS_ENUMV(PENTA_66):
    case CGNS_ENUMV(PENTA_75):
      return {Kind::kCell, CellShape::kPrism, 6};
    case CGNS_ENUMV(HEXA_8): case CGNS_ENUMV(HEXA_20): case CGNS_ENUMV(HEXA_27): case CGNS_ENUMV(HEXA_32):
    case CGNS_ENUMV(HEXA_56): case CGNS_ENUMV(HEXA_64): case CGNS_ENUMV(HEXA_44): case CGNS_ENUMV(HEXA_98):
    case CGNS_ENUMV(HEXA_125):
      return {Kind::kCell, CellShape::kHexa, 8};
    default:
      return {};
  }
}

std::string TypeName(int type) {
  if (type >= 0 && type < NofValidElementTypes) return ElementTypeName[type];
  return "element type " + std::to_string(type);
}

// Nodes of a fixed-size type (0 for MIXED, NGON_n, NFACE_n and unknown types).
int NodesOf(int type) {
  int npe = 0;
  if (type < 0 || type >= NofValidElementTypes || cg_npe(static_cast<ET>(type), &npe) != CG_OK) return 0;
  return npe;
}

bool IsPoly(int type) {
  return type == CGNS_ENUMV(MIXED) || type == CGNS_ENUMV(NGON_n) || type == CGNS_ENUMV(NFACE_n);
}

// One section as read: its elements' entries in the CGNS 4 layout (MIXED:
// the type, then the nodes; NGON_n: nodes; NFACE_n: signed faces).
struct Section {
  std::string name, where;
  int type = 0;
  std::int64_t first = 0, last = 0;
  std::vector<std::int64_t> data;
  std::vector<std::int64_t> offsets;  // count + 1
  std::vector<std::int64_t> face;     // each element's index into the face list, or -1
  std::int64_t count() const { return last - first + 1; }
};

// The section's Elements_t node through the library's node I/O.
class RawNodes {
 public:
  RawNodes(const File& file, const std::string& base, const std::string& zone, const std::string& where)
      : file_(file), where_(where) {
    file.Check(cg_get_cgio(file.fn(), &cgio_), where, "the file's node handle");
    double root = 0;
    file.Check(cg_root_id(file.fn(), &root), where, "the file's root node");
    if (cgio_get_node_id(cgio_, root, ("/" + base + "/" + zone).c_str(), &zone_) != 0)
      Fail(where, "the zone's node");
  }
  // The child `child` of section `section`; false when there is none.
  bool Child(const std::string& section, const char* child, double* id) const {
    double sec = 0;
    if (cgio_get_node_id(cgio_, zone_, section.c_str(), &sec) != 0) Fail(where_, "section node '" + section + "'");
    return cgio_get_node_id(cgio_, sec, child, id) == 0;
  }
  // A one-dimensional integer array as 64-bit values.
  std::vector<std::int64_t> ReadInts(double id, const std::string& where, const char* what) const {
    int ndims = 0;
    cgsize_t dims[CGIO_MAX_DIMENSIONS] = {};
    char type[CGIO_MAX_DATATYPE_LENGTH + 1] = {};
    if (cgio_get_data_type(cgio_, id, type) != 0 || cgio_get_dimensions(cgio_, id, &ndims, dims) != 0)
      Fail(where, std::string("the size of ") + what);
    const std::string t(type);
    if (t != "I4" && t != "I8") file_.Fail(where, std::string(what) + " holds " + t + " values, expected I4 or I8");
    std::int64_t n = 1;
    for (int k = 0; k < ndims; ++k) n *= dims[k];
    if (ndims == 0) n = 0;
    // read as stored: ADF files cannot convert types on read
    std::vector<std::int64_t> v(static_cast<std::size_t>(n));
    if (n > 0 && t == "I8" && cgio_read_all_data(cgio_, id, v.data()) != 0) Fail(where, std::string("reading ") + what);
    if (n > 0 && t == "I4") {
      std::vector<std::int32_t> v32(static_cast<std::size_t>(n));
      if (cgio_read_all_data(cgio_, id, v32.data()) != 0) Fail(where, std::string("reading ") + what);
      v.assign(v32.begin(), v32.end());
    }
    return v;
  }

 private:
  [[noreturn]] void Fail(const std::string& where, const std::string& what) const {
    char msg[CGIO_MAX_ERROR_LENGTH + 1] = {};
    cgio_error_message(msg);
    file_.Fail(where, what + " (" + Printable(msg) + ")");
  }
  const File& file_;
  std::string where_;
  int cgio_ = -1;
  double zone_ = 0;
};

// CGNS 3 layout -> CGNS 4: splits the interleaved stream of a MIXED
// (type first), NGON_n or NFACE_n (count first) section into entries and
// offsets.
void SplitInterleaved(const File& file, Section* s, const std::vector<std::int64_t>& raw) {
  std::size_t pos = 0;
  s->offsets.assign(1, 0);
  s->data.clear();
  const bool mixed = s->type == CGNS_ENUMV(MIXED);
  for (std::int64_t e = s->first; e <= s->last; ++e) {
    const std::string at = s->where + ", element " + std::to_string(e);
    if (pos >= raw.size())
      file.Fail(at, "the ElementConnectivity (" + std::to_string(raw.size()) + " values, no ElementStartOffset) ends "
                    "before this element: truncated");
    const std::int64_t head = raw[pos++];
    std::int64_t n = head;
    if (mixed) {
      n = NodesOf(static_cast<int>(head));
      if (head < 0 || head >= NofValidElementTypes || n <= 0)
        file.Fail(at, "unsupported element type " + std::to_string(head) + " in a MIXED section");
      s->data.push_back(head);
    } else if (n < 1) {
      file.Fail(at, "count " + std::to_string(n) + ", expected >= 1");
    }
    if (static_cast<std::int64_t>(raw.size() - pos) < n)
      file.Fail(at, "needs " + std::to_string(n) + " values but the ElementConnectivity has " +
                        std::to_string(raw.size() - pos) + " left: truncated");
    s->data.insert(s->data.end(), raw.begin() + static_cast<std::ptrdiff_t>(pos),
                   raw.begin() + static_cast<std::ptrdiff_t>(pos) + n);
    pos += static_cast<std::size_t>(n);
    s->offsets.push_back(static_cast<std::int64_t>(s->data.size()));
  }
  if (pos != raw.size())
    file.Fail(s->where, "ElementConnectivity has " + std::to_string(raw.size()) + " values, the " +
                            std::to_string(s->count()) + " elements use " + std::to_string(pos));
}

Section ReadSection(const File& file, int B, int Z, int S, const RawNodes& raw, const std::string& where,
                    CgnsSection* info) {
  char name[33] = {};
  ET type{};
  cgsize_t first = 0, last = 0;
  int nbndry = 0, parent = 0;
  file.Check(cg_section_read(file.fn(), B, Z, S, name, &type, &first, &last, &nbndry, &parent),
             where + ", section " + std::to_string(S), "reading the section");
  Section s;
  s.name = name;
  s.type = type;
  s.first = first, s.last = last;
  s.where = where + ", section '" + Printable(s.name) + "'";
  info->name = s.name;
  info->type = TypeName(type);
  info->first = first, info->last = last;
  if (first < 1 || last < first)
    file.Fail(s.where, "ElementRange " + std::to_string(first) + ".." + std::to_string(last) +
                           ", expected 1 <= first <= last");
  const std::size_t count = static_cast<std::size_t>(s.count());
  if (!IsPoly(type)) {
    const Kind k = KindOf(type);
    if (k.role == Kind::kUnsupported) file.Fail(s.where, "unsupported element type " + TypeName(type));
    const int npe = NodesOf(type);
    cgsize_t size = 0;
    file.Check(cg_ElementDataSize(file.fn(), B, Z, S, &size), s.where, "the size of the ElementConnectivity");
    if (static_cast<std::int64_t>(size) != static_cast<std::int64_t>(count) * npe)
      file.Fail(s.where, "ElementConnectivity has " + std::to_string(size) + " values, expected " +
                             std::to_string(count) + " " + TypeName(type) + " x " + std::to_string(npe) + " = " +
                             std::to_string(static_cast<std::int64_t>(count) * npe) +
                             (size < static_cast<std::int64_t>(count) * npe ? ": truncated" : ""));
    std::vector<cgsize_t> conn(static_cast<std::size_t>(size));
    if (size > 0) file.Check(cg_elements_read(file.fn(), B, Z, S, conn.data(), nullptr), s.where, "reading the elements");
    s.data.assign(conn.begin(), conn.end());
    s.offsets.resize(count + 1);
    for (std::size_t e = 0; e <= count; ++e) s.offsets[e] = static_cast<std::int64_t>(e) * npe;
    info->boundary = k.role == Kind::kFace;
    return s;
  }
  double eso = 0;
  info->offsets = raw.Child(s.name, "ElementStartOffset", &eso);
  if (info->offsets) {
    cgsize_t size = 0;
    file.Check(cg_ElementDataSize(file.fn(), B, Z, S, &size), s.where, "the size of the ElementConnectivity");
    const std::vector<std::int64_t> off = raw.ReadInts(eso, s.where, "ElementStartOffset");
    if (off.size() != count + 1)
      file.Fail(s.where, "ElementStartOffset has " + std::to_string(off.size()) + " values, expected " +
                             std::to_string(count + 1) + " (elements + 1)");
    for (std::size_t e = 0; e < count; ++e)
      if (off[e + 1] < off[e])
        file.Fail(s.where + ", element " + std::to_string(s.first + static_cast<std::int64_t>(e)),
                  "ElementStartOffset decreases (" + std::to_string(off[e]) + ", then " + std::to_string(off[e + 1]) +
                      ")");
    if (off[0] != 0 || off[count] != size)
      file.Fail(s.where, "ElementStartOffset runs from " + std::to_string(off[0]) + " to " +
                             std::to_string(off[count]) + ", expected 0 to " + std::to_string(size) +
                             " (the ElementConnectivity's size)" + (off[count] > size ? ": truncated" : ""));
    std::vector<cgsize_t> conn(static_cast<std::size_t>(size));
    std::vector<cgsize_t> conn_off(count + 1);
    file.Check(cg_poly_elements_read(file.fn(), B, Z, S, conn.data(), conn_off.data(), nullptr), s.where,
               "reading the elements");
    s.data.assign(conn.begin(), conn.end());
    s.offsets = off;
  } else {
    double ec = 0;
    if (!raw.Child(s.name, "ElementConnectivity", &ec)) file.Fail(s.where, "no ElementConnectivity");
    SplitInterleaved(file, &s, raw.ReadInts(ec, s.where, "ElementConnectivity"));
  }
  bool all_faces = true;
  for (std::size_t e = 0; e < count && type == CGNS_ENUMV(MIXED); ++e)
    all_faces = all_faces && KindOf(static_cast<int>(s.data[static_cast<std::size_t>(s.offsets[e])])).role == Kind::kFace;
  info->boundary = type == CGNS_ENUMV(MIXED) && all_faces;
  return s;
}

// Node id `v` (1-based) of element `e` as 0-based, range-checked.
std::int32_t Node(const File& file, const Section& s, std::int64_t e, std::int64_t v, std::size_t num_nodes) {
  if (v < 1 || v > static_cast<std::int64_t>(num_nodes))
    file.Fail(s.where + ", element " + std::to_string(e),
              "node " + std::to_string(v) + " is out of range (1.." + std::to_string(num_nodes) + ")");
  return static_cast<std::int32_t>(v - 1);
}

// A cell, by element id (the mesh's cells are in element id order).
struct CellRef {
  std::int64_t id;
  std::size_t section, element;
};

// The section holding element `id` (sections sorted by first), or nullptr.
const Section* Holding(const std::vector<Section>& sections, std::int64_t id) {
  auto it = std::upper_bound(sections.begin(), sections.end(), id,
                             [](std::int64_t v, const Section& s) { return v < s.first; });
  if (it == sections.begin()) return nullptr;
  --it;
  return id <= it->last ? &*it : nullptr;
}

std::string FamilyOf(const File& file, int B, int Z, int BC, const std::string& where) {
  file.Check(cg_goto(file.fn(), B, "Zone_t", Z, "ZoneBC_t", 1, "BC_t", BC, "end"), where, "the BC_t node");
  char family[CGIO_MAX_NAME_LENGTH + 1] = {};
  const int ier = cg_famname_read(family);
  if (ier == CG_NODE_NOT_FOUND) return "";
  file.Check(ier, where, "its FamilyName");
  return family;
}

}  // namespace

void ReadUnstructuredZone(const File& file, int B, int Z, const std::string& where, CgnsZone* zone) {
  const std::size_t num_nodes = zone->mesh.p_W.size();
  char base_name[33] = {}, zone_name[33] = {};
  int cell_dim = 0, phys_dim = 0;
  cgsize_t size[3] = {};
  file.Check(cg_base_read(file.fn(), B, base_name, &cell_dim, &phys_dim), where, "reading the base");
  file.Check(cg_zone_read(file.fn(), B, Z, zone_name, size), where, "reading the zone");
  const RawNodes raw(file, base_name, zone_name, where);

  int ns = 0;
  file.Check(cg_nsections(file.fn(), B, Z, &ns), where, "the number of element sections");
  if (ns < 1) file.Fail(where, "an unstructured zone without element sections (Elements_t)");
  std::vector<Section> sections;
  zone->sections.clear();
  for (int S = 1; S <= ns; ++S) {
    zone->sections.emplace_back();
    sections.push_back(ReadSection(file, B, Z, S, raw, where, &zone->sections.back()));
  }
  std::sort(sections.begin(), sections.end(), [](const Section& a, const Section& b) { return a.first < b.first; });
  for (std::size_t k = 1; k < sections.size(); ++k)
    if (sections[k].first <= sections[k - 1].last)
      file.Fail(where, "sections '" + Printable(sections[k - 1].name) + "' (elements " +
                           std::to_string(sections[k - 1].first) + ".." + std::to_string(sections[k - 1].last) +
                           ") and '" + Printable(sections[k].name) + "' (" + std::to_string(sections[k].first) + ".." +
                           std::to_string(sections[k].last) + ") overlap");

  // faces (2D elements, NGON_n) and cells, each element checked
  CellFaceInput in;
  std::vector<CellRef> cells;
  std::vector<std::int32_t> nodes;
  zone->num_tet = zone->num_pyramid = zone->num_prism = zone->num_hex = zone->num_polyhedra = 0;
  for (std::size_t si = 0; si < sections.size(); ++si) {
    Section& s = sections[si];
    s.face.assign(static_cast<std::size_t>(s.count()), -1);
    for (std::size_t e = 0; e < static_cast<std::size_t>(s.count()); ++e) {
      const std::int64_t id = s.first + static_cast<std::int64_t>(e);
      const std::int64_t* p = s.data.data() + s.offsets[e];
      std::int64_t n = s.offsets[e + 1] - s.offsets[e];
      int type = s.type;
      if (type == CGNS_ENUMV(MIXED)) {
        type = n > 0 ? static_cast<int>(p[0]) : -1;
        const int npe = NodesOf(type);
        if (n == 0 || IsPoly(type) || KindOf(type).role == Kind::kUnsupported)
          file.Fail(s.where + ", element " + std::to_string(id),
                    "unsupported element type " + (n > 0 ? TypeName(type) : std::string("(none)")) + " in a MIXED section");
        if (n - 1 != npe)
          file.Fail(s.where + ", element " + std::to_string(id),
                    TypeName(type) + " with " + std::to_string(n - 1) + " nodes, expected " + std::to_string(npe));
        ++p, --n;
      }
      if (type == CGNS_ENUMV(NFACE_n)) {
        if (n < 4)
          file.Fail(s.where + ", element " + std::to_string(id),
                    "a polyhedron with " + std::to_string(n) + " faces, expected at least 4");
        cells.push_back({id, si, e});
        ++zone->num_polyhedra;
        continue;
      }
      nodes.clear();
      for (std::int64_t k = 0; k < n; ++k) nodes.push_back(Node(file, s, id, p[k], num_nodes));
      if (type == CGNS_ENUMV(NGON_n)) {
        if (n < 3)
          file.Fail(s.where + ", element " + std::to_string(id),
                    "a face with " + std::to_string(n) + " nodes, expected at least 3");
        s.face[e] = static_cast<std::int64_t>(in.polygons.size());
        in.polygons.Add(nodes, id);
        continue;
      }
      const Kind k = KindOf(type);
      if (k.role == Kind::kFace) {
        s.face[e] = static_cast<std::int64_t>(in.polygons.size());
        in.polygons.Add(std::span<const std::int32_t>(nodes.data(), static_cast<std::size_t>(k.corners)), id);
      } else if (k.role == Kind::kCell) {
        cells.push_back({id, si, e});
        std::int64_t* counter[] = {&zone->num_tet, &zone->num_pyramid, &zone->num_prism, &zone->num_hex};
        ++*counter[static_cast<int>(k.shape)];
      }
    }
  }
  if (cells.empty()) file.Fail(where, "no volume elements (cells) in the element sections");

  // cells in element id order (sections sorted, elements ascending within)
  std::vector<std::int64_t> entries;
  for (const CellRef& c : cells) {
    const Section& s = sections[c.section];
    const std::int64_t* p = s.data.data() + s.offsets[c.element];
    std::int64_t n = s.offsets[c.element + 1] - s.offsets[c.element];
    int type = s.type;
    if (type == CGNS_ENUMV(MIXED)) type = static_cast<int>(*p++), --n;
    entries.clear();
    if (type == CGNS_ENUMV(NFACE_n)) {
      for (std::int64_t k = 0; k < n; ++k) {
        const std::int64_t f = p[k] < 0 ? -p[k] : p[k];
        const Section* fs = Holding(sections, f);
        const std::int64_t polygon = fs ? fs->face[static_cast<std::size_t>(f - fs->first)] : -1;
        if (polygon < 0 || fs->type != CGNS_ENUMV(NGON_n))
          file.Fail(s.where + ", element " + std::to_string(c.id),
                    "face " + std::to_string(p[k]) + " is not an NGON_n element" +
                        (fs ? " (it is in section '" + Printable(fs->name) + "', " + TypeName(fs->type) + ")"
                            : " (no section holds it)"));
        entries.push_back(p[k] < 0 ? -(polygon + 1) : polygon + 1);
      }
      in.AddCell(CellShape::kPolyhedron, entries, c.id);
      continue;
    }
    const Kind k = KindOf(type);
    for (int j = 0; j < k.corners; ++j) entries.push_back(p[j] - 1);  // range-checked above
    in.AddCell(k.shape, entries, c.id);
  }

  // ZoneBC patches: tag k + 1 for BC_t k
  int nb = 0;
  file.Check(cg_nbocos(file.fn(), B, Z, &nb), where, "the number of ZoneBC patches");
  zone->boundaries.clear();
  for (int BC = 1; BC <= nb; ++BC) {
    char name[33] = {};
    CGNS_ENUMT(BCType_t) bctype{};
    CGNS_ENUMT(PointSetType_t) ptset{};
    cgsize_t npnts = 0, normal_list_size = 0;
    int normal_index[3] = {}, ndataset = 0;
    CGNS_ENUMT(DataType_t) normal_type{};
    const std::string at0 = where + ", BC " + std::to_string(BC);
    file.Check(cg_boco_info(file.fn(), B, Z, BC, name, &bctype, &ptset, &npnts, normal_index, &normal_list_size,
                            &normal_type, &ndataset),
               at0, "reading the boundary condition");
    const std::string at = where + ", BC '" + Printable(name) + "'";
    CGNS_ENUMT(GridLocation_t) location{};
    file.Check(cg_boco_gridlocation_read(file.fn(), B, Z, BC, &location), at, "its GridLocation");
    CgnsBoundary b;
    b.name = name;
    b.type = bctype >= 0 && bctype < NofValidBCTypes ? BCTypeName[bctype] : "BCType " + std::to_string(bctype);
    b.family = FamilyOf(file, B, Z, BC, at);
    b.tag = BC;
    in.patch_names.push_back(b.name);
    if (ptset != CGNS_ENUMV(PointRange) && ptset != CGNS_ENUMV(PointList))
      file.Fail(at, std::string("point set ") + (ptset >= 0 && ptset < NofValidPointSetTypes ? PointSetTypeName[ptset] : "?") +
                        ", expected PointRange, PointList, ElementRange or ElementList");
    if (location != CGNS_ENUMV(Vertex) && location != CGNS_ENUMV(FaceCenter))
      file.Fail(at, std::string("GridLocation ") + GridLocationName[location] +
                        ", expected Vertex or FaceCenter in an unstructured zone");
    if (ptset == CGNS_ENUMV(PointRange) && npnts != 2)
      file.Fail(at, "PointRange with " + std::to_string(npnts) + " values, expected 2");
    // the ids a patch can name (nodes, or elements): a damaged count is refused before anything is allocated for it
    std::int64_t max_id = static_cast<std::int64_t>(zone->num_nodes);
    if (location != CGNS_ENUMV(Vertex)) {
      max_id = 0;
      for (const CgnsSection& sec : zone->sections) max_id = std::max(max_id, sec.last);
    }
    if (ptset == CGNS_ENUMV(PointList) && npnts > max_id)
      file.Fail(at, "PointList of " + std::to_string(npnts) + " ids, more than the zone's " + std::to_string(max_id));
    std::vector<cgsize_t> pnts(static_cast<std::size_t>(std::max<cgsize_t>(npnts, 0)));
    if (npnts > 0) file.Check(cg_boco_read(file.fn(), B, Z, BC, pnts.data(), nullptr), at, "its point set");
    std::vector<std::int64_t> ids;
    if (ptset == CGNS_ENUMV(PointRange)) {
      if (pnts[1] < pnts[0])
        file.Fail(at, "PointRange " + std::to_string(pnts[0]) + ".." + std::to_string(pnts[1]) + ", expected first <= last");
      if (pnts[0] < 1 || pnts[1] > max_id)
        file.Fail(at, "PointRange " + std::to_string(pnts[0]) + ".." + std::to_string(pnts[1]) + " leaves the zone's ids 1.." +
                          std::to_string(max_id));
      for (std::int64_t v = pnts[0]; v <= pnts[1]; ++v) ids.push_back(v);
    } else {
      ids.assign(pnts.begin(), pnts.end());
    }
    if (location == CGNS_ENUMV(Vertex)) {
      CellFaceInput::VertexPatch vp;
      vp.tag = BC;
      for (const std::int64_t v : ids) {
        if (v < 1 || v > static_cast<std::int64_t>(num_nodes))
          file.Fail(at, "vertex " + std::to_string(v) + " is out of range (1.." + std::to_string(num_nodes) + ")");
        vp.nodes.push_back(static_cast<std::int32_t>(v - 1));
      }
      in.vertex_patches.push_back(std::move(vp));
    } else {
      for (const std::int64_t id : ids) {
        const Section* fs = Holding(sections, id);
        const std::int64_t f = fs ? fs->face[static_cast<std::size_t>(id - fs->first)] : -1;
        if (f < 0)
          file.Fail(at, "element " + std::to_string(id) + " is not a face" +
                            (fs ? " (it is in section '" + Printable(fs->name) + "', " + TypeName(fs->type) + ")"
                                : " (no section holds it)"));
        const auto b0 = in.polygons.offsets[static_cast<std::size_t>(f)];
        const auto b1 = in.polygons.offsets[static_cast<std::size_t>(f) + 1];
        in.patch_faces.Add(std::span<const std::int32_t>(in.polygons.nodes.data() + b0, static_cast<std::size_t>(b1 - b0)),
                           id);
        in.patch_face_tag.push_back(BC);
      }
    }
    zone->boundaries.push_back(std::move(b));
  }

  in.p_W = std::move(zone->mesh.p_W);
  CellFaceMesh out;
  try {
    out = BuildCellFaces(std::move(in));
  } catch (const std::invalid_argument& e) {
    file.Fail(where, e.what());
  }
  zone->mesh = std::move(out.mesh);
  zone->num_cells = zone->mesh.num_cells;
  for (std::size_t k = 0; k < zone->boundaries.size(); ++k) zone->boundaries[k].num_faces = out.patch_faces[k];
  zone->untagged_tag = out.untagged_tag;
  zone->untagged_faces = out.untagged_faces;
}

}  // namespace dtraj::cgns
