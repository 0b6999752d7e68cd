// The statistics tables: CSV columns and values, the HDF5 file's groups and
// attributes, unsafe surface names, atomic writing.
#include "io/statistics_writers.hpp"

#include <doctest/doctest.h>

#include <filesystem>

#include "io/csv_table.hpp"
#include "support/h5_strings.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

EnsembleStatistics Small() {
  StatisticsInput in;
  in.release_names = {"r"};
  in.debris_names = {"d"};
  in.surface_names = {"deck/top"};
  in.samples = 4;
  in.bin_m = 2.0;
  for (int k = 0; k < 4; ++k) {
    SampleRecord s;
    s.sample = k;
    s.status = k < 2 ? LaneStatus::kGround : LaneStatus::kAtRest;
    s.p_end_W = {1.0 * k, 0.0, 0.0};
    in.records.push_back(s);
  }
  in.contacts.push_back({2, 0, ContactKind::kAtRest, {3, 1, 10}, {0, 0, 1}});
  EnsembleStatistics st = ComputeStatistics(in);
  // one drawn input, x = 0 1 2 3: the ground ends (samples 0, 1) are its low half
  DriverInput d{{"dx_m"}, {{}}, {0, 1, 2, 3}};
  st.drivers = ComputeDrivers(d, SampleEvents(in));
  return st;
}

TEST_CASE("Statistics tables are written as CSV and HDF5 with the documented columns") {
  TempDir dir;
  const EnsembleStatistics s = Small();
  const std::vector<std::string> files = WriteStatistics(dir.path().string(), "pad", s);
  CHECK(files.size() == 9);  // probabilities, envelope, planes, zones, energies, drivers, two density tables, statistics.h5
  for (const std::string& f : files) CHECK(std::filesystem::exists(f));
  CHECK_FALSE(std::filesystem::exists(dir / "probabilities.csv.tmp"));

  const CsvTable p = CsvTable::Read(dir / "probabilities.csv");
  CHECK(p.columns() == std::vector<std::string>{"group", "group_name", "event", "name", "count", "samples", "p", "lo95",
                                                "hi95"});
  bool ground = false;
  for (const CsvTable::Row& r : p.rows()) {
    if (r.fields[0] == "all" && r.fields[2] == "hit" && r.fields[3] == "ground") {
      ground = true;
      CHECK(*p.Number(r, 4) == 2.0);
      CHECK(*p.Number(r, 5) == 4.0);
      CHECK(*p.Number(r, 6) == 0.5);
      CHECK(*p.Number(r, 7) == doctest::Approx(WilsonInterval(2, 4).lo).epsilon(1e-15));
    }
  }
  CHECK(ground);
  CHECK(std::filesystem::exists(dir / "impacts_deck_top.csv"));  // '/' made safe
  const CsvTable g = CsvTable::Read(dir / "impacts_ground.csv");
  CHECK(g.columns() == std::vector<std::string>{"iu", "iv", "u_m", "v_m", "count", "density_per_m2"});
  REQUIRE(g.rows().size() == 1);  // ends at x = 0 and 1 m, one 2 m bin
  CHECK(*g.Number(g.rows()[0], 4) == 2.0);
  CHECK(*g.Number(g.rows()[0], 5) == doctest::Approx(2.0 / (4 * 2.0 * 2.0)));
  const CsvTable e = CsvTable::Read(dir / "energies.csv");
  CHECK(e.columns() == std::vector<std::string>{"surface", "debris", "impacts", "threshold_J", "above", "q5_J", "q25_J",
                                                "q50_J", "q75_J", "q95_J", "max_J"});
  const CsvTable d = CsvTable::Read(dir / "drivers.csv");
  CHECK(d.columns() == std::vector<std::string>{"event", "name", "parameter", "samples_with_event", "samples", "bins",
                                                "first_order_index", "null_sd", "rank", "q5_event", "q25_event",
                                                "q50_event", "q75_event", "q95_event", "q5_all", "q25_all", "q50_all",
                                                "q75_all", "q95_all", "category", "category_share_event",
                                                "category_share_all"});
  // hit ground (samples 0, 1), hit deck/top (2) and end at_rest (2, 3); end ground repeats hit ground: left out
  REQUIRE(d.rows().size() == 3);
  const CsvTable::Row& ground_row = d.rows()[0];
  CHECK(ground_row.fields[0] == "hit");
  CHECK(ground_row.fields[1] == "ground");
  CHECK(ground_row.fields[2] == "dx_m");
  CHECK(*d.Number(ground_row, 3) == 2.0);
  CHECK(*d.Number(ground_row, 5) == 2.0);  // 4 samples: 2 bins, {0, 1} and {2, 3}
  CHECK(*d.Number(ground_row, 6) == doctest::Approx(2.0 / 3.0));  // pure bins: 1 - 1/3
  CHECK(*d.Number(ground_row, 8) == 1.0);
  CHECK(*d.Number(ground_row, 11) == 0.5);  // median of 0 and 1
  CHECK(*d.Number(ground_row, 16) == 1.5);  // median of all
}

TEST_CASE("The HDF5 file holds the same tables with the plane of each density") {
  TempDir dir;
  WriteStatistics(dir.path().string(), "pad", Small());
  const h5::File f(dir / "statistics.h5");
  CHECK(ReadStrings(f.id(), "/", "case") == std::vector<std::string>{"pad"});
  CHECK(ReadStrings(f.id(), "/probabilities/name").size() == f.ReadReals("/probabilities/p").size());
  CHECK(f.Exists("/envelope/q50_m"));
  CHECK(f.Exists("/drivers/first_order_index"));
  CHECK(ReadStrings(f.id(), "/drivers/parameter").front() == "dx_m");
  CHECK(f.Exists("/impacts/ground/density_per_m2"));
  CHECK(f.Exists("/impacts/deck_top/count"));
  CHECK(ReadStrings(f.id(), "/impacts/ground", "columns").front() == "iu");
}

}  // namespace
}  // namespace dtraj::test
