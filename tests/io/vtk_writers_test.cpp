// ParaView files: what is written reads back (points, cells, arrays), bad
// data sets are refused, and the bodies' time series interpolates in time.
#include "io/vtk_writers.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "support/temp_dir.hpp"
#include "support/vtp.hpp"

namespace dtraj::test {
namespace {

HistoryRow Row(double t, Vec3d p, Vec3d v) {
  HistoryRow r{};
  r.t_s = t;
  r.x.s[0] = p.x, r.x.s[1] = p.y, r.x.s[2] = p.z;
  r.x.s[3] = v.x, r.x.s[4] = v.y, r.x.s[5] = v.z;
  r.x.s[6] = 1.0;
  r.altitude_m = p.z;
  r.wall_distance_m = 2.5;
  return r;
}

std::string Text(const PolyData& d) {
  std::ostringstream os;
  WriteVtp(os, d);
  return os.str();
}

TEST_CASE("Trajectories become polylines with per-point fields that read back") {
  std::vector<TrackHistory> tracks = {
      {4, {Row(0, {0, 0, 10}, {1, 0, 0}), Row(1, {1, 0, 5}, {1, 0, -10}), Row(2, {2, 0, 0}, {3, 4, 0})}},
      {9, {Row(0, {5, 5, 5}, {0, 0, 0}), Row(0.5, {5, 5, 4}, {0, 0, -2})}}};
  const Vtp v = ParseVtp(Text(TrajectoriesPolyData(tracks)));
  CHECK(v.points == 5);
  CHECK(v.lines == 2);
  CHECK(v.verts == 0);
  CHECK(v.at("Points/Points").size() == 15);
  CHECK(v.at("Points/Points")[5] == 5.0);  // z of the second point
  CHECK(v.at("Lines/connectivity") == std::vector<double>{0, 1, 2, 3, 4});
  CHECK(v.at("Lines/offsets") == std::vector<double>{3, 5});
  CHECK(v.at("PointData/speed_mps")[2] == 5.0);
  CHECK(v.at("PointData/t_s")[4] == 0.5);
  CHECK(v.at("CellData/sample") == std::vector<double>{4, 9});
}

TEST_CASE("Impacts become vertices; the scene keeps its triangles and surface indices") {
  const Vtp imp = ParseVtp(Text(ImpactsPolyData({{{1, 2, 3}, 7, 0, 2, 4.5, 10.0}, {{-1, 0, 0}, 8, -1, 2, 3.0, 1.0}})));
  CHECK(imp.points == 2);
  CHECK(imp.verts == 2);
  CHECK(imp.at("Verts/connectivity") == std::vector<double>{0, 1});
  CHECK(imp.at("PointData/surface") == std::vector<double>{0, -1});
  CHECK(imp.at("PointData/normal_speed_mps")[0] == 4.5);

  TriangleMesh a{"deck", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}};
  TriangleMesh b{"tower", {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}}, {{0, 1, 2}, {1, 3, 2}}};
  const Vtp sc = ParseVtp(Text(ScenePolyData({a, b})));
  CHECK(sc.points == 7);
  CHECK(sc.polys == 3);
  CHECK(sc.at("Polys/connectivity") == std::vector<double>{0, 1, 2, 3, 4, 5, 4, 6, 5});
  CHECK(sc.at("CellData/surface") == std::vector<double>{0, 1, 1});
}

TEST_CASE("A data set with arrays of the wrong size or bad indices is refused") {
  PolyData d;
  d.points = {{0, 0, 0}};
  d.point_data = {{"x", 1, {1.0, 2.0}}};
  CHECK_THROWS_AS(Text(d), std::logic_error);
  d.point_data.clear();
  d.verts = {1};
  CHECK_THROWS_AS(Text(d), std::logic_error);
}

TEST_CASE("The bodies' time series: one frame per interval, positions linear in time, ended bodies stay") {
  TempDir dir;
  std::vector<TrackHistory> tracks = {{0, {Row(0, {0, 0, 0}, {2, 0, 0}), Row(1, {2, 0, 0}, {2, 0, 0})}},
                                      {1, {Row(0, {0, 5, 0}, {0, 0, 0}), Row(0.4, {0, 5, 1}, {0, 0, 0})}}};
  const std::string pvd = WriteBodiesSeries(dir.path().string(), "bodies", tracks, 0.25);
  const std::string text = ReadText(pvd);
  CHECK(text.find("timestep=\"0.75\" file=\"bodies/bodies_0003.vtp\"") != std::string::npos);
  CHECK(text.find("bodies_0005") == std::string::npos);  // frames 0..4 (t = 0 .. 1)
  const Vtp f = ParseVtp(ReadText(dir / "bodies/bodies_0002.vtp"));  // t = 0.5
  REQUIRE(f.points == 2);
  CHECK(f.at("Points/Points")[0] == doctest::Approx(1.0));  // first body halfway
  CHECK(f.at("Points/Points")[5] == doctest::Approx(1.0));  // second body at its end (t = 0.4)
  CHECK(f.at("PointData/sample") == std::vector<double>{0, 1});
}

}  // namespace
}  // namespace dtraj::test
