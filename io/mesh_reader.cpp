// STL (ASCII and binary) and OBJ readers (io/mesh_reader.hpp). Text is
// tokenised with the line of each token so that every error names its line;
// binary STL errors name the triangle and its byte offset.
#include "io/mesh_reader.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include "io/input_file.hpp"

namespace dtraj {
namespace {

namespace fs = std::filesystem;

std::string ReadWholeFile(const std::string& path) { return ReadInputFile(path); }

std::string Stem(const std::string& path) { return fs::path(path).stem().string(); }

std::string_view Trim(std::string_view s) {
  const auto ws = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; };
  while (!s.empty() && ws(s.front())) s.remove_prefix(1);
  while (!s.empty() && ws(s.back())) s.remove_suffix(1);
  return s;
}

bool IEquals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  }
  return true;
}

// Decimal -> double, correctly rounded; a leading '+' is accepted. "nan" and
// "inf" parse (and are then refused as non-finite with their own message).
bool ParseDouble(std::string_view tok, double* v) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty()) return false;
  const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), *v);
  return ec == std::errc() && ptr == tok.data() + tok.size();
}

bool ParseInt(std::string_view tok, std::int64_t* v) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty()) return false;
  const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), *v);
  return ec == std::errc() && ptr == tok.data() + tok.size();
}

std::string Shown(std::string_view tok) {
  constexpr std::size_t kMax = 40;
  std::string s(tok.substr(0, kMax));
  for (char& c : s) {
    if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
  }
  return "'" + s + (tok.size() > kMax ? "...'" : "'");
}

// Exact vertex merging: one id per distinct (x, y, z) bit pattern, with -0
// taken as +0.
class VertexMerger {
 public:
  explicit VertexMerger(std::vector<Vec3d>* vertices) : vertices_(vertices) {}

  std::int32_t Add(Vec3d p) {
    p = {p.x + 0.0, p.y + 0.0, p.z + 0.0};  // -0 + 0 = +0
    const Key key{std::bit_cast<std::uint64_t>(p.x), std::bit_cast<std::uint64_t>(p.y), std::bit_cast<std::uint64_t>(p.z)};
    const auto [it, inserted] = ids_.try_emplace(key, static_cast<std::int32_t>(vertices_->size()));
    if (inserted) vertices_->push_back(p);
    return it->second;
  }

 private:
  struct Key {
    std::uint64_t x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
      h ^= (k.y + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2));
      h ^= (k.z + 0x94D049BB133111EBull + (h << 6) + (h >> 2));
      return static_cast<std::size_t>(h ^ (h >> 31));
    }
  };
  std::vector<Vec3d>* vertices_;
  std::unordered_map<Key, std::int32_t, KeyHash> ids_;
};

bool Finite(const Vec3d& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// The zero-area count, as a warning line (nothing when there are none).
void WarnDegenerate(const std::string& path, const TriangleMesh& mesh, std::vector<std::string>* warnings) {
  if (!warnings) return;
  std::size_t zero = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Vec3d c = Cross(mesh.vertices[static_cast<std::size_t>(t[1])] - a, mesh.vertices[static_cast<std::size_t>(t[2])] - a);
    if (c.x == 0 && c.y == 0 && c.z == 0) ++zero;
  }
  if (zero > 0) {
    warnings->push_back(path + ": " + std::to_string(zero) + " of " + std::to_string(mesh.triangles.size()) +
                        " triangles have zero area (kept)");
  }
}

void CheckNotEmpty(const std::string& path, const TriangleMesh& mesh, const char* what) {
  if (mesh.triangles.empty()) throw InputError({path, 0}, std::string("no triangles: the mesh is empty (") + what + ")");
}

void CheckVertexCount(const std::string& path, int line, std::size_t n) {
  if (n >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    throw InputError({path, line}, "more than 2^31 - 1 vertices");
  }
}

// --- STL -------------------------------------------------------------------------------

constexpr std::size_t kStlHeader = 84, kStlRecord = 50;

struct Token {
  std::string_view text;
  int line;
};

std::vector<Token> Tokenize(std::string_view text) {
  std::vector<Token> tokens;
  int line = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line, ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else {
      const std::size_t b = i;
      while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      tokens.push_back({text.substr(b, i - b), line});
    }
  }
  return tokens;
}

// Parses ASCII STL ("solid ... endsolid", possibly several solids one after
// another) into `mesh`; counts facets whose normal opposes their winding.
class AsciiStlParser {
 public:
  AsciiStlParser(const std::string& path, std::string_view text) : path_(path), text_(text), tokens_(Tokenize(text)) {}

  void Parse(TriangleMesh* mesh, std::size_t* flipped_normals) {
    VertexMerger merger(&mesh->vertices);
    if (tokens_.empty()) throw InputError({path_, 1}, "expected 'solid NAME', found an empty file");
    while (pos_ < tokens_.size()) {
      const Token& solid = Next("'solid NAME'");
      if (!IEquals(solid.text, "solid")) Fail(solid, "'solid NAME'");
      if (mesh->name.empty()) mesh->name = std::string(RestOfLine(solid));
      SkipLine(solid.line);
      while (true) {
        const Token& t = Next("'facet normal nx ny nz' or 'endsolid'");
        if (IEquals(t.text, "endsolid")) {
          SkipLine(t.line);
          break;
        }
        if (!IEquals(t.text, "facet")) Fail(t, "'facet normal nx ny nz' or 'endsolid'");
        Expect("normal", "'facet normal nx ny nz'");
        const Vec3d n = Numbers("'facet normal nx ny nz'", false);
        Expect("outer", "'outer loop'");
        Expect("loop", "'outer loop'");
        std::array<std::int32_t, 3> tri{};
        std::array<Vec3d, 3> p{};
        for (int v = 0; v < 3; ++v) {
          const Token& vt = Next("'vertex x y z'");
          if (!IEquals(vt.text, "vertex")) Fail(vt, v == 0 ? "'vertex x y z'" : "'vertex x y z' (a facet has three)");
          p[static_cast<std::size_t>(v)] = Numbers("'vertex x y z'", true);
          CheckVertexCount(path_, vt.line, mesh->vertices.size());
          tri[static_cast<std::size_t>(v)] = merger.Add(p[static_cast<std::size_t>(v)]);
        }
        Expect("endloop", "'endloop' after the facet's three vertices");
        Expect("endfacet", "'endfacet'");
        mesh->triangles.push_back(tri);
        if (Finite(n) && Dot(n, Cross(p[1] - p[0], p[2] - p[0])) < 0) ++*flipped_normals;
      }
    }
  }

 private:
  [[noreturn]] void Fail(const Token& t, const std::string& expected) const {
    throw InputError({path_, t.line}, "expected " + expected + ", found " + Shown(t.text));
  }
  const Token& Next(const std::string& expected) {
    if (pos_ >= tokens_.size()) {
      const int line = tokens_.empty() ? 1 : tokens_.back().line;
      throw InputError({path_, line}, "expected " + expected + ", found the end of the file");
    }
    return tokens_[pos_++];
  }
  void Expect(std::string_view word, const std::string& expected) {
    const Token& t = Next(expected);
    if (!IEquals(t.text, word)) Fail(t, expected);
  }
  Vec3d Numbers(const std::string& expected, bool must_be_finite) {
    double x[3];
    for (double& xi : x) {
      const Token& t = Next(expected);
      if (!ParseDouble(t.text, &xi)) Fail(t, expected);
      if (must_be_finite && !std::isfinite(xi)) {
        throw InputError({path_, t.line}, "non-finite coordinate " + Shown(t.text) + " in " + expected);
      }
    }
    return {x[0], x[1], x[2]};
  }
  // The text after token t up to the end of its line, trimmed.
  std::string_view RestOfLine(const Token& t) const {
    const std::size_t b = static_cast<std::size_t>(t.text.data() + t.text.size() - text_.data());
    std::size_t e = text_.find('\n', b);
    if (e == std::string_view::npos) e = text_.size();
    return Trim(text_.substr(b, e - b));
  }
  void SkipLine(int line) {
    while (pos_ < tokens_.size() && tokens_[pos_].line == line) ++pos_;
  }

  const std::string& path_;
  std::string_view text_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
};

std::uint32_t U32le(const unsigned char* b) {
  return static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
         (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}
double F32le(const unsigned char* b) { return static_cast<double>(std::bit_cast<float>(U32le(b))); }

std::string TriangleAt(std::uint64_t k, std::uint64_t n) {
  return "triangle " + std::to_string(k + 1) + " of " + std::to_string(n) + " (at byte " +
         std::to_string(kStlHeader + kStlRecord * k) + ")";
}

void ParseBinaryStl(const std::string& path, const std::string& bytes, TriangleMesh* mesh, std::size_t* flipped_normals) {
  const std::uint64_t size = bytes.size();
  if (size < kStlHeader) {
    throw InputError({path, 0}, "binary STL of " + std::to_string(size) + " B is shorter than its 84-byte header (truncated?)");
  }
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::uint64_t n = U32le(b + 80), expected = kStlHeader + kStlRecord * n;
  if (size < expected) {
    const std::uint64_t k = (size - kStlHeader) / kStlRecord;
    throw InputError({path, 0}, "truncated binary STL: the header declares " + std::to_string(n) + " triangles (84 + 50 n = " +
                                    std::to_string(expected) + " B) but the file has " + std::to_string(size) + " B; " +
                                    TriangleAt(k, n) + " is incomplete");
  }
  if (size > expected) {
    throw InputError({path, 0}, "binary STL: the header declares " + std::to_string(n) + " triangles (84 + 50 n = " +
                                    std::to_string(expected) + " B) but the file has " + std::to_string(size) +
                                    " B (trailing bytes, or not an STL file)");
  }
  // name: the header text up to its first NUL, without a leading "solid"
  std::string_view header(bytes.data(), 80);
  header = Trim(header.substr(0, std::min<std::size_t>(header.find('\0'), 80)));
  if (header.size() >= 5 && IEquals(header.substr(0, 5), "solid")) header = Trim(header.substr(5));
  if (std::all_of(header.begin(), header.end(), [](char c) { return std::isprint(static_cast<unsigned char>(c)) != 0; })) {
    mesh->name = std::string(header);
  }
  VertexMerger merger(&mesh->vertices);
  mesh->triangles.reserve(static_cast<std::size_t>(n));
  for (std::uint64_t k = 0; k < n; ++k) {
    const unsigned char* r = b + kStlHeader + kStlRecord * k;
    const Vec3d normal{F32le(r), F32le(r + 4), F32le(r + 8)};
    std::array<Vec3d, 3> p{};
    std::array<std::int32_t, 3> tri{};
    for (std::size_t v = 0; v < 3; ++v) {
      const unsigned char* q = r + 12 + 12 * v;
      p[v] = {F32le(q), F32le(q + 4), F32le(q + 8)};
      if (!Finite(p[v])) throw InputError({path, 0}, TriangleAt(k, n) + ": vertex " + std::to_string(v + 1) + " has a non-finite coordinate");
      CheckVertexCount(path, 0, mesh->vertices.size());
      tri[v] = merger.Add(p[v]);
    }
    mesh->triangles.push_back(tri);
    if (Finite(normal) && Dot(normal, Cross(p[1] - p[0], p[2] - p[0])) < 0) ++*flipped_normals;
  }
}

// Bytes no text file holds (NUL and the C0 controls other than whitespace).
bool LooksBinary(const std::string& bytes) {
  return std::any_of(bytes.begin(), bytes.end(), [](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    return c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\v' && c != '\f';
  });
}

bool StartsWithSolid(const std::string& bytes) {
  const std::string_view t = Trim(std::string_view(bytes).substr(0, std::min<std::size_t>(bytes.size(), 256)));
  return t.size() >= 5 && IEquals(t.substr(0, 5), "solid") && (t.size() == 5 || std::isspace(static_cast<unsigned char>(t[5])));
}

// --- OBJ -------------------------------------------------------------------------------

std::vector<std::string_view> SplitWords(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t b = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > b) words.push_back(line.substr(b, i - b));
  }
  return words;
}

bool IgnoredObjStatement(std::string_view k) {
  static constexpr std::string_view kIgnored[] = {"vt", "vn", "vp", "l", "p", "s", "usemtl", "mtllib", "g", "o",
                                                  "mg", "lod", "bevel", "c_interp", "d_interp", "shadow_obj", "trace_obj",
                                                  "usemap", "maplib"};
  return std::find(std::begin(kIgnored), std::end(kIgnored), k) != std::end(kIgnored);
}

}  // namespace

TriangleMesh ReadStl(const std::string& path, std::vector<std::string>* warnings) {
  const std::string bytes = ReadWholeFile(path);
  TriangleMesh mesh;
  std::size_t flipped = 0;
  bool binary_size = false;
  if (bytes.size() >= kStlHeader) {
    const std::uint64_t n = U32le(reinterpret_cast<const unsigned char*>(bytes.data()) + 80);
    binary_size = bytes.size() == kStlHeader + kStlRecord * n;
  }
  if (binary_size && bytes.find('\0') != std::string::npos) {
    // no text file holds a NUL: binary whatever its header says (and no text parse of a large binary)
    ParseBinaryStl(path, bytes, &mesh, &flipped);
  } else if (StartsWithSolid(bytes)) {
    // ASCII unless it fails to parse and the file is binary by size or by content
    try {
      AsciiStlParser(path, bytes).Parse(&mesh, &flipped);
    } catch (const InputError&) {
      if (!binary_size && !LooksBinary(bytes)) throw;
      mesh = TriangleMesh{};
      flipped = 0;
      ParseBinaryStl(path, bytes, &mesh, &flipped);
    }
  } else if (binary_size || LooksBinary(bytes)) {
    ParseBinaryStl(path, bytes, &mesh, &flipped);
  } else {
    // text that does not begin with "solid": the ASCII parser says so at line 1
    AsciiStlParser(path, bytes).Parse(&mesh, &flipped);
  }
  CheckNotEmpty(path, mesh, "no facets");
  if (mesh.name.empty()) mesh.name = Stem(path);
  WarnDegenerate(path, mesh, warnings);
  if (warnings && flipped > 0) {
    warnings->push_back(path + ": " + std::to_string(flipped) + " of " + std::to_string(mesh.triangles.size()) +
                        " facets have a stored normal opposite to their vertex order (the vertex order is used)");
  }
  return mesh;
}

TriangleMesh ReadObj(const std::string& path, std::vector<std::string>* warnings) {
  const std::string bytes = ReadWholeFile(path);
  TriangleMesh mesh;
  struct Pending {
    int line;
    std::int64_t index;  // 1-based, beyond the vertices read by then
  };
  std::vector<Pending> forward;  // positive indices checked at the end (OBJ allows any order)
  std::size_t unknown = 0;
  std::string first_unknown;
  int first_unknown_line = 0;
  std::vector<std::int32_t> poly;
  std::string_view text(bytes);
  int line = 0;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t e = text.find('\n', at);
    if (e == std::string_view::npos) e = text.size();
    std::string_view l = text.substr(at, e - at);
    at = e + 1;
    ++line;
    if (const std::size_t hash = l.find('#'); hash != std::string_view::npos) l = l.substr(0, hash);
    const std::vector<std::string_view> w = SplitWords(l);
    if (w.empty()) continue;
    const std::string_view key = w[0];
    if (key == "v") {
      if (w.size() < 4) throw InputError({path, line}, "expected 'v x y z', found " + std::to_string(w.size() - 1) + " numbers");
      double x[3];
      for (std::size_t c = 0; c < 3; ++c) {
        if (!ParseDouble(w[c + 1], &x[c])) throw InputError({path, line}, "expected 'v x y z', found " + Shown(w[c + 1]));
        if (!std::isfinite(x[c])) throw InputError({path, line}, "non-finite coordinate " + Shown(w[c + 1]) + " in 'v x y z'");
      }
      CheckVertexCount(path, line, mesh.vertices.size());
      mesh.vertices.push_back({x[0], x[1], x[2]});
    } else if (key == "f") {
      if (w.size() < 4) {
        throw InputError({path, line}, "expected 'f v1 v2 v3 ...' (at least three vertices), found " + std::to_string(w.size() - 1));
      }
      poly.clear();
      const auto nv = static_cast<std::int64_t>(mesh.vertices.size());
      for (std::size_t c = 1; c < w.size(); ++c) {
        const std::string_view entry = w[c];
        std::int64_t idx = 0;
        if (!ParseInt(entry.substr(0, entry.find('/')), &idx)) {
          throw InputError({path, line}, "expected a vertex index ('f v1 v2 v3', 'v/vt', 'v//vn' or 'v/vt/vn'), found " + Shown(entry));
        }
        if (idx == 0) throw InputError({path, line}, "vertex index 0 in " + Shown(entry) + ": OBJ indices start at 1 (or -1 for the last vertex)");
        if (idx < 0) {
          if (-idx > nv) {
            throw InputError({path, line}, "vertex index " + std::to_string(idx) + " is out of range: only " + std::to_string(nv) +
                                               " vertices are defined before this line");
          }
          idx = nv + idx;  // 0-based
        } else {
          if (idx > std::numeric_limits<std::int32_t>::max()) {
            throw InputError({path, line}, "vertex index " + std::to_string(idx) + " is out of range");
          }
          if (idx > nv) forward.push_back({line, idx});
          idx -= 1;
        }
        poly.push_back(static_cast<std::int32_t>(idx));
      }
      for (std::size_t c = 1; c + 1 < poly.size(); ++c) mesh.triangles.push_back({poly[0], poly[c], poly[c + 1]});
    } else if (key == "o" || key == "g") {
      if (mesh.name.empty() && w.size() > 1) {
        const char* b = w[1].data();
        mesh.name = std::string(Trim(std::string_view(b, static_cast<std::size_t>(w.back().data() + w.back().size() - b))));
      }
    } else if (!IgnoredObjStatement(key)) {
      if (unknown++ == 0) first_unknown = std::string(key), first_unknown_line = line;
    }
  }
  const auto nv = static_cast<std::int64_t>(mesh.vertices.size());
  for (const Pending& p : forward) {
    if (p.index > nv) {
      throw InputError({path, p.line}, "vertex index " + std::to_string(p.index) + " is out of range: the file has " +
                                           std::to_string(nv) + " vertices");
    }
  }
  if (mesh.triangles.empty()) throw InputError({path, 0}, "no triangles: the mesh is empty (no 'f' lines)");
  if (mesh.name.empty()) mesh.name = Stem(path);
  WarnDegenerate(path, mesh, warnings);
  if (warnings && unknown > 0) {
    warnings->push_back(path + ":" + std::to_string(first_unknown_line) + ": ignored " + std::to_string(unknown) +
                        " unknown statement(s), the first " + Shown(first_unknown));
  }
  return mesh;
}

TriangleMesh ReadMesh(const std::string& path, std::vector<std::string>* warnings) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".stl") return ReadStl(path, warnings);
  if (ext == ".obj") return ReadObj(path, warnings);
  throw InputError({path, 0}, "unknown mesh format " + (ext.empty() ? std::string("(no extension)") : Shown(ext)) +
                                  ": expected a .stl or .obj file");
}

}  // namespace dtraj
