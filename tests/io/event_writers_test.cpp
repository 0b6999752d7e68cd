// Events writers (io/event_writers.hpp): the CSV rows are exactly the
// contacts, numbers reading back bit for bit; the HDF5 file reads back
// through the C API (lengths, values, strings, attributes, column order); an
// empty table gives a header and empty datasets; files appear only when
// complete, and a failed write throws naming the path and leaves nothing.
#include <doctest/doctest.h>

#include <hdf5.h>

#include <charconv>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/h5_strings.hpp"
#include "io/csv_table.hpp"
#include "io/event_writers.hpp"
#include "io/hdf5_util.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

namespace fs = std::filesystem;

// The same bits (tells -0.0 from 0.0, and compares NaNs).
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

double ParseDouble(const std::string& s) {
  double x = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  REQUIRE_MESSAGE((r.ec == std::errc() && r.ptr == s.data() + s.size()), s);
  return x;
}

// Two samples' contacts with awkward numbers (thirds, tiny and huge values,
// -0.0, a denormal) in every numeric field.
EventTable HandMadeEvents() {
  EventTable t;
  t.case_name = "pad_drop";
  t.surface_names = {"deck", "tower", "target_plane"};
  t.sample_ids = {"sample_0", "sample_1", "sample_2"};
  auto event = [](double t_s, int surface, ContactKind kind, double s) {
    ContactEvent e;
    e.t_s = t_s;
    e.surface = surface;
    e.kind = kind;
    e.p_W = {s / 3.0, -s * 1e-17, 1e300 / s};
    e.n_W = {0.0, -0.0, 1.0 / 7.0};
    e.v_in_W = {0.1 * s, std::numeric_limits<double>::denorm_min(), -9.80665 * s};
    e.v_out_W = {0.1 * s, 2.0 / 3.0, 4.903325 * s};
    e.normal_speed_mps = 9.80665 * s;
    e.incidence_deg = 12.5 + 1.0 / s;
    e.kinetic_energy_J = 0.5 * 2.5 * s * s;
    e.tangential_speed_mps = 0.25 * s;
    e.p_S = {-s, -s, 2.0 * s};
    return e;
  };
  t.contacts = {{0, event(0.75, 0, ContactKind::kRebound, 1.0)},
                {0, event(1.0 / 3.0, 2, ContactKind::kPass, 3.0)},
                {2, event(2.25, 1, ContactKind::kImpact, 7.0)}};
  return t;
}

// The numeric columns of a contact, in EventColumns order (text columns skipped).
std::vector<double> Numbers(const SampleContact& c) {
  const ContactEvent& e = c.event;
  return {static_cast<double>(c.sample), e.t_s, e.p_W.x, e.p_W.y, e.p_W.z, e.n_W.x, e.n_W.y, e.n_W.z,
          e.v_in_W.x, e.v_in_W.y, e.v_in_W.z, e.v_out_W.x, e.v_out_W.y, e.v_out_W.z,
          e.normal_speed_mps, e.incidence_deg, e.kinetic_energy_J, e.tangential_speed_mps,
          e.p_S.x, e.p_S.y, e.p_S.z, 225.0};  // (-s, -s) bears 225 deg
}

const std::vector<std::string> kColumns = {
    "sample",     "id",         "t_s",        "surface",          "kind",          "x_m",
    "y_m",        "z_m",        "nx",         "ny",               "nz",            "vx_in_mps",
    "vy_in_mps",  "vz_in_mps",  "vx_out_mps", "vy_out_mps",       "vz_out_mps",    "normal_speed_mps",
    "incidence_deg", "kinetic_energy_J", "tangential_speed_mps", "x_S_m", "y_S_m", "z_S_m", "azimuth_S_deg"};

bool IsText(const std::string& col) { return col == "id" || col == "surface" || col == "kind"; }

// --- reading HDF5 back through the C API ----------------------------------------

// The i-th link of a group in creation order.
std::string LinkByCreationOrder(hid_t group, hsize_t i) {
  char buf[256] = {};
  const ssize_t n = H5Lget_name_by_idx(group, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, i, buf, sizeof buf, H5P_DEFAULT);
  REQUIRE(n > 0);
  return buf;
}

}  // namespace

TEST_CASE("io events: columns in the documented order") { CHECK(EventColumns() == kColumns); }

TEST_CASE("io events: CSV header and rows exactly, numbers bit for bit") {
  const EventTable t = HandMadeEvents();
  std::ostringstream os;
  WriteEventsCsv(os, t);
  const std::string text = os.str();

  std::istringstream lines(text);
  std::string line;
  REQUIRE(std::getline(lines, line));
  CHECK(line ==
        "sample,id,t_s,surface,kind,x_m,y_m,z_m,nx,ny,nz,vx_in_mps,vy_in_mps,vz_in_mps,vx_out_mps,vy_out_mps,"
        "vz_out_mps,normal_speed_mps,incidence_deg,kinetic_energy_J,tangential_speed_mps,x_S_m,y_S_m,z_S_m,azimuth_S_deg");
  // the first row spelt out (shortest round-trip text)
  REQUIRE(std::getline(lines, line));
  CHECK(line ==
        "0,sample_0,0.75,deck,rebound,0.3333333333333333,-1e-17,1e+300,0,-0,0.14285714285714285,0.1,5e-324,"
        "-9.80665,0.1,0.6666666666666666,4.903325,9.80665,13.5,1.25,0.25,-1,-1,2,225");

  const CsvTable csv = CsvTable::Parse(text, "events.csv");
  REQUIRE(csv.columns() == kColumns);
  REQUIRE(csv.rows().size() == t.contacts.size());
  const std::vector<std::string> ids = {"sample_0", "sample_0", "sample_2"};
  const std::vector<std::string> surfaces = {"deck", "target_plane", "tower"};
  const std::vector<std::string> kinds = {"rebound", "target_pass", "impact"};
  for (std::size_t r = 0; r < t.contacts.size(); ++r) {
    const std::vector<std::string>& f = csv.rows()[r].fields;
    CHECK(f[1] == ids[r]);
    CHECK(f[3] == surfaces[r]);
    CHECK(f[4] == kinds[r]);
    const std::vector<double> want = Numbers(t.contacts[r]);
    std::size_t j = 0;
    for (std::size_t c = 0; c < kColumns.size(); ++c) {
      if (IsText(kColumns[c])) continue;
      const double got = ParseDouble(f[c]);
      CHECK_MESSAGE(SameBits(got, want[j]), "row ", r, " column ", kColumns[c], ": ", f[c]);
      ++j;
    }
    CHECK(j == want.size());
  }
}

TEST_CASE("io events: HDF5 read back through the C API") {
  TempDir tmp("dtraj-ev");
  const EventTable t = HandMadeEvents();
  const std::string path = tmp / "events.h5";
  WriteEventsHdf5(path, t);
  CHECK(fs::exists(path));
  CHECK_FALSE(fs::exists(path + ".tmp"));

  const h5::File f(path);
  REQUIRE(f.IsGroup("/events"));
  const h5::Id g(H5Gopen2(f.id(), "/events", H5P_DEFAULT), H5Gclose);
  REQUIRE(g.valid());
  H5G_info_t info;
  REQUIRE(H5Gget_info(g.get(), &info) >= 0);
  REQUIRE(info.nlinks == kColumns.size());
  std::size_t j = 0;
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    const std::string ds = "/events/" + kColumns[c];
    CHECK(LinkByCreationOrder(g.get(), c) == kColumns[c]);
    CHECK(f.Length(ds) == t.contacts.size());
    if (IsText(kColumns[c])) {
      CHECK(ReadStrings(f.id(), ds).size() == t.contacts.size());
      continue;
    }
    CHECK(f.TypeClass(ds) == H5T_FLOAT);
    const std::vector<double> v = f.ReadReals(ds);
    for (std::size_t r = 0; r < t.contacts.size(); ++r) {
      CHECK_MESSAGE(SameBits(v[r], Numbers(t.contacts[r])[j]), "row ", r, " column ", kColumns[c]);
    }
    ++j;
  }
  CHECK(f.ReadReals("/events/sample") == std::vector<double>{0, 0, 2});
  CHECK(f.ReadReals("/events/t_s")[1] == 1.0 / 3.0);
  CHECK(ReadStrings(f.id(), "/events/id") == std::vector<std::string>{"sample_0", "sample_0", "sample_2"});
  CHECK(ReadStrings(f.id(), "/events/surface") == std::vector<std::string>{"deck", "target_plane", "tower"});
  CHECK(ReadStrings(f.id(), "/events/kind") == std::vector<std::string>{"rebound", "target_pass", "impact"});
  CHECK(ReadStrings(f.id(), "/events", "case") == std::vector<std::string>{"pad_drop"});
  const std::vector<std::string> version = ReadStrings(f.id(), "/events", "dtraj_version");
  REQUIRE(version.size() == 1);
  CHECK_FALSE(version[0].empty());
  CHECK(ReadStrings(f.id(), "/events", "columns") == kColumns);
  CHECK(ReadStrings(f.id(), "/events", "surfaces") == t.surface_names);
}

TEST_CASE("io events: an empty table gives a header and empty datasets") {
  TempDir tmp("dtraj-ev");
  EventTable t;
  t.case_name = "quiet";
  WriteEventsCsvFile(tmp / "events.csv", t);
  CHECK(ReadText(tmp / "events.csv") ==
        "sample,id,t_s,surface,kind,x_m,y_m,z_m,nx,ny,nz,vx_in_mps,vy_in_mps,vz_in_mps,vx_out_mps,vy_out_mps,"
        "vz_out_mps,normal_speed_mps,incidence_deg,kinetic_energy_J,tangential_speed_mps,x_S_m,y_S_m,z_S_m,"
        "azimuth_S_deg\n");
  WriteEventsHdf5(tmp / "events.h5", t);
  const h5::File f(tmp / "events.h5");
  for (const std::string& c : kColumns) CHECK(f.Length("/events/" + c) == 0);
  CHECK(f.ReadReals("/events/t_s").empty());
  CHECK(ReadStrings(f.id(), "/events/surface").empty());
  CHECK(ReadStrings(f.id(), "/events", "case") == std::vector<std::string>{"quiet"});
  CHECK(ReadStrings(f.id(), "/events", "surfaces").empty());
}

TEST_CASE("io events: files appear only when complete; a failed write throws and leaves nothing") {
  TempDir tmp("dtraj-ev");
  const EventTable t = HandMadeEvents();
  const std::string csv = tmp / "events.csv", h5 = tmp / "events.h5";
  CHECK_FALSE(fs::exists(csv));
  CHECK_FALSE(fs::exists(h5));
  WriteEventsCsvFile(csv, t);
  WriteEventsHdf5(h5, t);
  std::ostringstream os;
  WriteEventsCsv(os, t);
  CHECK(ReadText(csv) == os.str());
  // rewriting replaces the file whole, leaving no temporary behind
  EventTable one = t;
  one.contacts.resize(1);
  WriteEventsCsvFile(csv, one);
  WriteEventsHdf5(h5, one);
  CHECK(CsvTable::Read(csv).rows().size() == 1);
  CHECK(h5::File(h5).Length("/events/t_s") == 1);
  CHECK(std::vector<fs::path>(fs::directory_iterator(tmp.path()), fs::directory_iterator()).size() == 2);

  TempDir empty("dtraj-ev");
  for (const std::string& path : {empty / "no/such/folder/events.csv", empty / "no/such/folder/events.h5"}) {
    try {
      if (path.ends_with(".csv")) {
        WriteEventsCsvFile(path, t);
      } else {
        WriteEventsHdf5(path, t);
      }
      FAIL("no exception for ", path);
    } catch (const std::runtime_error& e) {
      CHECK_MESSAGE(std::string(e.what()).rfind(path + ": ", 0) == 0, e.what());
    }
  }
  CHECK(fs::is_empty(empty.path()));
}

TEST_CASE("io events: a contact without a sample id or surface name, or an unwritable name, is refused") {
  TempDir tmp("dtraj-ev");
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EventTable t = HandMadeEvents();
  t.contacts[2].event.surface = 3;
  const std::string path = tmp / "events.h5";
  CHECK(message([&] { WriteEventsHdf5(path, t); }) ==
        path + ": events: contact 2: surface 3 has no name (3 surfaces)");
  t = HandMadeEvents();
  t.contacts[1].sample = 5;
  std::ostringstream os;
  CHECK(message([&] { WriteEventsCsv(os, t); }) == "events: contact 1: sample 5 has no id (3 sample ids)");
  CHECK(os.str().empty());
  t = HandMadeEvents();
  t.surface_names[0] = "deck, north";
  CHECK(message([&] { WriteEventsCsvFile(tmp / "events.csv", t); }).find("'deck, north' holds a comma") !=
        std::string::npos);
  CHECK_NOTHROW(WriteEventsHdf5(path, t));  // any text is fine in HDF5
  CHECK(ReadStrings(h5::File(path).id(), "/events/surface")[0] == "deck, north");
  CHECK_FALSE(fs::exists(tmp / "events.csv"));
}

}  // namespace dtraj::test
