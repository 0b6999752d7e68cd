// The ground track: the largest cross-range and the signed cross-range at
// downrange stations, linearly interpolated inside the crossing step.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "kernel/track.hpp"

namespace dtraj {
namespace {

struct Rows final : StationSink {
  std::vector<int> station;
  std::vector<double> value;
  void Record(int lane, int j, double c) override {
    CHECK(lane == 0);
    station.push_back(j);
    value.push_back(c);
  }
};

const TrackAxes kAxes{{1, 0, 0}, {0, 1, 0}};

TEST_CASE("A straight ground track gives its exact cross-range at every station, once") {
  // p(t) = p0 + t (3, 0.5, -1): cross-range 0.5/3 of the downrange, exactly linear
  const Vec3d p0{10, -2, 50};
  Track<double> t = StartTrack(p0);
  Rows rows;
  const TrackStations st{2.0, 5};  // stations at 2, 4, 6, 8, 10 m
  for (int i = 1; i <= 40; ++i) {
    const double s = 0.37 * i;  // steps of 1.11 m downrange: some steps pass none, none pass two
    UpdateTrack(kAxes, st, p0 + s * Vec3d{3, 0.5, -1}, true, &t, &rows);
  }
  REQUIRE(rows.station == std::vector<int>{0, 1, 2, 3, 4});
  for (int j = 0; j < 5; ++j) CHECK(rows.value[static_cast<std::size_t>(j)] == doctest::Approx(0.5 / 3 * 2 * (j + 1)).epsilon(1e-14));
  CHECK(t.max_cross_range_m == doctest::Approx(0.5 * 0.37 * 40).epsilon(1e-14));
  CHECK(t.next_station == 5.0);
}

TEST_CASE("A step over several stations records each; going back records nothing again") {
  Track<double> t = StartTrack(Vec3d{0, 0, 0});
  Rows rows;
  const TrackStations st{1.0, 10};
  UpdateTrack(kAxes, st, {3.5, -7.0, 0}, true, &t, &rows);  // passes 1, 2, 3
  REQUIRE(rows.station == std::vector<int>{0, 1, 2});
  CHECK(rows.value[0] == doctest::Approx(-2.0));
  CHECK(rows.value[2] == doctest::Approx(-6.0));
  UpdateTrack(kAxes, st, {1.0, 0.0, 0}, true, &t, &rows);   // back: nothing
  UpdateTrack(kAxes, st, {3.9, 0.0, 0}, true, &t, &rows);   // below the next station (4): nothing
  CHECK(rows.station.size() == 3);
  UpdateTrack(kAxes, st, {4.9, 1.0, 0}, true, &t, &rows);   // passes 4 between (3.9, 0) and (4.9, 1)
  REQUIRE(rows.station.size() == 4);
  CHECK(rows.value[3] == doctest::Approx(0.1));
  CHECK(t.max_cross_range_m == 7.0);
  // an inactive lane keeps its track
  UpdateTrack(kAxes, st, {9.0, 50.0, 0}, false, &t, &rows);
  CHECK(rows.station.size() == 4);
  CHECK(t.last_downrange_m == 4.9);
}

TEST_CASE("The interpolation error on a curved track is second order in the step") {
  // c(d) = 0.01 d^2 sampled every h: the chord's error at a station is at most h^2 / 4 * 0.01
  for (double h : {1.0, 0.5, 0.25}) {
    Track<double> t = StartTrack(Vec3d{0, 0, 0});
    Rows rows;
    const TrackStations st{std::sqrt(2.0), 20};
    for (double d = h; d < 30.0; d += h) UpdateTrack(kAxes, st, {d, 0.01 * d * d, 0}, true, &t, &rows);
    REQUIRE(rows.station.size() == 20);
    double worst = 0;
    for (std::size_t j = 0; j < 20; ++j) {
      const double d = static_cast<double>(j + 1) * std::sqrt(2.0);
      worst = std::max(worst, std::fabs(rows.value[j] - 0.01 * d * d));
    }
    CHECK(worst <= 0.01 * h * h / 4 * (1 + 1e-9));
    CHECK(worst > 0.0);
  }
}

}  // namespace
}  // namespace dtraj
