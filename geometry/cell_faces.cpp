#include "geometry/cell_faces.hpp"

#include <algorithm>
#include <compare>
#include <cstdio>
#include <numeric>
#include <stdexcept>

namespace dtraj {

namespace {

// Closed cells close to round-off (the fan of every face about its centroid
// is shared by both of its cells); this is the Loci reader's bound.
constexpr double kClosureTol = 1e-12;

// The SIDS faces of each node-based shape as local corner numbers, each
// ordered so that its right-hand normal points out of the cell (CGNS SIDS
// §3.3, "Unstructured Grid Element Numbering Conventions"); -1 ends a triangle.
struct ShapeFaces {
  int count;
  int corner[6][4];
};
constexpr ShapeFaces kTetraFaces{4, {{0, 2, 1, -1}, {0, 1, 3, -1}, {1, 2, 3, -1}, {2, 0, 3, -1}}};
constexpr ShapeFaces kPyramidFaces{5, {{0, 3, 2, 1}, {0, 1, 4, -1}, {1, 2, 4, -1}, {2, 3, 4, -1}, {3, 0, 4, -1}}};
constexpr ShapeFaces kPrismFaces{5, {{0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}, {0, 2, 1, -1}, {3, 4, 5, -1}}};
constexpr ShapeFaces kHexaFaces{
    6, {{0, 3, 2, 1}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {0, 4, 7, 3}, {4, 5, 6, 7}}};

const ShapeFaces& FacesOf(CellShape s) {
  switch (s) {
    case CellShape::kTetra: return kTetraFaces;
    case CellShape::kPyramid: return kPyramidFaces;
    case CellShape::kPrism: return kPrismFaces;
    default: return kHexaFaces;
  }
}

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string List(std::span<const std::int32_t> nodes) {
  std::string s;
  for (std::size_t k = 0; k < nodes.size(); ++k) s += (k ? " " : "") + std::to_string(nodes[k] + 1);
  return s;
}

// Every face of every cell and patch, oriented (out of its cell), with its
// sorted node set as the matching key.
struct FaceRecords {
  std::vector<std::int64_t> offsets{0};
  std::vector<std::int32_t> nodes, sorted;
  std::vector<std::int32_t> cell;  // the cell it bounds, or -1: a patch face
  std::vector<std::int32_t> tag;   // patch faces: the patch's tag
  std::vector<std::int64_t> id;    // patch faces: their element id

  std::size_t size() const { return cell.size(); }
  std::span<const std::int32_t> Nodes(std::size_t r) const {
    return {nodes.data() + offsets[r], static_cast<std::size_t>(offsets[r + 1] - offsets[r])};
  }
  std::span<const std::int32_t> Key(std::size_t r) const {
    return {sorted.data() + offsets[r], static_cast<std::size_t>(offsets[r + 1] - offsets[r])};
  }
  // Adds `face` without its repeated consecutive nodes (a collapsed edge of a
  // degenerate cell); one left with fewer than 3 nodes is no face. Returns
  // whether it was added; throws `what` when a node repeats elsewhere.
  bool Add(std::span<const std::int32_t> face, std::int32_t c, std::int32_t t, std::int64_t i,
           const std::string& what) {
    const std::size_t b = nodes.size();
    for (std::size_t k = 0; k < face.size(); ++k)
      if (face[k] != face[(k + 1) % face.size()]) nodes.push_back(face[k]);
    if (nodes.size() - b < 3) {
      nodes.resize(b);
      return false;
    }
    sorted.insert(sorted.end(), nodes.begin() + static_cast<std::ptrdiff_t>(b), nodes.end());
    std::sort(sorted.begin() + static_cast<std::ptrdiff_t>(b), sorted.end());
    if (std::adjacent_find(sorted.begin() + static_cast<std::ptrdiff_t>(b), sorted.end()) != sorted.end())
      throw std::invalid_argument(what + ": a face with nodes " + List(face) + " repeats a node");
    offsets.push_back(static_cast<std::int64_t>(nodes.size()));
    cell.push_back(c), tag.push_back(t), id.push_back(i);
    return true;
  }
};

// Whether b is a (rotated) copy of a traversed the other way (dir -1) or the same way (dir 1).
bool SameCycle(std::span<const std::int32_t> a, std::span<const std::int32_t> b, int dir) {
  const std::size_t n = a.size();
  const auto j = static_cast<std::size_t>(std::find(b.begin(), b.end(), a[0]) - b.begin());
  if (j == n) return false;
  for (std::size_t k = 1; k < n; ++k)
    if (b[(j + n + (dir > 0 ? k : n - k)) % n] != a[k]) return false;
  return true;
}

}  // namespace

int CellCorners(CellShape shape) {
  switch (shape) {
    case CellShape::kTetra: return 4;
    case CellShape::kPyramid: return 5;
    case CellShape::kPrism: return 6;
    case CellShape::kHexa: return 8;
    case CellShape::kPolyhedron: return 0;
  }
  return 0;
}

const char* CellShapeName(CellShape shape) {
  switch (shape) {
    case CellShape::kTetra: return "tetrahedron";
    case CellShape::kPyramid: return "pyramid";
    case CellShape::kPrism: return "prism";
    case CellShape::kHexa: return "hexahedron";
    case CellShape::kPolyhedron: return "polyhedron";
  }
  return "cell";
}

void FaceList::Add(std::span<const std::int32_t> face_nodes, std::int64_t element_id) {
  nodes.insert(nodes.end(), face_nodes.begin(), face_nodes.end());
  offsets.push_back(static_cast<std::int64_t>(nodes.size()));
  id.push_back(element_id);
}

void CellFaceInput::AddCell(CellShape shape, std::span<const std::int64_t> entries, std::int64_t element_id) {
  cell_shape.push_back(shape);
  cell_entries.insert(cell_entries.end(), entries.begin(), entries.end());
  cell_offsets.push_back(static_cast<std::int64_t>(cell_entries.size()));
  cell_id.push_back(element_id);
}

CellFaceMesh BuildCellFaces(CellFaceInput in) {
  const std::size_t nc = in.cell_shape.size(), nn = in.p_W.size();
  const std::size_t np = in.patch_names.size();
  if (in.cell_offsets.size() != nc + 1 || in.cell_id.size() != nc)
    throw std::invalid_argument("cell_offsets/cell_id do not match the cells");
  if (in.patch_face_tag.size() != in.patch_faces.size())
    throw std::invalid_argument("patch_face_tag does not match the patch faces");
  if (nc > static_cast<std::size_t>(INT32_MAX)) throw std::invalid_argument("more than 2^31 - 1 cells");
  auto element = [&](std::size_t c) {
    return "element " + std::to_string(in.cell_id[c]) + " (" + CellShapeName(in.cell_shape[c]) + ")";
  };
  auto check_nodes = [&](std::span<const std::int32_t> nodes, const std::string& what) {
    for (const std::int32_t v : nodes)
      if (v < 0 || static_cast<std::size_t>(v) >= nn)
        throw std::invalid_argument(what + ": node " + std::to_string(static_cast<std::int64_t>(v) + 1) +
                                    " is out of range (1.." + std::to_string(nn) + ")");
  };
  const FaceList& pg = in.polygons;
  for (std::size_t p = 0; p < pg.size(); ++p) {
    const std::span<const std::int32_t> f(pg.nodes.data() + pg.offsets[p],
                                          static_cast<std::size_t>(pg.offsets[p + 1] - pg.offsets[p]));
    if (f.size() < 3)
      throw std::invalid_argument("face element " + std::to_string(pg.id[p]) + " has " + std::to_string(f.size()) +
                                  " nodes, expected at least 3");
    check_nodes(f, "face element " + std::to_string(pg.id[p]));
  }

  // every cell's faces, out of the cell
  FaceRecords rec;
  std::vector<std::int32_t> face;
  for (std::size_t c = 0; c < nc; ++c) {
    const std::span<const std::int64_t> e(in.cell_entries.data() + in.cell_offsets[c],
                                          static_cast<std::size_t>(in.cell_offsets[c + 1] - in.cell_offsets[c]));
    const auto cell = static_cast<std::int32_t>(c);
    if (in.cell_shape[c] == CellShape::kPolyhedron) {
      if (e.size() < 4)
        throw std::invalid_argument(element(c) + " has " + std::to_string(e.size()) + " faces, expected at least 4");
      for (const std::int64_t s : e) {
        const std::int64_t p = (s < 0 ? -s : s) - 1;
        if (s == 0 || p >= static_cast<std::int64_t>(pg.size()))
          throw std::invalid_argument(element(c) + ": face " + std::to_string(s) + " is not one of the " +
                                      std::to_string(pg.size()) + " polygons");
        const auto b = pg.nodes.begin() + pg.offsets[static_cast<std::size_t>(p)];
        const auto end = pg.nodes.begin() + pg.offsets[static_cast<std::size_t>(p) + 1];
        face.assign(b, end);
        if (s < 0) std::reverse(face.begin(), face.end());
        rec.Add(face, cell, 0, 0, element(c));
      }
      continue;
    }
    const int corners = CellCorners(in.cell_shape[c]);
    if (static_cast<int>(e.size()) != corners)
      throw std::invalid_argument(element(c) + " has " + std::to_string(e.size()) + " nodes, expected " +
                                  std::to_string(corners));
    std::int32_t v[8];
    for (int k = 0; k < corners; ++k) {
      const std::int64_t node = e[static_cast<std::size_t>(k)];
      if (node < 0 || static_cast<std::size_t>(node) >= nn)
        throw std::invalid_argument(element(c) + ": node " + std::to_string(node + 1) + " is out of range (1.." +
                                    std::to_string(nn) + ")");
      v[k] = static_cast<std::int32_t>(node);
    }
    const ShapeFaces& sf = FacesOf(in.cell_shape[c]);
    for (int f = 0; f < sf.count; ++f) {
      face.clear();
      for (int k = 0; k < 4 && sf.corner[f][k] >= 0; ++k) face.push_back(v[sf.corner[f][k]]);
      rec.Add(face, cell, 0, 0, element(c));
    }
  }
  const std::size_t num_cell_records = rec.size();
  const FaceList& pf = in.patch_faces;
  for (std::size_t q = 0; q < pf.size(); ++q) {
    const std::int32_t t = in.patch_face_tag[q];
    if (t < 1 || static_cast<std::size_t>(t) > np)
      throw std::invalid_argument("patch face " + std::to_string(pf.id[q]) + " has tag " + std::to_string(t) +
                                  ", expected 1.." + std::to_string(np));
    const std::span<const std::int32_t> f(pf.nodes.data() + pf.offsets[q],
                                          static_cast<std::size_t>(pf.offsets[q + 1] - pf.offsets[q]));
    const std::string what = "element " + std::to_string(pf.id[q]) + " of patch '" +
                             in.patch_names[static_cast<std::size_t>(t - 1)] + "'";
    check_nodes(f, what);
    if (!rec.Add(f, -1, t, pf.id[q], what))
      throw std::invalid_argument(what + " has fewer than 3 distinct nodes");
  }

  // records with equal node sets next to each other
  std::vector<std::size_t> order(rec.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const auto ka = rec.Key(a), kb = rec.Key(b);
    if (ka.size() != kb.size()) return ka.size() < kb.size();
    const auto cmp = std::lexicographical_compare_three_way(ka.begin(), ka.end(), kb.begin(), kb.end());
    return cmp != 0 ? cmp < 0 : a < b;
  });
  // each face once: written by its first record, with the other cell or the tag
  std::vector<std::int32_t> other(num_cell_records, 0);  // >= 0: cr; < 0: -tag; INT32_MIN: not written
  const std::int32_t kSkip = INT32_MIN;
  std::fill(other.begin(), other.end(), kSkip);
  std::vector<std::int64_t> patch_count(np, 0);
  auto cell_of = [&](std::size_t r) { return element(static_cast<std::size_t>(rec.cell[r])); };
  for (std::size_t g = 0; g < order.size();) {
    std::size_t h = g + 1;
    while (h < order.size() && std::ranges::equal(rec.Key(order[g]), rec.Key(order[h]))) ++h;
    // cell records sort before patch records (lower record numbers)
    std::size_t cells = 0;
    while (g + cells < h && order[g + cells] < num_cell_records) ++cells;
    const std::size_t r0 = order[g];
    auto patch_what = [&](std::size_t r) {
      return "element " + std::to_string(rec.id[r]) + " of patch '" +
             in.patch_names[static_cast<std::size_t>(rec.tag[r] - 1)] + "'";
    };
    if (cells > 2)
      throw std::invalid_argument("the face with nodes " + List(rec.Nodes(r0)) + " bounds " + std::to_string(cells) +
                                  " cells (" + cell_of(order[g]) + ", " + cell_of(order[g + 1]) + ", " +
                                  cell_of(order[g + 2]) + "), expected at most 2");
    if (cells == 0)
      throw std::invalid_argument(patch_what(r0) + " (nodes " + List(rec.Nodes(r0)) + ") is no face of any cell");
    if (cells == 2) {
      const std::size_t r1 = order[g + 1];
      if (h > g + 2)
        throw std::invalid_argument(patch_what(order[g + 2]) + " is the interior face between " + cell_of(r0) +
                                    " and " + cell_of(r1) + ", not a boundary face");
      if (!SameCycle(rec.Nodes(r0), rec.Nodes(r1), -1)) {
        const bool same = SameCycle(rec.Nodes(r0), rec.Nodes(r1), 1);
        throw std::invalid_argument(
            cell_of(r0) + " and " + cell_of(r1) + " share the face with nodes " + List(rec.Nodes(r0)) +
            (same ? " but both have it pointing out of themselves (one of them is inverted)"
                  : " but list its nodes in different cycles (" + List(rec.Nodes(r1)) + ")"));
      }
      other[r0] = rec.cell[r1];
    } else {
      std::int32_t t = 0;
      for (std::size_t k = g + 1; k < h; ++k) {
        const std::size_t r = order[k];
        if (t != 0 && rec.tag[r] != t)
          throw std::invalid_argument(patch_what(r) + " is also in patch '" +
                                      in.patch_names[static_cast<std::size_t>(t - 1)] + "'");
        t = rec.tag[r];
      }
      if (t != 0) ++patch_count[static_cast<std::size_t>(t - 1)];
      other[r0] = -t;  // 0: untagged for now
    }
    g = h;
  }

  CellFaceMesh out;
  PolyMesh& m = out.mesh;
  m.p_W = std::move(in.p_W);
  m.num_cells = static_cast<std::int32_t>(nc);
  std::vector<std::size_t> untagged;  // boundary faces in no patch yet
  for (std::size_t r = 0; r < num_cell_records; ++r) {
    if (other[r] == kSkip) continue;
    const auto f = rec.Nodes(r);
    if (other[r] == 0) untagged.push_back(m.num_faces());
    m.face_nodes.insert(m.face_nodes.end(), f.begin(), f.end());
    m.face_offsets.push_back(static_cast<std::int64_t>(m.face_nodes.size()) - static_cast<std::int64_t>(f.size()));
    m.face_cl.push_back(rec.cell[r]);
    m.face_cr.push_back(other[r]);
  }
  m.face_offsets.push_back(static_cast<std::int64_t>(m.face_nodes.size()));

  // vertex patches, in order, for the faces no face list claimed
  std::vector<std::uint8_t> in_set(nn, 0);
  for (const CellFaceInput::VertexPatch& vp : in.vertex_patches) {
    if (vp.tag < 1 || static_cast<std::size_t>(vp.tag) > np)
      throw std::invalid_argument("vertex patch tag " + std::to_string(vp.tag) + ", expected 1.." + std::to_string(np));
    check_nodes(vp.nodes, "patch '" + in.patch_names[static_cast<std::size_t>(vp.tag - 1)] + "'");
    for (const std::int32_t v : vp.nodes) in_set[static_cast<std::size_t>(v)] = 1;
    std::size_t kept = 0;
    for (const std::size_t f : untagged) {
      bool all = true;
      for (std::int64_t k = m.face_offsets[f]; k < m.face_offsets[f + 1] && all; ++k)
        all = in_set[static_cast<std::size_t>(m.face_nodes[static_cast<std::size_t>(k)])] != 0;
      if (all) {
        m.face_cr[f] = -vp.tag;
        ++patch_count[static_cast<std::size_t>(vp.tag - 1)];
      } else {
        untagged[kept++] = f;
      }
    }
    untagged.resize(kept);
    for (const std::int32_t v : vp.nodes) in_set[static_cast<std::size_t>(v)] = 0;
  }
  out.patch_faces = std::move(patch_count);
  out.untagged_faces = static_cast<std::int64_t>(untagged.size());
  if (!untagged.empty()) {
    out.untagged_tag = static_cast<std::int32_t>(np + 1);
    for (const std::size_t f : untagged) m.face_cr[f] = -out.untagged_tag;
  }

  // closed cells with positive volume (inverted or misnumbered cells fail here)
  const CellMetrics cm = ComputeCellMetrics(m);
  for (std::size_t c = 0; c < nc; ++c) {
    if (!(cm.closure[c] <= kClosureTol))
      throw std::invalid_argument(element(c) + " is not closed: |sum of outward face areas| / sum of face areas = " +
                                  Num(cm.closure[c]) + ", expected <= 1e-12");
    if (!(cm.volume_m3[c] > 0))
      throw std::invalid_argument(element(c) + " has volume " + Num(cm.volume_m3[c]) +
                                  ", expected > 0 (inverted, or its nodes are not in the CGNS order)");
  }
  return out;
}

}  // namespace dtraj
