#include "io/vtk_writers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <ostream>
#include <stdexcept>

#include "io/output_writers.hpp"

namespace dtraj {
namespace {

namespace fs = std::filesystem;

void CheckArrays(const std::vector<PolyData::Array>& arrays, std::size_t n, const char* what) {
  for (const PolyData::Array& a : arrays)
    if (a.components < 1 || a.values.size() != n * static_cast<std::size_t>(a.components))
      throw std::logic_error(std::string("vtp: ") + what + " array '" + a.name + "' has " +
                             std::to_string(a.values.size()) + " values for " + std::to_string(n) + " entries");
}

void Numbers(std::ostream& os, const std::vector<double>& v) {
  for (std::size_t i = 0; i < v.size(); ++i) os << (i % 9 == 0 ? "\n" : " ") << FormatNumber(v[i]);
  os << "\n";
}

void Ints(std::ostream& os, const std::vector<std::int64_t>& v) {
  for (std::size_t i = 0; i < v.size(); ++i) os << (i % 16 == 0 ? "\n" : " ") << v[i];
  os << "\n";
}

void DataArrays(std::ostream& os, const char* tag, const std::vector<PolyData::Array>& arrays) {
  if (arrays.empty()) return;
  os << "      <" << tag << ">\n";
  for (const PolyData::Array& a : arrays) {
    os << "        <DataArray type=\"Float64\" Name=\"" << a.name << "\" NumberOfComponents=\"" << a.components
       << "\" format=\"ascii\">";
    Numbers(os, a.values);
    os << "        </DataArray>\n";
  }
  os << "      </" << tag << ">\n";
}

// connectivity and offsets of one kind of cell
void Cells(std::ostream& os, const char* tag, const std::vector<std::vector<std::int64_t>>& cells) {
  std::vector<std::int64_t> conn, offsets;
  for (const auto& c : cells) {
    conn.insert(conn.end(), c.begin(), c.end());
    offsets.push_back(static_cast<std::int64_t>(conn.size()));
  }
  os << "      <" << tag << ">\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">";
  Ints(os, conn);
  os << "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">";
  Ints(os, offsets);
  os << "        </DataArray>\n      </" << tag << ">\n";
}

}  // namespace

void WriteVtp(std::ostream& os, const PolyData& d) {
  const std::size_t cells = d.verts.size() + d.lines.size() + d.polys.size();
  CheckArrays(d.point_data, d.points.size(), "point");
  CheckArrays(d.cell_data, cells, "cell");
  const auto bad = [&](std::int64_t i) { return i < 0 || static_cast<std::size_t>(i) >= d.points.size(); };
  for (std::int64_t i : d.verts)
    if (bad(i)) throw std::logic_error("vtp: vertex of point " + std::to_string(i) + " out of range");
  for (const auto& l : d.lines)
    if (std::any_of(l.begin(), l.end(), bad)) throw std::logic_error("vtp: line point out of range");
  for (const auto& t : d.polys)
    if (std::any_of(t.begin(), t.end(), bad)) throw std::logic_error("vtp: triangle point out of range");

  os << "<?xml version=\"1.0\"?>\n"
     << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
     << "  <PolyData>\n"
     << "    <Piece NumberOfPoints=\"" << d.points.size() << "\" NumberOfVerts=\"" << d.verts.size()
     << "\" NumberOfLines=\"" << d.lines.size() << "\" NumberOfStrips=\"0\" NumberOfPolys=\"" << d.polys.size()
     << "\">\n";
  DataArrays(os, "PointData", d.point_data);
  DataArrays(os, "CellData", d.cell_data);
  std::vector<double> xyz;
  xyz.reserve(3 * d.points.size());
  for (const Vec3d& p : d.points) xyz.insert(xyz.end(), {p.x, p.y, p.z});
  os << "      <Points>\n        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">";
  Numbers(os, xyz);
  os << "        </DataArray>\n      </Points>\n";
  std::vector<std::vector<std::int64_t>> v;
  for (std::int64_t i : d.verts) v.push_back({i});
  if (!v.empty()) Cells(os, "Verts", v);
  if (!d.lines.empty()) Cells(os, "Lines", d.lines);
  if (!d.polys.empty()) {
    std::vector<std::vector<std::int64_t>> p;
    for (const auto& t : d.polys) p.push_back({t[0], t[1], t[2]});
    Cells(os, "Polys", p);
  }
  os << "    </Piece>\n  </PolyData>\n</VTKFile>\n";
}

void WriteVtpFile(const std::string& path, const PolyData& d) {
  WriteFileAtomically(path, [&](std::ostream& os) { WriteVtp(os, d); });
}

PolyData TrajectoriesPolyData(const std::vector<TrackHistory>& tracks) {
  PolyData d;
  PolyData::Array t{"t_s", 1, {}}, speed{"speed_mps", 1, {}}, alt{"altitude_m", 1, {}}, mach{"mach", 1, {}},
      qbar{"qbar_Pa", 1, {}}, wall{"wall_distance_m", 1, {}}, sample{"sample", 1, {}};
  for (const TrackHistory& tr : tracks) {
    std::vector<std::int64_t> line;
    for (const HistoryRow& r : tr.rows) {
      line.push_back(static_cast<std::int64_t>(d.points.size()));
      d.points.push_back(r.x.p_W());
      t.values.push_back(r.t_s);
      speed.values.push_back(Norm(r.x.v_W()));
      alt.values.push_back(r.altitude_m);
      mach.values.push_back(r.aero.mach);
      qbar.values.push_back(r.aero.qbar_Pa);
      wall.values.push_back(r.wall_distance_m);
    }
    d.lines.push_back(std::move(line));
    sample.values.push_back(static_cast<double>(tr.sample));
  }
  d.point_data = {t, speed, alt, mach, qbar, wall};
  d.cell_data = {sample};
  return d;
}

PolyData ImpactsPolyData(const std::vector<ImpactPoint>& points) {
  PolyData d;
  PolyData::Array sample{"sample", 1, {}}, surface{"surface", 1, {}}, kind{"kind", 1, {}},
      vn{"normal_speed_mps", 1, {}}, ke{"kinetic_energy_J", 1, {}};
  for (const ImpactPoint& p : points) {
    d.verts.push_back(static_cast<std::int64_t>(d.points.size()));
    d.points.push_back(p.p_W);
    sample.values.push_back(static_cast<double>(p.sample));
    surface.values.push_back(p.surface);
    kind.values.push_back(p.kind);
    vn.values.push_back(p.normal_speed_mps);
    ke.values.push_back(p.kinetic_energy_J);
  }
  d.point_data = {sample, surface, kind, vn, ke};
  return d;
}

PolyData ScenePolyData(const std::vector<TriangleMesh>& surfaces) {
  PolyData d;
  PolyData::Array surface{"surface", 1, {}};
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    const std::int64_t base = static_cast<std::int64_t>(d.points.size());
    d.points.insert(d.points.end(), surfaces[s].vertices.begin(), surfaces[s].vertices.end());
    for (const auto& t : surfaces[s].triangles) {
      d.polys.push_back({base + t[0], base + t[1], base + t[2]});
      surface.values.push_back(static_cast<double>(s));
    }
  }
  d.cell_data = {surface};
  return d;
}

double TracksEnd(const std::vector<TrackHistory>& tracks) {
  double t_end = 0;
  for (const TrackHistory& tr : tracks)
    if (!tr.rows.empty()) t_end = std::max(t_end, tr.rows.back().t_s);
  return t_end;
}

int AnimationFrames(double t_end_s, double dt_s) {
  if (!(dt_s > 0)) throw std::invalid_argument("animation: the frame interval must be > 0");
  const double frame_count = std::floor(t_end_s / dt_s + 1e-9) + 1;
  if (!(frame_count <= kMaxAnimationFrames)) {
    throw std::invalid_argument("animation: " + FormatNumber(frame_count) + " frames (every " + FormatNumber(dt_s) +
                                " s up to " + FormatNumber(t_end_s) + " s), more than the " +
                                FormatNumber(kMaxAnimationFrames) + " allowed");
  }
  return static_cast<int>(frame_count);
}

std::string WriteSeries(const std::string& dir, const std::string& name, int frames, double dt_s,
                        const std::function<PolyData(double)>& frame_at) {
  const fs::path sub = fs::path(dir) / name;
  fs::create_directories(sub);
  std::string pvd = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n  <Collection>\n";
  for (int f = 0; f < frames; ++f) {
    const double t = f * dt_s;
    char file[64];
    std::snprintf(file, sizeof file, "%s_%04d.vtp", name.c_str(), f);
    WriteVtpFile((sub / file).string(), frame_at(t));
    pvd += "    <DataSet timestep=\"" + FormatNumber(t) + "\" file=\"" + name + "/" + file + "\"/>\n";
  }
  pvd += "  </Collection>\n</VTKFile>\n";
  const std::string path = (fs::path(dir) / (name + ".pvd")).string();
  WriteFileAtomically(path, [&](std::ostream& os) { os << pvd; });
  return path;
}

std::string WriteBodiesSeries(const std::string& dir, const std::string& name, const std::vector<TrackHistory>& tracks,
                              double dt_s) {
  const int frames = AnimationFrames(TracksEnd(tracks), dt_s);
  std::vector<std::size_t> at(tracks.size(), 0);  // the row at or before the frame time (frames come in order)
  return WriteSeries(dir, name, frames, dt_s, [&](double t) {
    PolyData d;
    PolyData::Array sample{"sample", 1, {}}, speed{"speed_mps", 1, {}};
    for (std::size_t k = 0; k < tracks.size(); ++k) {
      const std::vector<HistoryRow>& r = tracks[k].rows;
      if (r.empty() || r.front().t_s > t) continue;
      while (at[k] + 1 < r.size() && r[at[k] + 1].t_s <= t) ++at[k];
      const HistoryRow& a = r[at[k]];
      Vec3d p = a.x.p_W(), v = a.x.v_W();
      if (at[k] + 1 < r.size()) {  // between rows: linear in time
        const HistoryRow& b = r[at[k] + 1];
        const double w = (t - a.t_s) / (b.t_s - a.t_s);
        p = p + w * (b.x.p_W() - p);
        v = v + w * (b.x.v_W() - v);
      }
      d.verts.push_back(static_cast<std::int64_t>(d.points.size()));
      d.points.push_back(p);
      sample.values.push_back(static_cast<double>(tracks[k].sample));
      speed.values.push_back(Norm(v));
    }
    d.point_data = {sample, speed};
    return d;
  });
}

}  // namespace dtraj
