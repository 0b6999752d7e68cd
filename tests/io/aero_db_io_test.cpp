// Aero database text format: the documented example, bitwise round trips,
// and every validation error with its file, line and message.
#include "io/aero_db_io.hpp"

#include <doctest/doctest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernel/aero_sphere.hpp"
#include "kernel/config.hpp"

namespace dtraj {
namespace {

std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The example of docs/aero_format.md: the fenced block that starts with the
// magic line. Tested from the doc itself so that doc and reader agree.
std::string DocExample() {
  const std::string doc = ReadText(std::string(DTRAJ_SOURCE_DIR) + "/docs/aero_format.md");
  const std::string open = "```text\ndtraj-aero 1\n";
  const std::size_t start = doc.find(open);
  REQUIRE(start != std::string::npos);
  const std::size_t body = start + std::string("```text\n").size();
  const std::size_t end = doc.find("```", body);
  REQUIRE(end != std::string::npos);
  return doc.substr(body, end - body);
}

std::string WriteToString(const AeroDatabase& db) {
  std::ostringstream os;
  WriteAeroDatabase(db, os);
  return os.str();
}

void CheckSameBits(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
  INFO(what);
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    INFO("index " << i << ": " << a[i] << " vs " << b[i]);
    CHECK(Bits(a[i]) == Bits(b[i]));
  }
}

void CheckSameCoef(const CoefficientData& a, const CoefficientData& b, const char* name) {
  INFO(name);
  CHECK(a.present == b.present);
  CHECK(a.constant == b.constant);
  CHECK(Bits(a.value) == Bits(b.value));
  CheckSameBits(a.table, b.table, name);
}

// Every field but `source`, bit for bit.
void CheckSameDb(const AeroDatabase& a, const AeroDatabase& b) {
  CHECK(a.shape == b.shape);
  CHECK(a.provenance == b.provenance);
  CHECK(a.approximate == b.approximate);
  CHECK(Bits(a.ref_area_m2) == Bits(b.ref_area_m2));
  CHECK(Bits(a.ref_length_m) == Bits(b.ref_length_m));
  CHECK(Bits(a.p_Ref_B_m.x) == Bits(b.p_Ref_B_m.x));
  CHECK(Bits(a.p_Ref_B_m.y) == Bits(b.p_Ref_B_m.y));
  CHECK(Bits(a.p_Ref_B_m.z) == Bits(b.p_Ref_B_m.z));
  CHECK(Bits(a.rate_hat_max) == Bits(b.rate_hat_max));
  CheckSameBits(a.alpha_rad, b.alpha_rad, "alpha_rad");
  CheckSameBits(a.beta_rad, b.beta_rad, "beta_rad");
  CheckSameBits(a.mach, b.mach, "mach");
  for (std::size_t i = 0; i < a.statics.size(); ++i) CheckSameCoef(a.statics[i], b.statics[i], kStaticCoefNames[i]);
  for (std::size_t i = 0; i < a.damping.size(); ++i) CheckSameCoef(a.damping[i], b.damping[i], kDampingCoefNames[i]);
}

// A small valid file; the error tests edit single lines of it. Line numbers
// are in the comments on the right (the reader ignores them).
const std::string kBase =
    "dtraj-aero 1\n"              // 1
    "shape test body\n"           // 2
    "provenance unit test\n"      // 3
    "units SI\n"                  // 4
    "ref_area 2\n"                // 5
    "ref_length 1\n"              // 6
    "ref_point 0 0 0\n"           // 7
    "alpha_deg 3 -180 0 180\n"    // 8
    "beta_deg 2 -90 0\n"          // 9
    "mach 2 0.2 0.8\n"            // 10
    "CX table\n"                  // 11
    "  1 2 3\n"                   // 12  beta -90, Mach 0.2
    "  4 5 6\n"                   // 13  beta 0,   Mach 0.2
    "  7 8 9\n"                   // 14  beta -90, Mach 0.8
    "  10 11 12\n"                // 15  beta 0,   Mach 0.8
    "CY constant 0\n"             // 16
    "CZ constant 0\n"             // 17
    "Cl constant 0\n"             // 18
    "Cm constant 0\n"             // 19
    "Cn constant 0\n";            // 20

// kBase with line `line` (1-based) replaced by `text` (which may hold
// several lines, or be empty to delete the line).
std::string WithLine(int line, const std::string& text) {
  std::istringstream in(kBase);
  std::string out, l;
  for (int n = 1; std::getline(in, l); ++n) {
    if (n != line) {
      out += l + "\n";
    } else if (!text.empty()) {
      out += text + "\n";
    }
  }
  return out;
}
// kBase with `text` inserted before line `line`.
std::string Inserted(int line, const std::string& text) {
  std::istringstream in(kBase);
  std::string out, l;
  for (int n = 1; std::getline(in, l); ++n) {
    if (n == line) out += text + "\n";
    out += l + "\n";
  }
  return out;
}

// Parses `text` as file "t.aero" and checks that it fails at `line` (0: the
// whole file) with a message containing `phrase`.
void ExpectError(const std::string& text, int line, const std::string& phrase) {
  try {
    ParseAeroDatabase(text, "t.aero");
    FAIL("no error; expected: " << phrase);
  } catch (const InputError& e) {
    const std::string what = e.what();
    INFO("what(): " << what);
    CHECK(e.loc().file == "t.aero");
    CHECK(e.loc().line == line);
    const std::string prefix = line > 0 ? "t.aero:" + std::to_string(line) + ": " : "t.aero: ";
    CHECK(what.rfind(prefix, 0) == 0);
    CHECK(what.find(phrase) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("InputError formats FILE:LINE: message") {
  const InputError at_line(FileLoc{"a.aero", 12}, "expected a number");
  CHECK(std::string(at_line.what()) == "a.aero:12: expected a number");
  CHECK(at_line.loc().line == 12);
  const InputError whole(FileLoc{"a.aero", 0}, "missing key");
  CHECK(std::string(whole.what()) == "a.aero: missing key");
  const std::runtime_error& base = whole;  // catchable as runtime_error
  CHECK(std::string(base.what()) == "a.aero: missing key");
}

TEST_CASE("aero db: the documented example parses") {
  const AeroDatabase db = ParseAeroDatabase(DocExample(), "example.aero");
  CHECK(db.source == "example.aero");
  CHECK(db.shape == "sphere (example)");
  CHECK(db.provenance == "docs/aero_format.md example: CD = 0.5 at M 0.5, 1.0 at M 2");
  CHECK_FALSE(db.approximate);
  CHECK(db.ref_area_m2 == 0.031415926535897934);
  CHECK(db.ref_length_m == 0.2);
  CHECK(db.p_Ref_B_m.x == 0.0);
  CHECK(db.rate_hat_max == 0.5);
  REQUIRE(db.alpha_rad.size() == 5);
  REQUIRE(db.beta_rad.size() == 3);
  REQUIRE(db.mach.size() == 2);
  CHECK(db.alpha_rad.front() == -180.0 * kDegToRad);
  CHECK(db.alpha_rad[3] == 90.0 * kDegToRad);
  CHECK(db.beta_rad.back() == 90.0 * kDegToRad);
  CHECK(db.mach[1] == 2.0);
  const CoefficientData& cx = db.statics[kCX];
  CHECK(cx.present);
  CHECK_FALSE(cx.constant);
  REQUIRE(cx.table.size() == db.NumNodes());
  // Storage order alpha fastest, then beta, then Mach; the wrapped block too.
  CHECK(cx.table[db.NodeIndex(0, 1, 0)] == 0.5);
  CHECK(cx.table[db.NodeIndex(2, 1, 0)] == -0.5);
  CHECK(cx.table[db.NodeIndex(2, 1, 1)] == -1.0);
  CHECK(cx.table[db.NodeIndex(4, 1, 1)] == 1.0);
  CHECK(db.statics[kCY].table[db.NodeIndex(3, 0, 1)] == 1.0);
  CHECK(db.statics[kCZ].table[db.NodeIndex(1, 1, 0)] == 0.5);
  CHECK(db.statics[kCm].constant);
  CHECK(db.statics[kCm].value == 0.0);
  CHECK(db.damping[kCmq].present);
  CHECK(db.damping[kCmq].value == -0.05);
  CHECK_FALSE(db.damping[kClp].present);
  // The example is the sphere it claims to be: C = -CD x_w at every node.
  const double cd[] = {0.5, 1.0};
  for (std::size_t im = 0; im < 2; ++im) {
    for (std::size_t ib = 0; ib < 3; ++ib) {
      for (std::size_t ia = 0; ia < 5; ++ia) {
        const double a = db.alpha_rad[ia], b = db.beta_rad[ib];
        const std::size_t n = db.NodeIndex(ia, ib, im);
        CHECK(cx.table[n] == doctest::Approx(-cd[im] * std::cos(a) * std::cos(b)));
        CHECK(db.statics[kCY].table[n] == doctest::Approx(-cd[im] * std::sin(b)));
        CHECK(db.statics[kCZ].table[n] == doctest::Approx(-cd[im] * std::sin(a) * std::cos(b)));
      }
    }
  }
}

TEST_CASE("aero db: read(write(db)) is bitwise exact") {
  SUBCASE("documented example") {
    const AeroDatabase db = ParseAeroDatabase(DocExample(), "example.aero");
    const std::string text = WriteToString(db);
    const AeroDatabase again = ParseAeroDatabase(text, "written.aero");
    CheckSameDb(db, again);
    CHECK(WriteToString(again) == text);  // the writer is a fixed point
  }
  SUBCASE("sphere database, 5 deg steps, three Mach numbers") {
    const AeroDatabase db = MakeSphereDatabase({0.3, 0.8, 1.2}, {0.464, 0.739, 0.953}, 0.05, 0.25, 5.0,
                                               5.0, "correlation of docs/physics.md 10.4");
    CheckSameDb(db, ParseAeroDatabase(WriteToString(db), "sphere.aero"));
  }
  SUBCASE("random bit patterns and random degree ordinates") {
    std::mt19937_64 rng(12345);
    auto random_finite = [&] {
      for (;;) {
        const double x = std::bit_cast<double>(rng());
        if (std::isfinite(x)) return x;
      }
    };
    AeroDatabase db;
    db.shape = "random";
    db.provenance = "";
    db.approximate = true;
    db.ref_area_m2 = 0.1234567890123456789;
    db.ref_length_m = 3.0e-7;
    db.p_Ref_B_m = {-0.0, 1.0 / 3.0, 2.0e300};
    db.rate_hat_max = 0.3;
    std::uniform_real_distribution<double> alpha_dist(-180.0, 180.0), beta_dist(-90.0, 90.0);
    std::set<double> alpha_deg = {-180.0, 180.0}, beta_deg = {-90.0};
    while (alpha_deg.size() < 23) alpha_deg.insert(alpha_dist(rng));
    while (beta_deg.size() < 7) beta_deg.insert(beta_dist(rng));
    for (double d : alpha_deg) db.alpha_rad.push_back(d * kDegToRad);
    for (double d : beta_deg) db.beta_rad.push_back(d * kDegToRad);
    db.mach = {0.0, 0.1, 1.0 / 7.0, 5.0};
    for (auto& c : db.statics) {
      c.present = true;
      c.constant = false;
      for (std::size_t i = 0; i < db.NumNodes(); ++i) c.table.push_back(random_finite());
    }
    db.statics[kCl].constant = true;
    db.statics[kCl].table.clear();
    db.statics[kCl].value = -0.0;
    db.damping[kCnp].present = true;
    db.damping[kCnp].constant = false;
    for (std::size_t i = 0; i < db.NumNodes(); ++i) db.damping[kCnp].table.push_back(random_finite());
    db.damping[kClp] = {true, true, -1.0e-310, {}};  // a subnormal constant
    const AeroDatabase again = ParseAeroDatabase(WriteToString(db), "random.aero");
    CheckSameDb(db, again);
    CHECK(again.approximate);
    CHECK(again.provenance.empty());
  }
  SUBCASE("US header units convert to SI, and are written back in SI") {
    std::string text = WithLine(4, "units US");
    text.replace(text.find("ref_point 0 0 0"), 15, "ref_point 1 -2 0.5");
    const AeroDatabase db = ParseAeroDatabase(text, "us.aero");
    CHECK(db.ref_area_m2 == 2.0 * 0.09290304);
    CHECK(db.ref_length_m == 0.3048);
    CHECK(db.p_Ref_B_m.x == 0.3048);
    CHECK(db.p_Ref_B_m.y == -2.0 * 0.3048);
    CHECK(db.p_Ref_B_m.z == 0.5 * 0.3048);
    const std::string written = WriteToString(db);
    CHECK(written.find("units SI") != std::string::npos);
    CheckSameDb(db, ParseAeroDatabase(written, "si.aero"));
  }
}

TEST_CASE("aero db: degree ordinates print short and convert back exactly") {
  // Every 0.1 deg node comes back as its own short text, although the naive
  // rad * (180/pi) misses about one in twenty of them.
  for (int k = -1800; k <= 1800; ++k) {
    const double deg = k / 10.0;
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, deg);
    const std::string shortest(buf, r.ptr);
    INFO("deg = " << shortest);
    CHECK(FormatDegrees(deg * kDegToRad) == shortest);
  }
  // Any degree value: the printed text converts to the same radians.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> dist(-180.0, 180.0);
  int mismatches = 0;
  for (int i = 0; i < 200000; ++i) {
    const double rad = dist(rng) * kDegToRad;
    const std::string text = FormatDegrees(rad);
    double deg = 0.0;
    std::from_chars(text.data(), text.data() + text.size(), deg);
    if (Bits(deg * kDegToRad) != Bits(rad)) ++mismatches;
  }
  CHECK(mismatches == 0);
  CHECK(FormatDegrees(0.0) == "0");
  CHECK(FormatDegrees(-0.0) == "-0");
}

TEST_CASE("aero db: files, atomic write and read") {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("dtraj_aero_io_test_" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "sphere.aero").string();
  const AeroDatabase db = MakeSphereDatabase({0.0}, {0.47}, 0.01, 0.1, 15.0, 15.0, "constant CD");
  WriteAeroDatabaseFile(db, path);
  CHECK(std::filesystem::exists(path));
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
  const AeroDatabase back = ReadAeroDatabase(path);
  CHECK(back.source == path);
  CheckSameDb(db, back);
  WriteAeroDatabaseFile(back, path);  // replaces an existing file
  CheckSameDb(db, ReadAeroDatabase(path));

  CHECK_THROWS_AS(WriteAeroDatabaseFile(db, (dir / "no_such_dir" / "x.aero").string()), std::runtime_error);
  try {
    ReadAeroDatabase((dir / "missing.aero").string());
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.loc().line == 0);
    CHECK(std::string(e.what()).find("missing.aero: cannot open file") != std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("aero db: the writer refuses what cannot round-trip") {
  AeroDatabase db = ParseAeroDatabase(kBase, "t.aero");
  CHECK_NOTHROW(WriteToString(db));
  AeroDatabase bad = db;
  bad.provenance = "run #3";
  CHECK_THROWS_AS(WriteToString(bad), std::invalid_argument);
  bad = db;
  bad.shape = "";
  CHECK_THROWS_AS(WriteToString(bad), std::invalid_argument);
  bad = db;
  bad.statics[kCX].table.pop_back();
  CHECK_THROWS_AS(WriteToString(bad), std::invalid_argument);
  bad = db;
  bad.statics[kCX].table[0] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(WriteToString(bad), std::invalid_argument);
  bad = db;
  bad.statics[kCn].present = false;
  CHECK_THROWS_AS(WriteToString(bad), std::invalid_argument);
  bad = db;
  bad.alpha_rad[1] = bad.alpha_rad[0];
  CHECK_THROWS_AS(WriteToString(bad), std::invalid_argument);
  bad = db;
  bad.ref_area_m2 = 0.0;
  CHECK_THROWS_AS(WriteToString(bad), std::invalid_argument);
}

TEST_CASE("aero db: comments, blank lines, wrapping and CRLF are accepted") {
  const std::string text =
      "# leading comment\n"
      "\n"
      "dtraj-aero 1   # magic\r\n"
      "ref_area 2\r\n"
      "shape   two words  \r\n"
      "provenance\n"
      "units SI\n"
      "ref_length +1\n"
      "ref_point 0 0 .5\n"
      "mach 2\n 0.2\n # between values\n 0.8\n"
      "beta_deg 2 -90\n0\n"
      "alpha_deg 3\n-180\n0\n180\n"
      "CX table\n"
      "  1 2\n  3\n"
      "  # comment between blocks\n"
      "  4 5 6\n  7 8 9\n  10\n  11\n  12\n"
      "Cn constant 0\nCm constant 0\nCl constant 0\nCZ constant 0\nCY constant 0\n";
  const AeroDatabase db = ParseAeroDatabase(text, "t.aero");
  CHECK(db.shape == "two words");
  CHECK(db.provenance.empty());
  CHECK(db.p_Ref_B_m.z == 0.5);
  CHECK(db.statics[kCX].table == std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12});
}

TEST_CASE("aero db: validation errors name file, line and what was expected") {
  CHECK_NOTHROW(ParseAeroDatabase(kBase, "t.aero"));

  SUBCASE("magic and version") {
    ExpectError(WithLine(1, "dtraj-aer0 1"), 1, "expected 'dtraj-aero 1' as the first line");
    ExpectError(WithLine(1, "shape x"), 1, "expected 'dtraj-aero 1'");
    ExpectError(WithLine(1, "dtraj-aero 2"), 1, "unsupported format version");
    ExpectError(WithLine(1, "dtraj-aero"), 1, "unsupported format version");
    ExpectError("", 0, "empty file");
    ExpectError("# only a comment\n", 1, "empty file");
  }
  SUBCASE("unknown keyword, stray value") {
    ExpectError(Inserted(5, "colour red"), 5, "unknown keyword 'colour'");
    ExpectError(Inserted(5, "cx constant 0"), 5, "unknown keyword 'cx'");
    ExpectError(Inserted(5, "42"), 5, "unexpected value '42'");
  }
  SUBCASE("control bytes in a quoted piece are shown as \\xNN, never cutting the message") {
    // a NUL in a keyword (the message ended at it: "unknown keyword 'sha"), ESC, BEL, DEL
    const std::string nul = std::string("dtraj-aero 1\nsha") + '\0' + "pe x\n";
    ExpectError(nul, 2, "unknown keyword 'sha\\x00pe'");
    ExpectError(Inserted(5, "\x1b[2Jkey 1"), 5, "unknown keyword '\\x1b[2Jkey'");
    ExpectError(WithLine(5, "ref_area 1\x07\x7f"), 5, "expected a number, got '1\\x07\\x7f'");
    try {
      ParseAeroDatabase(nul, "t.aero");
    } catch (const InputError& e) {
      const std::string what = e.what();
      CHECK(std::string(what.c_str()) == what);  // no NUL inside: a C string shows all of it
      CHECK(what == "t.aero:2: unknown keyword 'sha\\x00pe'");
    }
  }
  SUBCASE("header keys") {
    ExpectError(WithLine(5, ""), 0, "missing required key 'ref_area'");
    ExpectError(WithLine(6, ""), 0, "missing required key 'ref_length'");
    ExpectError(WithLine(2, ""), 0, "missing required key 'shape'");
    ExpectError(WithLine(4, ""), 0, "missing required key 'units'");
    ExpectError(WithLine(7, ""), 0, "missing required key 'ref_point'");
    ExpectError(WithLine(5, "ref_area 0"), 5, "ref_area: expected a value > 0");
    ExpectError(WithLine(6, "ref_length -1"), 6, "ref_length: expected a value > 0");
    ExpectError(WithLine(5, "ref_area inf"), 5, "non-finite value 'inf'");
    ExpectError(WithLine(5, "ref_area"), 5, "ref_area: expected 1 value on the line, got 0");
    ExpectError(WithLine(5, "ref_area 1 2"), 5, "ref_area: expected 1 value on the line, got 2");
    ExpectError(WithLine(7, "ref_point 0 0"), 7, "ref_point: expected 3 values on the line, got 2");
    ExpectError(WithLine(4, "units metric"), 4, "units: expected 'SI'");
    ExpectError(WithLine(2, "shape"), 2, "shape: expected a shape name");
    ExpectError(Inserted(6, "ref_area 3"), 6, "duplicate 'ref_area' (first given on line 5)");
    ExpectError(Inserted(6, "approximate yes"), 6, "approximate: a flag, expected no value");
    ExpectError(Inserted(6, "rate_hat_max 0"), 6, "rate_hat_max: expected a value > 0");
  }
  SUBCASE("ordinates") {
    ExpectError(WithLine(8, "alpha_deg 3 -180 0 0"), 8, "alpha_deg: values must be strictly increasing");
    ExpectError(WithLine(10, "mach 2 0.8 0.2"), 10, "mach: values must be strictly increasing");
    ExpectError(WithLine(8, "alpha_deg 4 -180 0 180"), 8, "alpha_deg: expected 4 values, got 3");
    ExpectError(WithLine(8, "alpha_deg 2 -180 0 180"), 8, "alpha_deg: expected 2 values, got 3");
    ExpectError(WithLine(8, "alpha_deg 2\n-180 0\n180 190"), 8, "alpha_deg: expected 2 values, got 4");
    ExpectError(WithLine(8, "alpha_deg 3 -180\n0\n"), 8, "alpha_deg: expected 3 values, got 2");
    ExpectError(WithLine(8, "alpha_deg three -180 0 180"), 8, "alpha_deg: expected a count N");
    ExpectError(WithLine(8, "alpha_deg 0"), 8, "alpha_deg: expected a count N");
    ExpectError(WithLine(8, "alpha_deg 3 -180 0 190"), 8, "alpha_deg values must lie within [-180, 180]");
    ExpectError(WithLine(9, "beta_deg 2 -95 0"), 9, "beta_deg values must lie within [-90, 90]");
    ExpectError(WithLine(10, "mach 2 -0.2 0.8"), 10, "Mach numbers must be >= 0");
    ExpectError(WithLine(10, "mach 2 0.2 nan"), 10, "non-finite value 'nan'");
    ExpectError(WithLine(8, "alpha_deg 3 -180 zero 180"), 8, "alpha_deg: expected a number, got 'zero'");
    ExpectError(Inserted(11, "mach 1 0"), 11, "duplicate 'mach' (first given on line 10)");
    ExpectError(WithLine(10, "") + "mach 2 0.2 0.8\n", 10,
                "CX table: the ordinates alpha_deg, beta_deg and mach must come before the first table (missing: mach)");
  }
  SUBCASE("table blocks") {
    ExpectError(WithLine(12, "  1 2"), 12, "CX: expected 3 values for beta = -90 deg, Mach = 0.2, got 2");
    ExpectError(WithLine(12, "  1 2 3 4"), 12, "CX: expected 3 values for beta = -90 deg, Mach = 0.2, got 4");
    ExpectError(WithLine(13, "  4 5\n  6 7"), 13,
                "CX: expected 3 values for beta = 0 deg, Mach = 0.2, got 4 (a block may wrap");
    ExpectError(WithLine(15, "  10 11"), 15, "CX: expected 3 values for beta = 0 deg, Mach = 0.8, got 2");
    ExpectError(WithLine(15, ""), 15, "CX: table ends after 3 of 4 blocks (n_mach x n_beta = 2 x 2) of 3 values, "
                                      "before 'CY'; the next block is for beta = 0 deg, Mach = 0.8");
    ExpectError(Inserted(16, "  13 14 15"), 16, "CX: more values after the last of 4 blocks");
    ExpectError(WithLine(13, "  4 five 6"), 13, "CX: expected a number, got 'five'");
    ExpectError(WithLine(13, "  4 nan 6"), 13, "CX: non-finite value 'nan'");
    ExpectError(WithLine(13, "  4 -inf 6"), 13, "CX: non-finite value '-inf'");
    ExpectError(WithLine(13, "  4 1e999 6"), 13, "CX: value '1e999' is out of the range of a double");
    ExpectError(WithLine(11, "CX table 1"), 11, "CX table: expected the end of the line");
    ExpectError(WithLine(11, "CX tabel"), 11, "CX: expected 'constant VALUE' or 'table', got 'tabel'");
    ExpectError(WithLine(16, "CY constant"), 16, "CY constant: expected one value on the line, got 0");
    ExpectError(WithLine(16, "CY constant 1 2"), 16, "CY constant: expected one value on the line, got 2");
  }
  SUBCASE("the brief's example message, on a 19 x 19 grid") {
    std::string text = "dtraj-aero 1\nshape s\nprovenance p\nunits SI\nref_area 1\nref_length 1\n"
                       "ref_point 0 0 0\nalpha_deg 19\n";
    for (int a = -180; a <= 180; a += 20) text += std::to_string(a) + " ";
    text += "\nbeta_deg 19\n";
    for (int b = -90; b <= 90; b += 10) text += std::to_string(b) + " ";
    text += "\nmach 1 0.2\nCX table\n";  // CX table on line 13, first block on line 14
    for (int block = 0; block < 19; ++block) {
      for (int a = 0; a < (block == 0 ? 18 : 19); ++a) text += "0.1 ";
      text += "\n";
    }
    ExpectError(text, 14, "CX: expected 19 values for beta = -90 deg, Mach = 0.2, got 18");
  }
  SUBCASE("coefficients") {
    ExpectError(Inserted(17, "CY constant 1"), 17, "duplicate coefficient CY (first given on line 16)");
    ExpectError(WithLine(19, ""), 0, "missing required coefficient Cm");
    ExpectError(WithLine(16, "") , 0, "missing required coefficient CY");
    ExpectError(kBase + "Cmq constant -1\nCmq constant -2\n", 22, "duplicate coefficient Cmq (first given on line 21)");
    CHECK(ParseAeroDatabase(kBase + "Cmq constant -1\n", "t.aero").damping[kCmq].value == -1.0);
  }
  SUBCASE("truncated file") {
    const std::string text = kBase.substr(0, kBase.find("  7 8 9"));  // ends after line 13
    ExpectError(text, 13, "CX: unexpected end of file after 2 of 4 blocks");
    ExpectError(kBase.substr(0, kBase.find(" 6\n")), 13,
                "CX: expected 3 values for beta = 0 deg, Mach = 0.2, got 2 (unexpected end of file)");
    ExpectError(kBase.substr(0, kBase.find(" 0.8")), 10, "mach: expected 2 values, got 1 (unexpected end of file)");
    ExpectError(kBase.substr(0, kBase.find("CX table")), 0, "missing required coefficients CX, CY, CZ, Cl, Cm, Cn");
  }
}

TEST_CASE("aero db: info report") {
  const AeroDatabase db = ParseAeroDatabase(DocExample(), "example.aero");
  const std::string info = DescribeAeroDatabase(db);
  INFO(info);
  CHECK(info.find("shape         sphere (example)") != std::string::npos);
  CHECK(info.find("provenance    docs/aero_format.md example") != std::string::npos);
  CHECK(info.find("approximate   no") != std::string::npos);
  CHECK(info.find("alpha         5 values, -180 .. 180 deg") != std::string::npos);
  CHECK(info.find("beta          3 values, -90 .. 90 deg") != std::string::npos);
  CHECK(info.find("mach          2 values, 0.5 .. 2") != std::string::npos);
  CHECK(info.find("  CX  table     min -1  max 1") != std::string::npos);
  CHECK(info.find("  Cm  constant  0") != std::string::npos);
  CHECK(info.find("  Cmq constant  -0.05") != std::string::npos);
  CHECK(info.find("PASS alpha covers the full circle") != std::string::npos);
  CHECK(info.find("PASS beta covers -90 .. 90 deg") != std::string::npos);
  CHECK(info.find("PASS alpha-independence at beta = -90 deg") != std::string::npos);
  CHECK(info.find("PASS alpha-independence at beta = 90 deg") != std::string::npos);
  CHECK(info.find("PASS Cmq <= 0") != std::string::npos);
  CHECK(info.find("WARN") == std::string::npos);

  // kBase: alpha full, beta only -90..0; CX varies with alpha at beta = -90.
  AeroDatabase base = ParseAeroDatabase(kBase, "t.aero");
  base.damping[kCnr] = {true, true, 0.2, {}};
  const std::string warn = DescribeAeroDatabase(base);
  INFO(warn);
  CHECK(warn.find("WARN beta covers -90 .. 0 deg only") != std::string::npos);
  CHECK(warn.find("WARN alpha-independence at beta = -90 deg (max deviation across alpha: CX 2)") !=
        std::string::npos);
  CHECK(warn.find("WARN Cnr > 0 somewhere (max 0.2)") != std::string::npos);
  CHECK(warn.find("damping\n  Cnr constant  0.2") != std::string::npos);

  AeroDatabase half = ParseAeroDatabase(WithLine(8, "alpha_deg 3 0 45 90"), "t.aero");
  CHECK(DescribeAeroDatabase(half).find("WARN alpha covers 0 .. 90 deg only") != std::string::npos);
  AeroDatabase no_pole = ParseAeroDatabase(WithLine(9, "beta_deg 2 0 45"), "t.aero");
  CHECK(DescribeAeroDatabase(no_pole).find("SKIP alpha-independence") != std::string::npos);
  CHECK(DescribeAeroDatabase(no_pole).find("(none: damping terms are zero)") != std::string::npos);
}

}  // namespace dtraj
