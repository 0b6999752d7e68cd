// ParaView files of a run (VTK XML PolyData, ASCII, readable by ParaView and
// any VTK reader), each written atomically:
//   trajectories.vtp  one polyline per trajectory history, with per-point time, speed,
//                     altitude, Mach, dynamic pressure and wall distance, per-line sample
//   impacts.vtp       one vertex per surface contact and ground impact, with sample, surface
//                     index, kind, normal speed and kinetic energy
//   scene.vtp         the facility surfaces' triangles, with the surface index per triangle
//   bodies.pvd        a time series (bodies/bodies_NNNN.vtp) of the history samples' positions,
//                     for animation
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.hpp"
#include "kernel/trajectory.hpp"
#include "model/checks.hpp"

namespace dtraj {

// A polygonal data set: points, then vertices, lines and polygons (cells in
// that order), with named per-point and per-cell arrays (components x values).
struct PolyData {
  struct Array {
    std::string name;
    int components = 1;
    std::vector<double> values;  // points (or cells) x components
  };
  std::vector<Vec3d> points;
  std::vector<std::int64_t> verts;                    // one point per vertex cell
  std::vector<std::vector<std::int64_t>> lines;       // polylines
  std::vector<std::array<std::int64_t, 3>> polys;     // triangles
  std::vector<Array> point_data, cell_data;
};

// The .vtp text of a data set; numbers in shortest round-trip form. Throws
// std::logic_error for arrays of the wrong size.
void WriteVtp(std::ostream& os, const PolyData& d);
void WriteVtpFile(const std::string& path, const PolyData& d);

// One trajectory history (a scalar replay, kernel/trajectory.hpp).
struct TrackHistory {
  std::int64_t sample = 0;
  std::vector<HistoryRow> rows;
};

// A contact or ground impact as a point.
struct ImpactPoint {
  Vec3d p_W{0, 0, 0};
  std::int64_t sample = 0;
  int surface = -1;  // -1: the ground
  int kind = 0;      // ContactKind, or ContactKind::kImpact for the ground
  double normal_speed_mps = 0, kinetic_energy_J = 0;
};

PolyData TrajectoriesPolyData(const std::vector<TrackHistory>& tracks);
PolyData ImpactsPolyData(const std::vector<ImpactPoint>& points);
PolyData ScenePolyData(const std::vector<TriangleMesh>& surfaces);

// kMaxAnimationFrames (model/checks.hpp): the most frames a bodies series may have.

// The last time of any track (0 without rows).
double TracksEnd(const std::vector<TrackHistory>& tracks);

// The frames of a series at 0, dt, 2 dt ... up to t_end. Throws
// std::invalid_argument for dt <= 0 or more than kMaxAnimationFrames.
int AnimationFrames(double t_end_s, double dt_s);

// Writes dir/NAME.pvd and dir/NAME/NAME_NNNN.vtp, frame f being
// frame_at(f dt) (called in order). Returns the .pvd path.
std::string WriteSeries(const std::string& dir, const std::string& name, int frames, double dt_s,
                        const std::function<PolyData(double)>& frame_at);

// The bodies series: the positions of every track at times 0, dt, 2 dt ...
// up to the last track's end (a track that has ended stays at its end point;
// one not yet released is absent). Returns the .pvd path. Throws
// std::invalid_argument, writing nothing, for more than kMaxAnimationFrames.
std::string WriteBodiesSeries(const std::string& dir, const std::string& name, const std::vector<TrackHistory>& tracks,
                              double dt_s);

}  // namespace dtraj
