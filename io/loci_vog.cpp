// Loci .vog grid reader (docs/field_formats.md §2.1) and the `dtraj field info` text.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "io/hdf5_util.hpp"
#include "io/loci_reader.hpp"

namespace dtraj {
namespace {

// Real files close to 2e-15 (docs/field_formats.md §4); anything above this is a broken cell.
constexpr double kClosureTol = 1e-12;

// --- cluster codec (§2.1) -----------------------------------------------------------

// Decodes the concatenated clusters into `mesh` (face2node, cl, cr), with
// every reader check of §2.1. Errors name the cluster and the byte.
class ClusterDecoder {
 public:
  ClusterDecoder(const h5::File& f, std::int64_t num_nodes, std::int64_t num_cells, PolyMesh* mesh,
                 std::vector<std::string>* warnings)
      : f_(f), num_nodes_(num_nodes), num_cells_(num_cells), mesh_(mesh), warnings_(warnings) {}

  void Decode(const std::vector<std::int64_t>& sizes, const std::vector<std::uint8_t>& info) {
    std::size_t off = 0;
    for (std::size_t c = 0; c < sizes.size(); ++c) {
      if (sizes[c] < 1 || sizes[c] > 65535) {
        f_.Fail("/face_info/cluster_sizes[" + std::to_string(c) + "] = " + std::to_string(sizes[c]) +
                ", expected 1..65535 bytes");
      }
      const std::size_t n = static_cast<std::size_t>(sizes[c]);
      if (off + n > info.size()) {
        f_.Fail("cluster " + std::to_string(c) + " (" + std::to_string(n) + " bytes at cluster_info byte " +
                std::to_string(off) + ") runs past the end of /face_info/cluster_info (" +
                std::to_string(info.size()) + " bytes; cluster_sizes sum to more)");
      }
      DecodeOne(c, info.data() + off, n, off);
      off += n;
    }
    if (off != info.size()) {
      f_.Fail("/face_info/cluster_info has " + std::to_string(info.size()) + " bytes but cluster_sizes sum to " +
              std::to_string(off));
    }
  }

 private:
  [[noreturn]] void Fail(std::size_t byte, const std::string& msg) const {
    f_.Fail("cluster " + std::to_string(c_) + " byte " + std::to_string(byte) + " (cluster_info byte " +
            std::to_string(base_ + byte) + "): " + msg);
  }
  std::uint8_t Byte(std::size_t pos, const char* what) const {
    if (pos >= n_) Fail(pos, std::string("the cluster ends (") + std::to_string(n_) + " bytes) inside " + what);
    return p_[pos];
  }
  // uvarint: 7 value bits per byte, continue while bit 7 is set
  std::uint64_t Unsigned(std::size_t* pos, const char* what) const {
    const std::size_t start = *pos;
    std::uint8_t b = Byte((*pos)++, what);
    std::uint64_t v = b & 0x7Fu;
    int shift = 7;
    while (b & 0x80u) {
      b = Byte((*pos)++, what);
      if (shift > 63 || (shift > 56 && (std::uint64_t{b & 0x7Fu} >> (64 - shift)) != 0)) {
        Fail(start, std::string("unsigned varint in ") + what + " exceeds 64 bits");
      }
      v |= std::uint64_t{b & 0x7Fu} << shift;
      shift += 7;
    }
    return v;
  }
  // svarint: first byte [cont][sign][6 value bits], then uvarint digits at 6, 13, 20, ...
  std::int64_t Signed(std::size_t* pos, const char* what) const {
    const std::size_t start = *pos;
    std::uint8_t b = Byte((*pos)++, what);
    const bool negative = (b & 0x40u) != 0;
    std::uint64_t v = b & 0x3Fu;
    int shift = 6;
    while (b & 0x80u) {
      b = Byte((*pos)++, what);
      if (shift > 62 || (shift > 55 && (std::uint64_t{b & 0x7Fu} >> (63 - shift)) != 0)) {
        Fail(start, std::string("signed varint in ") + what + " exceeds 63 bits");
      }
      v |= std::uint64_t{b & 0x7Fu} << shift;
      shift += 7;
    }
    const auto s = static_cast<std::int64_t>(v);
    return negative ? -s : s;
  }
  // n:u8 (0 = 256), first:svarint, (n-1) x delta:uvarint
  std::vector<std::int64_t> Table(std::size_t* pos, const char* what) {
    const std::size_t start = *pos;
    std::size_t n = Byte((*pos)++, what);
    if (n == 0) n = 256;
    std::vector<std::int64_t> t(n);
    t[0] = Signed(pos, what);
    bool ascending = true;
    for (std::size_t i = 1; i < n; ++i) {
      const std::uint64_t d = Unsigned(pos, what);
      // room above t[i-1] in unsigned arithmetic (exact for negative t[i-1] too)
      const std::uint64_t room =
          static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()) - static_cast<std::uint64_t>(t[i - 1]);
      if (d > room) {
        Fail(start, std::string(what) + " entry " + std::to_string(i) + " overflows 64 bits");
      }
      if (d == 0) ascending = false;
      t[i] = t[i - 1] + static_cast<std::int64_t>(d);
    }
    if (!ascending && !warned_ascending_) {
      warned_ascending_ = true;
      warnings_->push_back("cluster " + std::to_string(c_) + " byte " + std::to_string(start) + ": " + what +
                           " is not strictly ascending (a zero delta); decoded anyway");
    }
    return t;
  }

  void DecodeOne(std::size_t c, const std::uint8_t* p, std::size_t n, std::size_t base) {
    c_ = c;
    p_ = p;
    n_ = n;
    base_ = base;
    // the runs of faces, in local ids
    struct LocalFace {
      std::size_t byte, size, first;  // where it starts, node count, index into local_nodes
      std::uint8_t cl, cr;
    };
    std::vector<LocalFace> faces;
    std::vector<std::uint8_t> local_nodes;
    std::size_t pos = 0;
    for (;;) {
      const std::uint8_t fsz = Byte(pos, "the face runs (expected a run header or the 00 end mark)");
      if (fsz == 0) {
        ++pos;
        break;
      }
      if (fsz < 3) Fail(pos, "run of faces with " + std::to_string(fsz) + " nodes each, expected at least 3");
      const std::uint8_t nfc = Byte(pos + 1, "a run header (fsz, nfc)");
      if (nfc == 0) Fail(pos + 1, "run of 0 faces, expected 1..255");
      pos += 2;
      for (std::size_t i = 0; i < nfc; ++i) {
        LocalFace lf{pos, fsz, local_nodes.size(), 0, 0};
        for (std::size_t j = 0; j < fsz; ++j) local_nodes.push_back(Byte(pos++, "a face's node list"));
        lf.cl = Byte(pos++, "a face's cl");
        lf.cr = Byte(pos++, "a face's cr");
        faces.push_back(lf);
      }
    }
    const std::size_t node_table_byte = pos;
    const std::vector<std::int64_t> nodes = Table(&pos, "the node table");
    const std::size_t cell_table_byte = pos;
    const std::vector<std::int64_t> cells = Table(&pos, "the cell table");
    if (pos != n) {
      Fail(pos, "decoding consumed " + std::to_string(pos) + " bytes but cluster_sizes[" + std::to_string(c) +
                    "] = " + std::to_string(n));
    }
    // to global ids, with the range checks
    for (const LocalFace& lf : faces) {
      const std::string face = "face " + std::to_string(mesh_->num_faces());
      for (std::size_t j = 0; j < lf.size; ++j) {
        const std::size_t loc = local_nodes[lf.first + j];
        if (loc >= nodes.size()) {
          Fail(lf.byte + j, face + ": local node " + std::to_string(loc) + " but the node table (byte " +
                                std::to_string(node_table_byte) + ") has " + std::to_string(nodes.size()) +
                                " entries");
        }
        const std::int64_t g = nodes[loc];
        if (g < 0 || g >= num_nodes_) {
          Fail(lf.byte + j, face + ": node id " + std::to_string(g) + ", expected 0.." +
                                std::to_string(num_nodes_ - 1) + " (numNodes " + std::to_string(num_nodes_) + ")");
        }
        mesh_->face_nodes.push_back(static_cast<std::int32_t>(g));
      }
      const std::size_t cl_byte = lf.byte + lf.size;
      for (int side = 0; side < 2; ++side) {
        const std::size_t loc = side == 0 ? lf.cl : lf.cr;
        const char* name = side == 0 ? "cl" : "cr";
        if (loc >= cells.size()) {
          Fail(cl_byte + static_cast<std::size_t>(side),
               face + ": local " + name + " " + std::to_string(loc) + " but the cell table (byte " +
                   std::to_string(cell_table_byte) + ") has " + std::to_string(cells.size()) + " entries");
        }
        const std::int64_t g = cells[loc];
        const bool ok = side == 0 ? (g >= 0 && g < num_cells_)
                                  : (g < num_cells_ && g > std::numeric_limits<std::int32_t>::min());
        if (!ok) {
          Fail(cl_byte + static_cast<std::size_t>(side),
               face + ": " + name + " = " + std::to_string(g) + ", expected 0.." + std::to_string(num_cells_ - 1) +
                   (side == 0 ? std::string() : std::string(" or a negative boundary tag")));
        }
        (side == 0 ? mesh_->face_cl : mesh_->face_cr).push_back(static_cast<std::int32_t>(g));
      }
      mesh_->face_offsets.push_back(static_cast<std::int64_t>(mesh_->face_nodes.size()));
    }
  }

  const h5::File& f_;
  std::int64_t num_nodes_, num_cells_;
  PolyMesh* mesh_;
  std::vector<std::string>* warnings_;
  bool warned_ascending_ = false;
  // the cluster being decoded
  std::size_t c_ = 0, n_ = 0, base_ = 0;
  const std::uint8_t* p_ = nullptr;
};

std::int64_t CountAttribute(const h5::File& f, const char* name) {
  const std::int64_t v = f.IntAttribute("/file_info", name);
  if (v < 0 || v > std::numeric_limits<std::int32_t>::max()) {
    f.Fail("/file_info @" + std::string(name) + " = " + std::to_string(v) + ", expected 0.." +
           std::to_string(std::numeric_limits<std::int32_t>::max()));
  }
  return v;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// the outward face list of cell c, for error messages
std::string CellFaces(const PolyMesh& m, std::int32_t c) {
  std::string s;
  int k = 0;
  for (std::size_t f = 0; f < m.num_faces() && k < 12; ++f) {
    if (m.face_cl[f] == c || m.face_cr[f] == c) {
      s += (s.empty() ? "" : ", ") + std::to_string(f) + (m.face_cl[f] == c ? " (cl)" : " (cr)");
      ++k;
    }
  }
  return s.empty() ? "none" : s;
}

}  // namespace

VogGrid ReadVog(const std::string& path) {
  VogGrid g;
  g.path = path;
  const h5::File f(path);
  PolyMesh& m = g.mesh;

  // counts (int64 BE attributes, converted by HDF5)
  if (!f.IsGroup("/file_info")) f.Fail("missing group /file_info (expected @numNodes @numFaces @numCells)");
  const std::int64_t num_nodes = CountAttribute(f, "numNodes");
  const std::int64_t num_faces = CountAttribute(f, "numFaces");
  const std::int64_t num_cells = CountAttribute(f, "numCells");
  m.num_cells = static_cast<std::int32_t>(num_cells);

  // node positions by member name
  m.p_W = f.ReadXyz("/node_info/positions");
  if (static_cast<std::int64_t>(m.p_W.size()) != num_nodes) {
    f.Fail("/node_info/positions has " + std::to_string(m.p_W.size()) + " entries, expected numNodes = " +
           std::to_string(num_nodes));
  }
  for (std::size_t i = 0; i < m.p_W.size(); ++i) {
    const Vec3d& p = m.p_W[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      f.Fail("/node_info/positions[" + std::to_string(i) + "] is not finite");
    }
  }

  // faces
  const std::vector<std::int64_t> sizes = f.ReadInts("/face_info/cluster_sizes");
  const std::vector<std::uint8_t> info = f.ReadBytes("/face_info/cluster_info");
  g.num_clusters = static_cast<std::int64_t>(sizes.size());
  g.num_cluster_bytes = static_cast<std::int64_t>(info.size());
  m.face_offsets.assign(1, 0);
  m.face_nodes.reserve(static_cast<std::size_t>(num_faces) * 4);
  m.face_cl.reserve(static_cast<std::size_t>(num_faces));
  m.face_cr.reserve(static_cast<std::size_t>(num_faces));
  ClusterDecoder(f, num_nodes, num_cells, &m, &g.warnings).Decode(sizes, info);
  if (static_cast<std::int64_t>(m.num_faces()) != num_faces) {
    f.Fail("the " + std::to_string(sizes.size()) + " clusters decode to " + std::to_string(m.num_faces()) +
           " faces, expected numFaces = " + std::to_string(num_faces));
  }

  // face and cell shapes
  std::vector<std::uint16_t> ntri(static_cast<std::size_t>(num_cells), 0), nquad(ntri.size(), 0),
      nother(ntri.size(), 0);
  auto bump = [](std::uint16_t& v) {
    if (v < std::numeric_limits<std::uint16_t>::max()) ++v;
  };
  std::map<std::int32_t, std::int64_t> tag_faces;
  for (std::size_t fc = 0; fc < m.num_faces(); ++fc) {
    const std::int64_t nn = m.face_offsets[fc + 1] - m.face_offsets[fc];
    std::vector<std::uint16_t>& counter = nn == 3 ? ntri : nn == 4 ? nquad : nother;
    (nn == 3 ? g.num_tri_faces : nn == 4 ? g.num_quad_faces : g.num_poly_faces) += 1;
    bump(counter[static_cast<std::size_t>(m.face_cl[fc])]);
    if (m.face_cr[fc] >= 0) {
      bump(counter[static_cast<std::size_t>(m.face_cr[fc])]);
    } else {
      ++tag_faces[-m.face_cr[fc]];
    }
  }
  for (std::size_t c = 0; c < ntri.size(); ++c) {
    const int t = ntri[c], q = nquad[c];
    if (nother[c] != 0) {
      ++g.num_general;
    } else if (t == 4 && q == 0) {
      ++g.num_tet;
    } else if (t == 4 && q == 1) {
      ++g.num_pyramid;
    } else if (t == 2 && q == 3) {
      ++g.num_prism;
    } else if (t == 0 && q == 6) {
      ++g.num_hex;
    } else {
      ++g.num_general;
    }
  }

  // closure and positive volume of every cell (§2.1)
  const CellMetrics cm = ComputeCellMetrics(m);
  std::int64_t bad_closure = 0, bad_volume = 0;
  std::int32_t first_closure = -1, first_volume = -1;
  for (std::int32_t c = 0; c < m.num_cells; ++c) {
    const auto i = static_cast<std::size_t>(c);
    if (!(cm.closure[i] <= kClosureTol) || ntri[i] + nquad[i] + nother[i] == 0) {
      if (bad_closure++ == 0) first_closure = c;
    }
    if (!(cm.volume_m3[i] > 0)) {
      if (bad_volume++ == 0) first_volume = c;
    }
    g.total_volume_m3 += cm.volume_m3[i];
  }
  if (bad_closure > 0) {
    const auto i = static_cast<std::size_t>(first_closure);
    f.Fail("cell " + std::to_string(first_closure) + " is not closed: |sum of outward face area vectors| / sum of "
           "face areas = " + Num(cm.closure[i]) + ", expected <= " + Num(kClosureTol) + " (" +
           std::to_string(bad_closure) + " cell(s) fail; faces of the cell: " + CellFaces(m, first_closure) + ")");
  }
  if (bad_volume > 0) {
    const auto i = static_cast<std::size_t>(first_volume);
    f.Fail("cell " + std::to_string(first_volume) + " has volume " + Num(cm.volume_m3[i]) +
           " m^3, expected > 0 (faces must point out of cl and into cr; " + std::to_string(bad_volume) +
           " cell(s) fail; faces of the cell: " + CellFaces(m, first_volume) + ")");
  }

  // bounds
  if (!m.p_W.empty()) {
    g.bbox_min_W = g.bbox_max_W = m.p_W[0];
    for (const Vec3d& p : m.p_W) {
      g.bbox_min_W = {std::min(g.bbox_min_W.x, p.x), std::min(g.bbox_min_W.y, p.y), std::min(g.bbox_min_W.z, p.z)};
      g.bbox_max_W = {std::max(g.bbox_max_W.x, p.x), std::max(g.bbox_max_W.y, p.y), std::max(g.bbox_max_W.z, p.z)};
    }
  }

  // boundary names: the surface_info group whose @Ident equals the tag (§2.1)
  std::map<std::int32_t, std::string> names;
  if (f.IsGroup("/surface_info")) {
    for (const std::string& name : f.Children("/surface_info")) {
      const std::string obj = "/surface_info/" + name;
      if (!f.HasAttribute(obj, "Ident")) {
        g.warnings.push_back("surface_info/" + name + " has no @Ident; ignored");
        continue;
      }
      const std::int64_t id = f.IntAttribute(obj, "Ident");
      if (id < std::numeric_limits<std::int32_t>::min() || id > std::numeric_limits<std::int32_t>::max()) {
        f.Fail("attribute " + obj + " @Ident = " + std::to_string(id) + " does not fit int32");
      }
      const auto tag = static_cast<std::int32_t>(id);
      const auto [it, inserted] = names.emplace(tag, name);
      if (!inserted) {
        g.warnings.push_back("surface_info/" + name + " and surface_info/" + it->second + " both have @Ident " +
                             std::to_string(tag) + "; using " + it->second);
      }
    }
  }
  for (const auto& [tag, n] : tag_faces) {
    const auto it = names.find(tag);
    g.boundaries.push_back({tag, it != names.end() ? it->second : "BC_" + std::to_string(tag), n});
  }
  for (const auto& [tag, name] : names) {
    if (tag_faces.count(tag) == 0) {
      g.boundaries.push_back({tag, name, 0});
      g.warnings.push_back("surface_info/" + name + " (@Ident " + std::to_string(tag) +
                           ") names a boundary tag that no face uses; kept with 0 faces");
    }
  }
  std::sort(g.boundaries.begin(), g.boundaries.end(),
            [](const VogBoundary& a, const VogBoundary& b) { return a.tag < b.tag; });
  // a fallback BC_<t> may collide with a group of that name carrying another Ident
  std::map<std::string, std::int32_t> by_name;
  for (const VogBoundary& b : g.boundaries) {
    const auto [it, inserted] = by_name.emplace(b.name, b.tag);
    if (!inserted) {
      g.warnings.push_back("boundary name " + b.name + " is used by tags " + std::to_string(it->second) + " and " +
                           std::to_string(b.tag) + " (the name of tag t is the surface_info group with @Ident t, "
                           "else BC_<t>)");
    }
  }

  // volume tags: cell_info/<name> or one "Main" with all cells
  if (f.IsGroup("/cell_info") && !f.Children("/cell_info").empty()) {
    for (const std::string& name : f.Children("/cell_info")) {
      const std::string obj = "/cell_info/" + name;
      VogVolumeTag vt;
      vt.name = name;
      vt.ident = f.HasAttribute(obj, "Ident") ? static_cast<std::int32_t>(f.IntAttribute(obj, "Ident")) : 0;
      const std::string set = obj + "/Interval Set";
      if (!f.Exists(set)) f.Fail("missing dataset " + set + " (expected int32 (first,last) pairs)");
      const std::vector<std::int64_t> iv = f.ReadInts(set);
      if (iv.size() % 2 != 0) {
        f.Fail("dataset " + set + " has " + std::to_string(iv.size()) + " values, expected (first,last) pairs");
      }
      for (std::size_t k = 0; k < iv.size(); k += 2) vt.intervals.emplace_back(iv[k], iv[k + 1]);
      g.volume_tags.push_back(std::move(vt));
    }
    std::stable_sort(g.volume_tags.begin(), g.volume_tags.end(),
                     [](const VogVolumeTag& a, const VogVolumeTag& b) { return a.ident < b.ident; });
    // partition check
    std::vector<std::uint8_t> cover(static_cast<std::size_t>(num_cells), 0);
    for (const VogVolumeTag& vt : g.volume_tags) {
      for (const auto& [a, b] : vt.intervals) {
        if (a > b || a < 0 || b >= num_cells) {
          g.warnings.push_back("cell_info/" + vt.name + " interval [" + std::to_string(a) + ", " + std::to_string(b) +
                               "] is outside the cells 0.." + std::to_string(num_cells - 1) + " or reversed");
        }
        for (std::int64_t c = std::max<std::int64_t>(a, 0); c <= std::min(b, num_cells - 1); ++c) {
          auto& v = cover[static_cast<std::size_t>(c)];
          if (v < 2) ++v;
        }
      }
    }
    const auto gaps = std::count(cover.begin(), cover.end(), std::uint8_t{0});
    const auto overlaps = std::count(cover.begin(), cover.end(), std::uint8_t{2});
    if (gaps > 0) {
      const auto first = std::find(cover.begin(), cover.end(), std::uint8_t{0}) - cover.begin();
      g.warnings.push_back("cell_info: " + std::to_string(gaps) + " cell(s) have no volume tag (first: cell " +
                           std::to_string(first) + ")");
    }
    if (overlaps > 0) {
      const auto first = std::find(cover.begin(), cover.end(), std::uint8_t{2}) - cover.begin();
      g.warnings.push_back("cell_info: " + std::to_string(overlaps) + " cell(s) have more than one volume tag (first: "
                           "cell " + std::to_string(first) + ")");
    }
  } else {
    g.volume_tags.push_back({"Main", 0, {{0, num_cells - 1}}});
  }
  return g;
}

// --- describe -------------------------------------------------------------------

namespace {

void Range(std::ostringstream& os, const char* name, const std::vector<double>& v, const char* unit) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double x : v) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  os << "    " << name << " [" << Num(lo) << ", " << Num(hi) << "] " << unit << "\n";
}

}  // namespace

std::string DescribeVog(const VogGrid& g, const std::vector<LociSolution>& solutions) {
  std::ostringstream os;
  const PolyMesh& m = g.mesh;
  os << "Loci grid " << g.path << "\n";
  os << "  nodes " << m.num_nodes() << ", faces " << m.num_faces() << ", cells " << m.num_cells << "\n";
  os << "  cell shapes: " << g.num_tet << " tet, " << g.num_pyramid << " pyramid, " << g.num_prism << " prism, "
     << g.num_hex << " hex, " << g.num_general << " general\n";
  os << "  face shapes: " << g.num_tri_faces << " triangle, " << g.num_quad_faces << " quad, " << g.num_poly_faces
     << " polygon\n";
  os << "  clusters " << g.num_clusters << " (" << g.num_cluster_bytes << " bytes)\n";
  os << "  boundaries (" << g.boundaries.size() << "):\n";
  for (const VogBoundary& b : g.boundaries) {
    os << "    tag " << b.tag << "  " << b.name << "  " << b.num_faces << " faces\n";
  }
  os << "  volume tags (" << g.volume_tags.size() << "):\n";
  for (const VogVolumeTag& v : g.volume_tags) {
    os << "    " << v.name << "  ident " << v.ident << "  cells";
    for (const auto& [a, b] : v.intervals) os << " [" << a << ", " << b << "]";
    os << "\n";
  }
  os << "  bounds x [" << Num(g.bbox_min_W.x) << ", " << Num(g.bbox_max_W.x) << "] y [" << Num(g.bbox_min_W.y)
     << ", " << Num(g.bbox_max_W.y) << "] z [" << Num(g.bbox_min_W.z) << ", " << Num(g.bbox_max_W.z) << "] m\n";
  os << "  total volume " << Num(g.total_volume_m3) << " m^3\n";
  for (const std::string& w : g.warnings) os << "  warning: " << w << "\n";
  for (const LociSolution& s : solutions) {
    os << "  solution " << s.iteration;
    if (!std::isnan(s.time_s)) os << " (t = " << Num(s.time_s) << " s)";
    os << ", " << s.gas.size() << " nodes:\n";
    Range(os, "r  ", s.gas.rho_kgpm3, "kg/m^3");
    Range(os, "P  ", s.gas.p_Pa, "Pa");
    Range(os, "t  ", s.gas.T_K, "K");
    Range(os, "a  ", s.gas.a_mps, "m/s");
    Range(os, "v.x", s.gas.vx_mps, "m/s");
    Range(os, "v.y", s.gas.vy_mps, "m/s");
    Range(os, "v.z", s.gas.vz_mps, "m/s");
    std::vector<double> speed(s.gas.size());
    for (std::size_t i = 0; i < speed.size(); ++i) {
      speed[i] = std::sqrt(s.gas.vx_mps[i] * s.gas.vx_mps[i] + s.gas.vy_mps[i] * s.gas.vy_mps[i] +
                           s.gas.vz_mps[i] * s.gas.vz_mps[i]);
    }
    Range(os, "|v|", speed, "m/s");
    if (!s.extra_variables.empty()) {
      os << "    other variables (not read):";
      for (const std::string& v : s.extra_variables) os << " " << v;
      os << "\n";
    }
    if (!s.iblank.empty()) {
      const std::vector<std::uint8_t> blanked = BlankedCells(m, s.iblank);
      os << "    iblank " << s.iblank_file << ": "
         << std::count_if(s.iblank.begin(), s.iblank.end(), [](std::uint8_t v) { return v >= kLociBlankedIblank; })
         << " of " << s.iblank.size() << " nodes >= " << int{kLociBlankedIblank} << ", "
         << std::count(blanked.begin(), blanked.end(), std::uint8_t{1}) << " of " << m.num_cells
         << " cells blanked (all their nodes >= " << int{kLociBlankedIblank} << ")\n";
    }
  }
  return os.str();
}

}  // namespace dtraj
