// Mesh readers (io/mesh_reader.hpp): a unit cube written as ASCII STL, binary
// STL (also with a header that begins with "solid") and OBJ (quads, negative
// indices, v/vt/vn entries) reads to the same indexed mesh, 8 vertices and 12
// triangles of total area 6 enclosing volume 1 (divergence theorem, so the
// winding is outward); every bad input gives an InputError naming the file
// and the line, or the triangle and byte offset.
#include <doctest/doctest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "io/mesh_reader.hpp"
#include "support/errors.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

// sums of 12 exact products of 0 and 1
constexpr double kExact = 1e-12;


double Area(const TriangleMesh& m) {
  double a = 0;
  for (const auto& t : m.triangles) {
    const Vec3d& p0 = m.vertices[static_cast<std::size_t>(t[0])];
    a += 0.5 * Norm(Cross(m.vertices[static_cast<std::size_t>(t[1])] - p0, m.vertices[static_cast<std::size_t>(t[2])] - p0));
  }
  return a;
}

// V = sum over triangles of p0 . (p1 x p2) / 6: positive for outward normals.
double Volume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) {
    v += Dot(m.vertices[static_cast<std::size_t>(t[0])],
             Cross(m.vertices[static_cast<std::size_t>(t[1])], m.vertices[static_cast<std::size_t>(t[2])])) / 6.0;
  }
  return v;
}

// --- the unit cube -------------------------------------------------------------------

// corner c at (c & 1, c >> 1 & 1, c >> 2 & 1)
Vec3d Corner(int c) { return {static_cast<double>(c & 1), static_cast<double>((c >> 1) & 1), static_cast<double>((c >> 2) & 1)}; }

// the six faces, counter-clockwise seen from outside
constexpr int kQuads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};

std::vector<std::array<Vec3d, 3>> CubeTriangles() {
  std::vector<std::array<Vec3d, 3>> t;
  for (const auto& q : kQuads) {
    t.push_back({Corner(q[0]), Corner(q[1]), Corner(q[2])});
    t.push_back({Corner(q[0]), Corner(q[2]), Corner(q[3])});
  }
  return t;
}

Vec3d UnitNormal(const std::array<Vec3d, 3>& t) {
  const Vec3d n = Cross(t[1] - t[0], t[2] - t[0]);
  return n * (1.0 / Norm(n));
}

std::string AsciiStl(const std::vector<std::array<Vec3d, 3>>& tris, const std::string& name = "cube") {
  std::ostringstream s;
  s << "solid " << name << "\n";
  for (const auto& t : tris) {
    const Vec3d n = UnitNormal(t);
    s << "  facet normal " << n.x << " " << n.y << " " << n.z << "\n    outer loop\n";
    for (const Vec3d& p : t) s << "      vertex " << p.x << " " << p.y << " " << p.z << "\n";
    s << "    endloop\n  endfacet\n";
  }
  s << "endsolid " << name << "\n";
  return s.str();
}

void PutU32(std::string* s, std::uint32_t v) {
  for (int b = 0; b < 4; ++b) s->push_back(static_cast<char>((v >> (8 * b)) & 0xff));
}
void PutF32(std::string* s, double v) { PutU32(s, std::bit_cast<std::uint32_t>(static_cast<float>(v))); }

std::string BinaryStl(const std::vector<std::array<Vec3d, 3>>& tris, const std::string& header) {
  std::string s = header.substr(0, 80);
  s.resize(80, '\0');
  PutU32(&s, static_cast<std::uint32_t>(tris.size()));
  for (const auto& t : tris) {
    const Vec3d n = UnitNormal(t);
    PutF32(&s, n.x), PutF32(&s, n.y), PutF32(&s, n.z);
    for (const Vec3d& p : t) PutF32(&s, p.x), PutF32(&s, p.y), PutF32(&s, p.z);
    s += std::string(2, '\0');  // attribute byte count
  }
  return s;
}

// Quads, relative indices, v/vt/vn and v//vn entries, and every statement that is ignored.
const char* kCubeObj = R"(# a unit cube
mtllib cube.mtl
o cube
v 0 0 0
v 1 0 0
v 0 1 0
v 1 1 0
v 0 0 1
v 1 0 1
v 0 1 1
v 1 1 1
vt 0 0
vt 1 0
vt 1 1
vn 0 0 -1
g faces
usemtl steel
s off
f 1/1/1 3/2/1 4/3/1 2/1/1
f -4//1 -3//1 -1//1 -2//1
f 1 2 6 5
f 3/1 7/2 8/3 4/1   # trailing comment
f -8 -4 -2 -6
f 2 4 8 6
)";

void CheckCube(const TriangleMesh& m) {
  CHECK(m.vertices.size() == 8);
  CHECK(m.triangles.size() == 12);
  CHECK(std::abs(Area(m) - 6.0) < kExact);
  CHECK(std::abs(Volume(m) - 1.0) < kExact);
  for (const Vec3d& p : m.vertices) {
    CHECK(((p.x == 0 || p.x == 1) && (p.y == 0 || p.y == 1) && (p.z == 0 || p.z == 1)));
  }
}

}  // namespace

TEST_CASE("mesh: ASCII STL cube reads to 8 merged vertices, 12 outward triangles") {
  TempDir dir("dtraj-mesh");
  std::vector<std::string> warnings;
  const TriangleMesh m = ReadStl(dir.Write("cube.stl", AsciiStl(CubeTriangles())), &warnings);
  CheckCube(m);
  CHECK(m.name == "cube");
  CHECK(warnings.empty());
}

TEST_CASE("mesh: ASCII STL with CRLF, upper-case keywords, signed numbers and two solids") {
  TempDir dir("dtraj-mesh");
  const auto tris = CubeTriangles();
  std::string text = AsciiStl({tris.begin(), tris.begin() + 6}, "first half") + AsciiStl({tris.begin() + 6, tris.end()}, "second");
  std::string crlf;
  for (char c : text) {
    if (c == '\n') crlf += '\r';
    crlf += (c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c;
  }
  // names keep their case only in the lower-case original; a '+' sign is accepted
  const std::size_t at = crlf.find("VERTEX 1");
  REQUIRE(at != std::string::npos);
  crlf.replace(at, 8, "VERTEX +1e0");
  const TriangleMesh m = ReadStl(dir.Write("upper.stl", crlf));
  CheckCube(m);
  CHECK(m.name == "FIRST HALF");
}

TEST_CASE("mesh: binary STL cube, also with an 80-byte header that begins with \"solid\"") {
  TempDir dir("dtraj-mesh");
  const auto tris = CubeTriangles();
  SUBCASE("plain header") {
    const TriangleMesh m = ReadStl(dir.Write("bin.stl", BinaryStl(tris, "binary cube")));
    CheckCube(m);
    CHECK(m.name == "binary cube");
  }
  SUBCASE("header begins with solid") {
    const TriangleMesh m = ReadStl(dir.Write("solid.stl", BinaryStl(tris, "solid cube exported by some CAD tool")));
    CheckCube(m);
    CHECK(m.name == "cube exported by some CAD tool");
  }
  SUBCASE("header is all \"solid\" text, no NUL") {
    const TriangleMesh m = ReadStl(dir.Write("solid80.stl", BinaryStl(tris, "solid" + std::string(75, ' '))));
    CheckCube(m);
    CHECK(m.name == "solid80");  // empty header name: the file's stem
  }
}

TEST_CASE("mesh: OBJ cube with quads, negative indices and slashes") {
  TempDir dir("dtraj-mesh");
  std::vector<std::string> warnings;
  const TriangleMesh m = ReadObj(dir.Write("cube.obj", kCubeObj), &warnings);
  CheckCube(m);
  CHECK(m.name == "cube");
  CHECK(warnings.empty());
  // a pentagon is fanned into three triangles; an unknown statement is a warning
  const TriangleMesh p = ReadObj(dir.Write("pent.obj", "v 0 0 0\nv 1 0 0\nv 1.5 1 0\nv 0.5 2 0\nv -0.5 1 0\nf 1 2 3 4 5\nbogus 1\n"), &warnings);
  CHECK(p.triangles.size() == 3);
  CHECK(std::abs(Area(p) - 2.5) < kExact);
  CHECK(p.name == "pent");
  REQUIRE(warnings.size() == 1);
  CHECK(Has(warnings[0], "pent.obj:7: ignored 1 unknown statement"));
  // CRLF line ends; the first named g gives the name when there is no o
  const TriangleMesh g = ReadObj(dir.Write("g.obj", "g\r\ng deck plate\r\nv 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\ng other\r\nf 1 2 3\r\n"));
  CHECK(g.name == "deck plate");
  CHECK(g.triangles.size() == 1);
}

TEST_CASE("mesh: ReadMesh dispatches on the extension in any case") {
  TempDir dir("dtraj-mesh");
  CheckCube(ReadMesh(dir.Write("a.STL", BinaryStl(CubeTriangles(), "x"))));
  CheckCube(ReadMesh(dir.Write("b.Obj", kCubeObj)));
  const std::string ply = dir.Write("c.ply", "ply\n");
  const std::string e = ErrorOf([&] { ReadMesh(ply); });
  CHECK(Has(e, ply + ": unknown mesh format '.ply'"));
  CHECK(Has(ErrorOf([&] { ReadMesh(dir.Write("noext", "")); }), "(no extension)"));
}

TEST_CASE("mesh: STL vertices are merged exactly (-0 = +0), zero-area triangles kept and counted") {
  TempDir dir("dtraj-mesh");
  std::vector<std::array<Vec3d, 3>> tris = {{Vec3d{0, 0, 0}, Vec3d{1, 0, 0}, Vec3d{0, 1, 0}},
                                            {Vec3d{-0.0, 0, 0}, Vec3d{0, 1, 0}, Vec3d{0, 0, 1}},
                                            {Vec3d{1e-300, 0, 0}, Vec3d{1, 0, 0}, Vec3d{0, 0, 1}}};
  std::vector<std::string> warnings;
  const TriangleMesh m = ReadStl(dir.Write("merge.stl", AsciiStl(tris)), &warnings);
  CHECK(m.vertices.size() == 5);  // 1e-300 is not 0
  CHECK(warnings.empty());

  // degenerate only: no error, one warning with the count
  std::vector<std::array<Vec3d, 3>> flat = {{Vec3d{0, 0, 0}, Vec3d{1, 0, 0}, Vec3d{2, 0, 0}},
                                            {Vec3d{0, 0, 0}, Vec3d{0, 0, 0}, Vec3d{0, 1, 0}}};
  std::string text = "solid flat\n";
  for (const auto& t : flat) {
    text += "facet normal 0 0 0\nouter loop\n";
    for (const Vec3d& p : t) text += "vertex " + std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + "\n";
    text += "endloop\nendfacet\n";
  }
  text += "endsolid\n";
  warnings.clear();
  const std::string flat_path = dir.Write("flat.stl", text);
  const TriangleMesh d = ReadStl(flat_path, &warnings);
  CHECK(d.triangles.size() == 2);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0] == flat_path + ": 2 of 2 triangles have zero area (kept)");
  CHECK_NOTHROW(ReadStl(flat_path));  // warnings are optional
}

TEST_CASE("mesh: a stored facet normal against the vertex order is a warning; the vertex order wins") {
  TempDir dir("dtraj-mesh");
  std::string text = AsciiStl(CubeTriangles());
  const std::size_t at = text.find("facet normal 0 0 -1");
  REQUIRE(at != std::string::npos);
  text.replace(at, 19, "facet normal 0 0 1");
  std::vector<std::string> warnings;
  const TriangleMesh m = ReadStl(dir.Write("flip.stl", text), &warnings);
  CHECK(std::abs(Volume(m) - 1.0) < kExact);
  REQUIRE(warnings.size() == 1);
  CHECK(Has(warnings[0], "1 of 12 facets have a stored normal opposite"));
}

TEST_CASE("mesh: unreadable and empty files") {
  TempDir dir("dtraj-mesh");
  const std::string missing = dir / "missing.stl";
  CHECK(Has(ErrorOf([&] { ReadStl(missing); }), missing + ": cannot open"));
  CHECK(Has(ErrorOf([&] { ReadObj(dir / "missing.obj"); }), "missing.obj: cannot open"));
  CHECK(Has(ErrorOf([&] { ReadStl(dir.path().string()); }), "is a folder"));

  const std::string ascii = dir.Write("empty_a.stl", "solid nothing\nendsolid nothing\n");
  CHECK(Has(ErrorOf([&] { ReadStl(ascii); }), ascii + ": no triangles: the mesh is empty"));
  const std::string bin = dir.Write("empty_b.stl", BinaryStl({}, "nothing"));
  CHECK(Has(ErrorOf([&] { ReadStl(bin); }), bin + ": no triangles"));
  const std::string zero = dir.Write("zero.stl", "");
  CHECK(Has(ErrorOf([&] { ReadStl(zero); }), zero + ":1: expected 'solid NAME', found an empty file"));
  const std::string obj = dir.Write("empty.obj", "# only vertices\nv 0 0 0\nv 1 0 0\n");
  CHECK(Has(ErrorOf([&] { ReadObj(obj); }), obj + ": no triangles"));
}

TEST_CASE("mesh: non-finite coordinates name the line or the triangle") {
  TempDir dir("dtraj-mesh");
  std::string text = AsciiStl(CubeTriangles());
  // line 1 solid, 2 facet, 3 outer loop, 4-6 vertices: the second vertex of the first facet
  const std::size_t l5 = text.find("vertex", text.find("vertex") + 1);
  text.replace(l5, 8, "vertex nan");
  const std::string a = dir.Write("nan.stl", text);
  CHECK(Has(ErrorOf([&] { ReadStl(a); }), a + ":5: non-finite coordinate 'nan' in 'vertex x y z'"));

  auto tris = CubeTriangles();
  tris[1][2].y = std::numeric_limits<double>::infinity();
  const std::string b = dir.Write("inf.stl", BinaryStl(tris, "inf"));
  CHECK(Has(ErrorOf([&] { ReadStl(b); }), b + ": triangle 2 of 12 (at byte 134): vertex 3 has a non-finite coordinate"));

  const std::string o = dir.Write("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n");
  CHECK(Has(ErrorOf([&] { ReadObj(o); }), o + ":3: non-finite coordinate 'inf'"));
}

TEST_CASE("mesh: truncated and overlong binary STL name the triangle and byte") {
  TempDir dir("dtraj-mesh");
  const std::string full = BinaryStl(CubeTriangles(), "cube");
  const std::string cut = dir.Write("cut.stl", full.substr(0, full.size() - 7));
  const std::string e = ErrorOf([&] { ReadStl(cut); });
  CHECK(Has(e, cut + ": truncated binary STL: the header declares 12 triangles (84 + 50 n = 684 B) but the file has 677 B"));
  CHECK(Has(e, "triangle 12 of 12 (at byte 634) is incomplete"));

  // a truncated binary whose header begins with "solid" is still reported as binary
  const std::string solid = BinaryStl(CubeTriangles(), "solid cube");
  const std::string cut2 = dir.Write("cut2.stl", solid.substr(0, 84 + 50 * 3 + 10));
  CHECK(Has(ErrorOf([&] { ReadStl(cut2); }), cut2 + ": truncated binary STL"));
  CHECK(Has(ErrorOf([&] { ReadStl(cut2); }), "triangle 4 of 12 (at byte 234)"));

  const std::string header = dir.Write("header.stl", full.substr(0, 40));
  CHECK(Has(ErrorOf([&] { ReadStl(header); }), header + ": binary STL of 40 B is shorter than its 84-byte header"));

  const std::string longer = dir.Write("long.stl", full + "junk");
  CHECK(Has(ErrorOf([&] { ReadStl(longer); }), longer + ": binary STL: the header declares 12 triangles"));
}

TEST_CASE("mesh: malformed ASCII STL says what was expected, with the line") {
  TempDir dir("dtraj-mesh");
  const std::string good = AsciiStl(CubeTriangles());
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const std::size_t at = t.find(from);
    REQUIRE(at != std::string::npos);
    t.replace(at, from.size(), to);
    return t;
  };
  const std::string two = dir.Write("two.stl", replaced("      vertex 0 1 0\n", "      vertex 0 1\n"));
  CHECK(Has(ErrorOf([&] { ReadStl(two); }), two + ":6: expected 'vertex x y z', found 'vertex'"));
  const std::string four = dir.Write("four.stl", replaced("    endloop\n", "      vertex 0 0 0\n    endloop\n"));
  CHECK(Has(ErrorOf([&] { ReadStl(four); }), four + ":7: expected 'endloop' after the facet's three vertices, found 'vertex'"));
  const std::string word = dir.Write("word.stl", replaced("outer loop", "outer space"));
  CHECK(Has(ErrorOf([&] { ReadStl(word); }), word + ":3: expected 'outer loop', found 'space'"));
  const std::string end = dir.Write("end.stl", good.substr(0, good.rfind("endsolid")));
  CHECK(Has(ErrorOf([&] { ReadStl(end); }), end + ":85: expected 'facet normal nx ny nz' or 'endsolid', found the end of the file"));
  const std::string text = dir.Write("text.stl", "this is not an STL file, just some words that are long enough to pass the 84 byte header\n");
  CHECK(Has(ErrorOf([&] { ReadStl(text); }), text + ":1: expected 'solid NAME', found 'this'"));
}

TEST_CASE("mesh: OBJ errors: malformed lines, index 0 and out of range") {
  TempDir dir("dtraj-mesh");
  const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const auto err = [&](const std::string& name, const std::string& body) {
    const std::string p = dir.Write(name, head + body);
    return std::make_pair(p, ErrorOf([&] { ReadObj(p); }));
  };
  {
    const auto [p, e] = err("v.obj", "v 1 2\nf 1 2 3\n");
    CHECK(Has(e, p + ":4: expected 'v x y z', found 2 numbers"));
  }
  {
    const auto [p, e] = err("vx.obj", "v 1 2 x\n");
    CHECK(Has(e, p + ":4: expected 'v x y z', found 'x'"));
  }
  {
    const auto [p, e] = err("f.obj", "f 1 a 3\n");
    CHECK(Has(e, p + ":4: expected a vertex index"));
  }
  {
    const auto [p, e] = err("f2.obj", "f 1 2\n");
    CHECK(Has(e, p + ":4: expected 'f v1 v2 v3 ...' (at least three vertices)"));
  }
  {
    const auto [p, e] = err("zero.obj", "f 0 1 2\n");
    CHECK(Has(e, p + ":4: vertex index 0"));
  }
  {
    const auto [p, e] = err("big.obj", "f 1 2 3\nf 1 2 9\n");
    CHECK(Has(e, p + ":5: vertex index 9 is out of range: the file has 3 vertices"));
  }
  {
    const auto [p, e] = err("neg.obj", "f -1 -2 -4\n");
    CHECK(Has(e, p + ":4: vertex index -4 is out of range: only 3 vertices are defined before this line"));
  }
  // a positive index may name a vertex defined further down
  const std::string fwd = dir.Write("fwd.obj", "f 1 2 3\n" + head);
  CHECK(ReadObj(fwd).triangles.size() == 1);
}

}  // namespace dtraj::test
