// The lift-off demo (examples/liftoff) at reduced size: a rising vehicle hit
// by debris shed from the tower and from its own skin; P(hit vehicle) and the
// riskiest release-time window printed, contacts recorded in the vehicle's
// frame, and the vehicle moving in the ParaView series.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "io/csv_table.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"
#include "support/vtp.hpp"

namespace dtraj::test {
namespace {

const std::string kLiftoff = std::string(DTRAJ_SOURCE_DIR) + "/examples/liftoff";

bool Has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

TEST_CASE("app lift-off demo: P(hit vehicle), the riskiest release time, contacts in the vehicle's frame") {
  TempDir dir;
  const Result r = Dtraj(dir, "run " + Quote(kLiftoff + "/case.toml") + " --samples 600 --out " + Quote(dir / "out"));
  REQUIRE_MESSAGE(r.status == 0, r.err);
  CHECK(Has(r.out, "600 samples of 6 releases"));
  CHECK(Has(r.out, "hit    vehicle"));
  CHECK(Has(r.out, "energy vehicle > 20 J"));
  CHECK(Has(r.out, "riskiest release-time window per surface (highest P(hit)):"));
  CHECK(Has(r.out, "  vehicle       released in ["));

  // every vehicle contact lies on the vehicle as it is in its own frame: the
  // cylinder of radius 3.7 m from 14 m to 75 m, its cone to 85 m, its base
  const CsvTable ev = CsvTable::Read(dir / "out/events.csv");
  const int surface = ev.Find("surface"), t = ev.Find("t_s"), x = ev.Find("x_S_m"), y = ev.Find("y_S_m"),
            z = ev.Find("z_S_m"), zw = ev.Find("z_m");
  int on_vehicle = 0, above_start = 0;
  for (const CsvTable::Row& row : ev.rows()) {
    if (row.fields[static_cast<std::size_t>(surface)] != "vehicle") continue;
    ++on_vehicle;
    const double rad = std::hypot(*ev.Number(row, x), *ev.Number(row, y)), zs = *ev.Number(row, z);
    CHECK(zs >= 14.0 - 1e-3);
    CHECK(zs <= 85.0 + 1e-3);
    CHECK(rad <= 3.7 + 1e-3);
    if (zs < 75.0 && zs > 14.0 + 1e-3) CHECK(rad >= 3.7 * std::cos(3.14159265358979 / 48) - 1e-3);  // on the 48-sided wall
    // in W the vehicle has risen by a t^2 / 2 since T0 = 0
    const double tt = *ev.Number(row, t);
    CHECK(*ev.Number(row, zw) == doctest::Approx(zs + 0.5 * 11.8 * tt * tt).epsilon(1e-9));
    above_start += *ev.Number(row, zw) > zs + 1.0;
  }
  CHECK(on_vehicle > 10);
  CHECK(above_start > 0);

  // the vehicle rises in paraview/surfaces.pvd
  const std::string pvd = ReadText(dir / "out/paraview/surfaces.pvd");
  CHECK(Has(pvd, "surfaces/surfaces_0000.vtp"));
  CHECK(Has(pvd, "surfaces/surfaces_0030.vtp"));
  auto top = [&](const char* file) {
    const Vtp v = ParseVtp(ReadText(dir / (std::string("out/paraview/surfaces/") + file)));
    const std::vector<double>& p = v.at("Points/Points");
    double z_max = -1e300;
    for (std::size_t i = 2; i < p.size(); i += 3) z_max = std::max(z_max, p[i]);
    return z_max;
  };
  CHECK(top("surfaces_0000.vtp") == doctest::Approx(90.0));         // the tower's top; the vehicle's nose is at 85 m
  CHECK(top("surfaces_0030.vtp") == doctest::Approx(85.0 + 0.5 * 11.8 * 9.0));  // 3 s after T0
}

}  // namespace
}  // namespace dtraj::test
