// Facility surface meshes from STL (ASCII and binary) and Wavefront OBJ
// files, read into an indexed TriangleMesh in the file's frame and unit.
// Every error throws InputError naming the file and the line (text), or the
// triangle and byte offset (binary STL), and what was expected.
#pragma once

#include <string>
#include <vector>

#include "geometry/triangle_mesh.hpp"
#include "io/input_error.hpp"

namespace dtraj {

// STL, ASCII or binary. A binary file may begin with "solid" (many CAD tools
// write that header), so the format is decided by the content: a file whose
// size is exactly 84 + 50 n (n = the triangle count at byte 80) is binary
// unless its text parses as ASCII STL; any other file that begins with
// "solid" is ASCII. The vertex order of each facet gives its front (counter-
// clockwise seen from outside); the stored facet normal is not used.
// Vertices with identical coordinates are merged (-0 = +0), so the mesh is
// indexed. Throws InputError when the file cannot be read, has no triangles,
// has a non-finite coordinate, is a truncated or overlong binary, or is
// malformed text ("expected 'vertex x y z'", ...). Zero-area triangles are
// kept; `warnings`, when given, receives a line counting them and a line
// counting facets whose stored normal opposes their vertex order.
TriangleMesh ReadStl(const std::string& path, std::vector<std::string>* warnings = nullptr);

// Wavefront OBJ: `v x y z [w ...]` and `f` lines. Polygons are fan-
// triangulated from their first vertex; indices may be negative (relative
// to the vertices read so far) and entries may carry texture and normal
// indices (3/1/2, 3//2). vt, vn, vp, l, p, g, o, s, usemtl and mtllib are
// ignored (the first o or g gives the name, else the file's stem); other
// statements are ignored with a warning. Vertices are kept as listed (also
// ones no face uses), so ids match the file's v lines. Throws InputError (FILE:LINE) for
// malformed lines, index 0 or out of range, non-finite coordinates, and a
// file without faces.
TriangleMesh ReadObj(const std::string& path, std::vector<std::string>* warnings = nullptr);

// ReadStl or ReadObj by the extension (.stl, .obj, in any case); InputError
// for any other extension.
TriangleMesh ReadMesh(const std::string& path, std::vector<std::string>* warnings = nullptr);

}  // namespace dtraj
