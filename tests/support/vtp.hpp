// Reads back a VTK XML PolyData file (ASCII data arrays), written from the
// VTK file-format specification rather than from dtraj's writer: the piece's
// counts from its attributes, and every DataArray by section and name.
#pragma once

#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace dtraj::test {

struct Vtp {
  long points = -1, verts = -1, lines = -1, polys = -1;
  // "Points/Points", "PointData/t_s", "Lines/connectivity", "CellData/sample", ...
  std::map<std::string, std::vector<double>> arrays;
  std::map<std::string, int> components;

  const std::vector<double>& at(const std::string& key) const {
    const auto it = arrays.find(key);
    if (it == arrays.end()) throw std::runtime_error("vtp: no array " + key);
    return it->second;
  }
};

inline std::string XmlAttribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t p = tag.find(key);
  if (p == std::string::npos) return "";
  const std::size_t b = p + key.size(), e = tag.find('"', b);
  return tag.substr(b, e - b);
}

inline Vtp ParseVtp(const std::string& text) {
  Vtp v;
  if (text.rfind("<?xml", 0) != 0) throw std::runtime_error("vtp: no XML declaration");
  if (text.find("<VTKFile type=\"PolyData\"") == std::string::npos) throw std::runtime_error("vtp: not PolyData");
  const std::size_t piece = text.find("<Piece ");
  if (piece == std::string::npos) throw std::runtime_error("vtp: no Piece");
  const std::string ptag = text.substr(piece, text.find('>', piece) - piece);
  v.points = std::stol(XmlAttribute(ptag, "NumberOfPoints"));
  v.verts = std::stol(XmlAttribute(ptag, "NumberOfVerts"));
  v.lines = std::stol(XmlAttribute(ptag, "NumberOfLines"));
  v.polys = std::stol(XmlAttribute(ptag, "NumberOfPolys"));
  const char* sections[] = {"PointData", "CellData", "Points", "Verts", "Lines", "Polys"};
  for (const char* s : sections) {
    const std::size_t open = text.find(std::string("<") + s + ">");
    if (open == std::string::npos) continue;
    const std::size_t close = text.find(std::string("</") + s + ">", open);
    if (close == std::string::npos) throw std::runtime_error(std::string("vtp: unclosed ") + s);
    for (std::size_t p = text.find("<DataArray", open); p < close; p = text.find("<DataArray", p + 1)) {
      const std::size_t end_tag = text.find('>', p);
      const std::string tag = text.substr(p, end_tag - p);
      if (XmlAttribute(tag, "format") != "ascii") throw std::runtime_error("vtp: non-ascii array");
      const std::size_t body_end = text.find("</DataArray>", end_tag);
      std::istringstream in(text.substr(end_tag + 1, body_end - end_tag - 1));
      std::vector<double> values;
      for (std::string tok; in >> tok;) values.push_back(std::stod(tok));
      const std::string key = std::string(s) + "/" + XmlAttribute(tag, "Name");
      v.arrays[key] = std::move(values);
      const std::string nc = XmlAttribute(tag, "NumberOfComponents");
      v.components[key] = nc.empty() ? 1 : std::stoi(nc);
    }
  }
  return v;
}

}  // namespace dtraj::test
