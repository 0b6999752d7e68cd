// Monte Carlo dispersions (io/dispersions.hpp, docs/case_format.md
// "[monte_carlo]" and "[dispersions]"): parsing, every validation error with
// FILE:LINE and the key, the moments and bounds of every distribution against
// their analytic values, uniformity of random attitudes on SO(3) and of rate
// directions on the sphere, and what CaseSampleSource makes of a case.
//
// Statistical checks use fixed seeds (deterministic) and tolerances of 5
// standard errors of the statistic, estimated from the sample itself where
// the analytic one is unwieldy (the variance's uses the sample's fourth
// central moment). Kolmogorov-Smirnov checks use D < 1.95 / sqrt(n), the
// 0.1% critical value.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "io/case_reader.hpp"
#include "io/dispersions.hpp"
#include "kernel/euler.hpp"
#include "support/sample_statistics.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

const std::string kSourceDir = DTRAJ_SOURCE_DIR;

constexpr const char* kAeroText = R"(dtraj-aero 1
shape test block
provenance dispersions_test
units SI
ref_area 0.02
ref_length 0.1
ref_point 0 0 0
alpha_deg 1 0
beta_deg 1 0
mach 1 0
CX constant 0
CY constant 0
CZ constant 0
Cl constant 0
Cm constant 0
Cn constant 0
)";

// Two classes, one release with nonzero rates, an ensemble of 1000.
const std::string kBase =
    "[[debris]]\n"
    "name = \"a\"\n"
    "aero = \"block.aero\"\n"
    "mass = 2.0\n"
    "inertia = [0.01, 0.02, 0.025]\n"
    "cm_offset = [0.01, -0.02, 0.03]\n"
    "[[debris]]\n"
    "name = \"b\"\n"
    "aero = \"block.aero\"\n"
    "mass = 5.0\n"
    "inertia = [0.1, 0.1, 0.1]\n"
    "[initial]\n"
    "position = [0.0, 0.0, 100.0]\n"
    "velocity = [1.0, 2.0, 3.0]\n"
    "euler_deg = [10.0, 20.0, 30.0]\n"
    "body_rates_deg = [10.0, 0.0, 0.0]\n";
const std::string kMonteCarlo =
    "[monte_carlo]\n"
    "samples = 1000\n"
    "seed = 7\n";

struct Fixture {
  TempDir dir{"dtraj-disp"};
  Fixture() { dir.Write("block.aero", kAeroText); }
  std::string WriteCase(const std::string& text) const { return dir.Write("case.toml", text); }
  Case Read(const std::string& text) const { return ReadCase(WriteCase(text)); }
  // the base case with an ensemble and these [dispersions] lines
  Case WithDispersions(const std::string& lines, const std::string& mc = kMonteCarlo) const {
    return Read(kBase + mc + "[dispersions]\n" + lines + "\n");
  }
};

int LineOf(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  if (at == std::string::npos) return 0;
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n';
  return line;
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadCase(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// Reading `text` fails with "FILE:LINE: ..." at the line holding `at`, and
// the message holds every one of `parts`.
void CheckError(const Fixture& f, const std::string& text, const std::string& at,
                const std::vector<std::string>& parts) {
  const std::string path = f.WriteCase(text);
  const std::string msg = ErrorOf(path);
  const int line = LineOf(text, at);
  REQUIRE_MESSAGE(line > 0, "test bug: '" << at << "' not in the text");
  const std::string prefix = path + ":" + std::to_string(line) + ": ";
  CHECK_MESSAGE(msg.rfind(prefix, 0) == 0, "expected prefix '" << prefix << "' in: " << msg);
  for (const std::string& p : parts) CHECK_MESSAGE(msg.find(p) != std::string::npos, "'" << p << "' not in: " << msg);
}

// An error in the base case's [dispersions] at the line `lines` starts with
void CheckDispersionError(const Fixture& f, const std::string& lines, const std::vector<std::string>& parts) {
  CheckError(f, kBase + kMonteCarlo + "[dispersions]\n" + lines + "\n", lines.substr(0, lines.find('\n')), parts);
}

// the distribution parsed from `position = { x = DIST }`
Distribution Parsed(const Fixture& f, const std::string& dist) {
  const Case c = f.WithDispersions("position = { x = " + dist + " }");
  REQUIRE(c.dispersions.position_m[0].has_value());
  return *c.dispersions.position_m[0];
}

void CheckSame(const BodyInit& a, const BodyInit& b) {
  for (int i = 0; i < BodyState<double>::kSize; ++i) CHECK(a.x0.s[i] == b.x0.s[i]);
  CHECK(a.t0_s == b.t0_s);
  CHECK(a.params.mass_kg == b.params.mass_kg);
  for (int i = 0; i < 9; ++i) {
    CHECK(a.params.I_B.m[i] == b.params.I_B.m[i]);
    CHECK(a.params.I_inv_B.m[i] == b.params.I_inv_B.m[i]);
  }
  CHECK(a.params.p_BcmRef_B.x == b.params.p_BcmRef_B.x);
  CHECK(a.params.p_BcmRef_B.y == b.params.p_BcmRef_B.y);
  CHECK(a.params.p_BcmRef_B.z == b.params.p_BcmRef_B.z);
  CHECK(a.params.aero_id == b.params.aero_id);
}

}  // namespace

// --- parsing -----------------------------------------------------------------------

TEST_CASE("io dispersions: the Monte Carlo example parses with the values it states") {
  const Case c = ReadCase(kSourceDir + "/examples/monte_carlo/case.toml");
  CHECK(c.name == "monte_carlo");
  REQUIRE(c.debris.size() == 2);
  CHECK(c.databases.size() == 1);  // both classes share ../default/sphere.aero
  CHECK(c.debris[0].aero_path == (std::filesystem::path(kSourceDir) / "examples/default/sphere.aero").string());
  CHECK(c.monte_carlo.enabled);
  CHECK(c.monte_carlo.samples == 200);
  CHECK(c.monte_carlo.seed == 20240611);
  CHECK(c.model.downrange_W.x == 1.0);
  const DispersionSpec& d = c.dispersions;
  REQUIRE(d.position_m[0].has_value());
  CHECK(d.position_m[0]->kind == DistKind::kNormal);
  CHECK(d.position_m[0]->sd == 0.5);
  CHECK(d.position_m[2]->kind == DistKind::kUniform);
  CHECK(d.velocity_mps[2]->kind == DistKind::kTruncatedNormal);
  CHECK(d.attitude == AttitudeDispersion::kUniform);
  CHECK(d.rate_magnitude_degps->kind == DistKind::kTruncatedNormal);
  CHECK(d.rate_direction == RateDirection::kUniform);
  CHECK(d.mass_scale->kind == DistKind::kLognormal);
  CHECK(d.mass_scale->mu == 0.0);
  CHECK(d.mass_scale->sigma == doctest::Approx(std::log(1.1)).epsilon(1e-15));
  CHECK(d.inertia_scale->kind == DistKind::kUniform);
  CHECK_FALSE(d.cm_offset_scale.has_value());
  CHECK(d.debris_classes == std::vector<int>{0, 1});
  CHECK(d.debris_cumulative == std::vector<double>{0.8, 0.8 + 0.2});
  CHECK(c.output.history_samples == 3);
  CHECK(c.output.history_every == 5);

  const CaseSampleSource src(c);
  CHECK(src.size() == 200);
  CHECK(src.monte_carlo());
  CHECK(src.SampleId(17) == "sample_17");
  CHECK(src.ParameterNames() ==
        std::vector<std::string>{"dx_m", "dy_m", "dz_m", "dvx_mps", "dvy_mps", "dvz_mps", "psi0_deg", "theta0_deg",
                                 "phi0_deg", "rate0_degps", "p0_degps", "q0_degps", "r0_degps", "mass_scale",
                                 "mass_kg", "inertia_scale"});
}

TEST_CASE("io dispersions: without a monte_carlo section, sample k is release k exactly") {
  const Case c = ReadCase(kSourceDir + "/examples/default/case.toml");
  CHECK_FALSE(c.monte_carlo.enabled);
  CHECK(c.output.history_samples == c.releases.size());  // histories of every release by default
  const CaseSampleSource src(c);
  REQUIRE(src.size() == c.releases.size());
  CHECK(src.ParameterNames().empty());
  for (std::size_t k = 0; k < src.size(); ++k) {
    CheckSame(src.Make(k), c.releases[k].init);
    CHECK(src.SampleId(k) == c.releases[k].id);
    BodyInit init;
    std::vector<double> params = {1.0};
    int release = -1, debris = -1;
    src.Draw(k, &init, &params, &release, &debris);
    CHECK(params.empty());
    CHECK(release == static_cast<int>(k));
    CHECK(debris == c.releases[k].debris_index);
  }
}

TEST_CASE("io dispersions: an ensemble without draws flies release k % n as sample k") {
  Fixture f;
  f.dir.Write("rel.csv", "id,x,y,z\nr1,0,0,10\nr2,1,0,20\nr3,2,0,30\n");
  const Case c = f.Read(kBase.substr(0, kBase.find("[initial]")) + "[initial]\nreleases = \"rel.csv\"\n" +
                        "[monte_carlo]\nsamples = 1e1\nseed = 0\n");
  CHECK(c.monte_carlo.samples == 10);  // a whole number may be written as a float
  CHECK(c.output.history_samples == 0);  // no histories by default in an ensemble
  const CaseSampleSource src(c);
  REQUIRE(src.size() == 10);
  for (std::size_t k = 0; k < 10; ++k) {
    int release = -1;
    BodyInit init;
    src.Draw(k, &init, nullptr, &release, nullptr);
    CHECK(release == static_cast<int>(k % 3));
    CheckSame(init, c.releases[k % 3].init);
  }
}

TEST_CASE("io dispersions: zero offsets give the release's state bit for bit") {
  Fixture f;
  const Case c = f.WithDispersions(
      "position = { x = { dist = \"fixed\", value = 0 }, z = { dist = \"fixed\", value = 0 } }\n"
      "velocity = { y = { dist = \"fixed\", value = 0 } }\n"
      "attitude = { psi = { dist = \"fixed\", value = 0 }, phi = { dist = \"fixed\", value = 0 } }\n"
      "rate_magnitude = { dist = \"fixed\", value = 10 }\n"
      "mass_scale = { dist = \"fixed\", value = 1 }\n");
  const CaseSampleSource src(c);
  CHECK(src.ParameterNames() == std::vector<std::string>{"dx_m", "dz_m", "dvy_mps", "psi0_deg", "theta0_deg",
                                                         "phi0_deg", "rate0_degps", "p0_degps", "q0_degps",
                                                         "r0_degps", "mass_scale", "mass_kg"});
  BodyInit init;
  std::vector<double> params;
  src.Draw(3, &init, &params, nullptr, nullptr);
  CheckSame(init, c.releases[0].init);
  REQUIRE(params.size() == src.ParameterNames().size());
  const std::vector<double> want = {0, 0, 0, 10, 20, 30, 10, 10, 0, 0, 1, 2};
  for (std::size_t i = 0; i < want.size(); ++i) {
    CAPTURE(i);
    CHECK(params[i] == doctest::Approx(want[i]).epsilon(1e-15));  // p0_degps: rad/s back to deg/s
  }
}

TEST_CASE("io dispersions: draws depend on (seed, sample) only, one stream per quantity") {
  Fixture f;
  const std::string pos = "position = { x = { dist = \"normal\", mean = 0, sd = 1 } }\n";
  const Case c1 = f.WithDispersions(pos);
  const Case c2 = f.WithDispersions(pos + "mass_scale = { dist = \"uniform\", min = 0.5, max = 1.5 }\n" +
                                    "attitude = \"uniform\"\n");
  const Case c3 = f.WithDispersions(pos, "[monte_carlo]\nsamples = 1000\nseed = 8\n");
  const CaseSampleSource s1(c1), s2(c2), s3(c3);
  int differ = 0;
  for (std::size_t k = 0; k < 50; ++k) {
    std::vector<double> p1, p1again, p2, p3;
    BodyInit i1, i2, i3;
    s1.Draw(k, &i1, &p1, nullptr, nullptr);
    s1.Draw(k, &i1, &p1again, nullptr, nullptr);
    s2.Draw(k, &i2, &p2, nullptr, nullptr);
    s3.Draw(k, &i3, &p3, nullptr, nullptr);
    CHECK(p1 == p1again);     // deterministic
    CHECK(p2[0] == p1[0]);    // other dispersions do not shift dx's draws
    CHECK(i1.x0.s[0] == p1[0]);
    differ += p3[0] != p1[0];  // another seed gives other draws
    CheckSame(s1.Make(k), i1);  // Make is Draw
  }
  CHECK(differ == 50);
}

TEST_CASE("io dispersions: validation errors name the file, the line and the key") {
  Fixture f;
  SUBCASE("[monte_carlo]") {
    CheckError(f, kBase + "[monte_carlo]\nseed = 1\n", "[monte_carlo]", {"missing required key \"monte_carlo.samples\""});
    CheckError(f, kBase + "[monte_carlo]\nsamples = 10\n", "[monte_carlo]", {"missing required key \"monte_carlo.seed\""});
    CheckError(f, kBase + "[monte_carlo]\nsamples = 0\nseed = 1\n", "samples = 0",
               {"monte_carlo.samples: expected a whole number from 1 to 2^53, got 0"});
    CheckError(f, kBase + "[monte_carlo]\nsamples = 2.5\nseed = 1\n", "samples = 2.5", {"monte_carlo.samples", "2.5"});
    CheckError(f, kBase + "[monte_carlo]\nsamples = \"many\"\nseed = 1\n", "samples =",
               {"monte_carlo.samples: expected a number, got \"many\""});
    CheckError(f, kBase + "[monte_carlo]\nsamples = 10\nseed = -3\n", "seed = -3",
               {"monte_carlo.seed: expected an integer >= 0, got -3"});
    CheckError(f, kBase + "[monte_carlo]\nsamples = 10\nseed = 1.5\n", "seed = 1.5",
               {"monte_carlo.seed: expected an integer, got 1.5"});
    CheckError(f, kBase + "[monte_carlo]\nsamples = 10\nseed = 1\ndownrange = [0, 0, 2]\n", "downrange",
               {"monte_carlo.downrange: expected a direction with a horizontal component"});
    CheckError(f, kBase + "[monte_carlo]\nsamples = 10\nseed = 1\ndownrange = [1, 0]\n", "downrange",
               {"monte_carlo.downrange: expected an array of 3 numbers"});
    CheckError(f, kBase + "[monte_carlo]\nsamples = 10\nseed = 1\nsample = 3\n", "sample = 3",
               {"unknown key \"sample\" in [monte_carlo]; expected one of: samples, max_samples, seed, downrange, target"});
  }
  SUBCASE("[dispersions] needs [monte_carlo]; unknown keys") {
    CheckError(f, kBase + "[dispersions]\nattitude = \"uniform\"\n", "[dispersions]",
               {"[dispersions]: dispersions need a [monte_carlo] section"});
    CheckDispersionError(f, "mass = { dist = \"fixed\", value = 1 }",
                         {"unknown key \"mass\" in [dispersions]; expected one of: position, velocity, attitude, "
                          "rate_magnitude, rate_direction, mass_scale, inertia_scale, cm_offset_scale, debris"});
    CheckDispersionError(f, "position = { w = { dist = \"fixed\", value = 1 } }",
                         {"unknown key \"w\" in [dispersions.position]; expected one of: x, y, z"});
    CheckDispersionError(f, "velocity = {}", {"[dispersions.velocity]: expected at least one of x, y, z"});
    CheckDispersionError(f, "position = [1, 2, 3]", {"dispersions.position: expected a table, got [ 1, 2, 3 ]"});
  }
  SUBCASE("distributions") {
    CheckDispersionError(f, "position = { x = 0.5 }",
                         {"dispersions.position.x: expected a distribution table such as { dist = \"normal\""});
    CheckDispersionError(f, "position = { x = { mean = 0, sd = 1 } }",
                         {"missing required key \"dispersions.position.x.dist\""});
    CheckDispersionError(f, "position = { x = { dist = \"gauss\", mean = 0, sd = 1 } }",
                         {"dispersions.position.x.dist: unknown value \"gauss\"; expected one of \"fixed\", "
                          "\"uniform\", \"normal\", \"truncated_normal\", \"lognormal\", \"discrete\""});
    CheckDispersionError(f, "position = { x = { dist = \"normal\", mean = 0, sd = 1, min = -1 } }",
                         {"dispersions.position.x.min: not used with dist = \"normal\" (it applies to \"uniform\", "
                          "\"truncated_normal\")"});
    CheckDispersionError(f, "position = { x = { dist = \"normal\", mean = 0, sd = 1, sigma = 1 } }",
                         {"dispersions.position.x.sigma: not used with dist = \"normal\""});
    CheckDispersionError(f, "position = { x = { dist = \"normal\", mean = 0, sdev = 1 } }",
                         {"unknown key \"sdev\" in [dispersions.position.x]"});
    CheckDispersionError(f, "position = { x = { dist = \"fixed\" } }",
                         {"missing required key \"dispersions.position.x.value\""});
    CheckDispersionError(f, "position = { x = { dist = \"normal\", sd = 1 } }",
                         {"missing required key \"dispersions.position.x.mean\""});
    CheckDispersionError(f, "position = { x = { dist = \"normal\", mean = 0, sd = 0 } }",
                         {"dispersions.position.x.sd: expected a number > 0, got 0"});
    CheckDispersionError(f, "position = { x = { dist = \"normal\", mean = 0, sd = -2 } }",
                         {"dispersions.position.x.sd: expected a number > 0, got -2"});
    CheckDispersionError(f, "position = { x = { dist = \"normal\", mean = nan, sd = 1 } }",
                         {"dispersions.position.x.mean: expected a finite number, got nan"});
    CheckDispersionError(f, "position = { x = { dist = \"uniform\", min = 1, max = 1 } }",
                         {"dispersions.position.x.max: expected min < max, got min = 1 and max = 1"});
    CheckDispersionError(f, "position = { x = { dist = \"uniform\", min = 1 } }",
                         {"missing required key \"dispersions.position.x.max\""});
    CheckDispersionError(f, "position = { x = { dist = \"truncated_normal\", mean = 0, sd = 1, min = 2, max = -2 } }",
                         {"dispersions.position.x.max: expected min < max, got min = 2 and max = -2"});
    CheckDispersionError(f, "position = { x = { dist = \"truncated_normal\", mean = 0, sd = 0, min = -1, max = 1 } }",
                         {"dispersions.position.x.sd: expected a number > 0, got 0"});
    CheckDispersionError(f, "position = { x = { dist = \"truncated_normal\", mean = 0, sd = 1, min = -1 } }",
                         {"missing required key \"dispersions.position.x.max\""});
    CheckDispersionError(f, "position = { x = { dist = \"lognormal\", mu = 0, sigma = 1, median = 1 } }",
                         {"dispersions.position.x.median: give mu and sigma (of ln X), or median and gsd, not both"});
    CheckDispersionError(f, "position = { x = { dist = \"lognormal\", mu = 0, sigma = 0 } }",
                         {"dispersions.position.x.sigma: expected a number > 0, got 0"});
    CheckDispersionError(f, "position = { x = { dist = \"lognormal\", mu = 0 } }",
                         {"missing required key \"dispersions.position.x.sigma\""});
    CheckDispersionError(f, "position = { x = { dist = \"lognormal\", median = 0, gsd = 2 } }",
                         {"dispersions.position.x.median: expected a number > 0, got 0"});
    CheckDispersionError(f, "position = { x = { dist = \"lognormal\", median = 1, gsd = 1 } }",
                         {"dispersions.position.x.gsd: expected a geometric standard deviation > 1, got 1"});
    CheckDispersionError(f, "position = { x = { dist = \"lognormal\" } }",
                         {"[dispersions.position.x]: expected mu and sigma (of ln X), or median and gsd"});
    CheckDispersionError(f, "position = { x = { dist = \"discrete\", values = [] } }",
                         {"dispersions.position.x.values: expected at least one value"});
    CheckDispersionError(f, "position = { x = { dist = \"discrete\", values = [1, \"2\"] } }",
                         {"dispersions.position.x.values (element 2): expected a number, got \"2\""});
    CheckDispersionError(f, "position = { x = { dist = \"discrete\", values = [1, 2], weights = [1] } }",
                         {"dispersions.position.x.weights: expected 2 weights (one per entry of values), got 1"});
    CheckDispersionError(f, "position = { x = { dist = \"discrete\", values = [1, 2], weights = [1, -1] } }",
                         {"dispersions.position.x.weights: expected weights >= 0, got -1 (element 2)"});
    CheckDispersionError(f, "position = { x = { dist = \"discrete\", values = [1, 2], weights = [0, 0] } }",
                         {"dispersions.position.x.weights: expected at least one weight > 0, got all zero"});
  }
  SUBCASE("scale factors must stay > 0") {
    CheckDispersionError(f, "mass_scale = { dist = \"normal\", mean = 1, sd = 0.1 }",
                         {"dispersions.mass_scale: a scale factor must stay > 0", "truncated_normal", "lognormal"});
    CheckDispersionError(f, "inertia_scale = { dist = \"uniform\", min = 0, max = 2 }",
                         {"dispersions.inertia_scale: a scale factor must stay > 0: expected min > 0, got min = 0"});
    CheckDispersionError(f, "cm_offset_scale = { dist = \"truncated_normal\", mean = 1, sd = 1, min = -1, max = 2 }",
                         {"dispersions.cm_offset_scale: a scale factor must stay > 0: expected min > 0"});
    CheckDispersionError(f, "mass_scale = { dist = \"fixed\", value = -1 }",
                         {"dispersions.mass_scale: a scale factor must stay > 0, got value = -1"});
    CheckDispersionError(f, "mass_scale = { dist = \"discrete\", values = [1, 0] }",
                         {"dispersions.mass_scale: a scale factor must stay > 0, got the value 0 in values"});
  }
  SUBCASE("attitude and rates") {
    CheckDispersionError(f, "attitude = \"random\"",
                         {"dispersions.attitude: expected \"uniform\" or a table { psi = DIST, theta = DIST, phi = "
                          "DIST }", "got \"random\""});
    CheckDispersionError(f, "attitude = 5", {"dispersions.attitude: expected \"uniform\"", "got 5"});
    CheckDispersionError(f, "attitude = {}", {"[dispersions.attitude]: expected at least one of psi, theta, phi"});
    CheckDispersionError(f, "attitude = { yaw = { dist = \"fixed\", value = 1 } }",
                         {"unknown key \"yaw\" in [dispersions.attitude]; expected one of: psi, theta, phi"});
    CheckDispersionError(f, "rate_direction = \"sideways\"",
                         {"dispersions.rate_direction: unknown value \"sideways\"; expected one of \"nominal\", "
                          "\"uniform\""});
    CheckDispersionError(f, "rate_direction = \"nominal\"",
                         {"dispersions.rate_direction: \"nominal\" has no effect without rate_magnitude"});
    // a release without rates has no nominal direction
    std::string still = kBase;
    still.replace(still.find("body_rates_deg = [10.0, 0.0, 0.0]"), 33, "body_rates_deg = [0.0, 0.0, 0.0]");
    const std::string text = still + kMonteCarlo + "[dispersions]\nrate_magnitude = { dist = \"fixed\", value = 5 }\n";
    CheckError(f, text, "rate_magnitude",
               {"dispersions.rate_magnitude: release '1' has zero body rates", "rate_direction = \"uniform\""});
    CHECK_NOTHROW(f.Read(text + "rate_direction = \"uniform\"\n"));
  }
  SUBCASE("debris classes") {
    CheckDispersionError(f, "debris = { weights = [1] }", {"missing required key \"dispersions.debris.names\""});
    CheckDispersionError(f, "debris = { names = [] }",
                         {"dispersions.debris.names: expected a non-empty array of debris class names"});
    CheckDispersionError(f, "debris = { names = [\"a\", \"c\"] }",
                         {"dispersions.debris.names (element 2): no debris class named \"c\"; defined: \"a\", \"b\""});
    CheckDispersionError(f, "debris = { names = [\"a\", \"a\"] }",
                         {"dispersions.debris.names (element 2): \"a\" is listed twice"});
    CheckDispersionError(f, "debris = { names = [\"a\", 2] }",
                         {"dispersions.debris.names (element 2): expected a debris class name, got 2"});
    CheckDispersionError(f, "debris = { names = [\"a\", \"b\"], weights = [1, 2, 3] }",
                         {"dispersions.debris.weights: expected 2 weights (one per entry of names), got 3"});
    CheckDispersionError(f, "debris = { names = [\"a\", \"b\"], weights = [0, 0] }",
                         {"dispersions.debris.weights: expected at least one weight > 0"});
    CheckDispersionError(f, "debris = { names = [\"a\"], weight = [1] }",
                         {"unknown key \"weight\" in [dispersions.debris]; expected one of: names, weights"});
  }
  SUBCASE("[output] history_samples") {
    CheckError(f, kBase + kMonteCarlo + "[output]\nhistory_samples = -1\n", "history_samples",
               {"output.history_samples: expected an integer >= 0, got -1"});
    CheckError(f, kBase + kMonteCarlo + "[output]\nhistory_samples = 1.0\n", "history_samples",
               {"output.history_samples: expected an integer, got 1.0"});
    const Case c = f.Read(kBase + kMonteCarlo + "[output]\nhistory_samples = 4\n");
    CHECK(c.output.history_samples == 4);
  }
}

// --- the distributions ----------------------------------------------------------------

// The case file's ways of giving a distribution (the draws themselves:
// tests/kernel/sampling_test.cpp).
TEST_CASE("io dispersions: a lognormal as median and gsd, a discrete without weights") {
  Fixture f;
  const Distribution g = Parsed(f, "{ dist = \"lognormal\", median = 1.2214027581601699, gsd = 1.2840254166877414 }");
  CHECK(g.kind == DistKind::kLognormal);
  CHECK(g.mu == doctest::Approx(0.2).epsilon(1e-15));
  CHECK(g.sigma == doctest::Approx(0.25).epsilon(1e-15));
  const Distribution e = Parsed(f, "{ dist = \"discrete\", values = [-1, 1] }");
  CHECK(e.values == std::vector<double>{-1, 1});
  CHECK(e.cumulative == std::vector<double>{1, 2});  // equal weights
  const Distribution w = Parsed(f, "{ dist = \"discrete\", values = [1, 2, 5, 7], weights = [0.1, 0, 0.6, 0.3] }");
  REQUIRE(w.cumulative.size() == 4);
  CHECK(w.cumulative[1] == w.cumulative[0]);  // a zero weight adds nothing
  CHECK(w.cumulative[3] == doctest::Approx(1.0).epsilon(1e-15));
}

// --- attitudes, rates, bodies ------------------------------------------------------------

TEST_CASE("io dispersions: uniform attitudes are uniform on SO(3)") {
  Fixture f;
  const Case c = f.WithDispersions("attitude = \"uniform\"", "[monte_carlo]\nsamples = 40000\nseed = 11\n");
  const CaseSampleSource src(c);
  const std::size_t n = src.size();
  const Quatd q_WL = LevelFrameFromGravity(c.model.env.gravity.g_W);
  std::vector<double> R[9], angle;
  for (std::size_t k = 0; k < n; ++k) {
    BodyInit init;
    std::vector<double> params;
    src.Draw(k, &init, &params, nullptr, nullptr);
    const Quatd q = init.x0.q_WB();
    CHECK(std::fabs(NormSq(q) - 1.0) < 1e-15);
    const Mat3d M = ToMatrix(q);
    for (int i = 0; i < 9; ++i) R[i].push_back(M.m[i]);
    angle.push_back(2.0 * std::acos(std::min(1.0, std::fabs(q.w))));
    // the reported angles are those of the drawn attitude relative to L
    const Quatd back = q_WL * QuatFromEuler321({params[0] * kDegToRad, params[1] * kDegToRad, params[2] * kDegToRad});
    CHECK(AttitudeError(back, q) < 1e-9);
  }
  // E[R] = 0: every entry of R (so R v for any fixed v) averages to zero, with variance 1/3
  for (int i = 0; i < 9; ++i) {
    CAPTURE(i);
    CheckMoments(R[i], 0.0, 1.0 / 3.0);
  }
  // rotation angle t in [0, pi] with density (1 - cos t) / pi: F(t) = (t - sin t) / pi
  CHECK(KsDistance(angle, [](double t) { return (t - std::sin(t)) / kPi; }) < KsLimit(angle.size()));
}

TEST_CASE("io dispersions: rate magnitudes and uniform rate directions") {
  Fixture f;
  const Case c = f.WithDispersions(
      "rate_magnitude = { dist = \"uniform\", min = 100, max = 200 }\nrate_direction = \"uniform\"",
      "[monte_carlo]\nsamples = 40000\nseed = 12\n");
  const CaseSampleSource src(c);
  std::vector<double> ux, uy, uz, mag;
  for (std::size_t k = 0; k < src.size(); ++k) {
    BodyInit init;
    std::vector<double> p;
    src.Draw(k, &init, &p, nullptr, nullptr);
    const Vec3d w = init.x0.w_B();
    const double m = Norm(w);
    CHECK(m * kRadToDeg == doctest::Approx(p[0]).epsilon(1e-14));
    CHECK(w.x * kRadToDeg == p[1]);
    ux.push_back(w.x / m);
    uy.push_back(w.y / m);
    uz.push_back(w.z / m);
    mag.push_back(p[0]);
  }
  // each component of a uniform unit vector is uniform on [-1, 1] (mean 0, variance 1/3)
  CheckMoments(ux, 0.0, 1.0 / 3.0);
  CheckMoments(uy, 0.0, 1.0 / 3.0);
  for (const std::vector<double>* u : {&ux, &uy, &uz}) {
    CHECK(KsDistance(*u, [](double v) { return 0.5 * (v + 1.0); }) < KsLimit(u->size()));
  }
  CheckMoments(mag, 150.0, 100.0 * 100.0 / 12.0);

  // the nominal direction: along the release's rates (10, 0, 0) deg/s
  const Case nom = f.WithDispersions("rate_magnitude = { dist = \"normal\", mean = 50, sd = 5 }");
  const CaseSampleSource s2(nom);
  for (std::size_t k = 0; k < 20; ++k) {
    BodyInit init;
    std::vector<double> p;
    s2.Draw(k, &init, &p, nullptr, nullptr);
    CHECK(init.x0.s[BodyState<double>::kRate] == doctest::Approx(p[0] * kDegToRad).epsilon(1e-15));
    CHECK(init.x0.s[BodyState<double>::kRate + 1] == 0.0);
    CHECK(init.x0.s[BodyState<double>::kRate + 2] == 0.0);
  }
  // a uniform direction alone keeps the release's magnitude
  const Case dir = f.WithDispersions("rate_direction = \"uniform\"");
  BodyInit init;
  CaseSampleSource(dir).Draw(5, &init, nullptr, nullptr, nullptr);
  CHECK(Norm(init.x0.w_B()) == doctest::Approx(10.0 * kDegToRad).epsilon(1e-15));
}

TEST_CASE("io dispersions: Euler offsets, position and velocity offsets") {
  Fixture f;
  const Case c = f.WithDispersions(
      "attitude = { theta = { dist = \"normal\", mean = 0, sd = 10 } }\n"
      "position = { z = { dist = \"uniform\", min = -1, max = 1 } }\n"
      "velocity = { x = { dist = \"normal\", mean = 0.5, sd = 2 }, y = { dist = \"fixed\", value = -1 } }");
  const CaseSampleSource src(c);
  const Quatd q_WL = LevelFrameFromGravity(c.model.env.gravity.g_W);
  for (std::size_t k = 0; k < 100; ++k) {
    BodyInit init;
    std::vector<double> p;  // dz, dvx, dvy, psi0, theta0, phi0
    src.Draw(k, &init, &p, nullptr, nullptr);
    REQUIRE(p.size() == 6);
    CHECK(init.x0.s[2] == 100.0 + p[0]);
    CHECK(init.x0.s[3] == 1.0 + p[1]);
    CHECK(init.x0.s[4] == 2.0 - 1.0);
    CHECK(init.x0.s[0] == 0.0);
    CHECK(p[3] == 10.0);
    CHECK(p[5] == 30.0);
    const Quatd want = Normalized(q_WL * QuatFromEuler321({10 * kDegToRad, p[4] * kDegToRad, 30 * kDegToRad}));
    CHECK(init.x0.s[6] == want.w);
    CHECK(init.x0.s[9] == want.z);
  }
}

TEST_CASE("io dispersions: mass, inertia and CM offset scales, and debris classes by weight") {
  Fixture f;
  const Case c = f.WithDispersions(
      "mass_scale = { dist = \"uniform\", min = 0.5, max = 1.5 }\n"
      "inertia_scale = { dist = \"lognormal\", mu = 0, sigma = 0.1 }\n"
      "cm_offset_scale = { dist = \"discrete\", values = [0.5, 2] }\n"
      "debris = { names = [\"a\", \"b\"], weights = [0.7, 0.3] }",
      "[monte_carlo]\nsamples = 20000\nseed = 13\n");
  const CaseSampleSource src(c);
  CHECK(src.ParameterNames() ==
        std::vector<std::string>{"mass_scale", "mass_kg", "inertia_scale", "cm_offset_scale"});
  int count_b = 0;
  const std::size_t n = src.size();
  for (std::size_t k = 0; k < n; ++k) {
    BodyInit init;
    std::vector<double> p;
    int debris = -1, release = -1;
    src.Draw(k, &init, &p, &release, &debris);
    CHECK(release == 0);
    REQUIRE((debris == 0 || debris == 1));
    count_b += debris == 1;
    const DebrisSpec& d = c.debris[static_cast<std::size_t>(debris)];
    const BodyParams<double>& b = init.params;
    CHECK(p[1] == d.mass_kg * p[0]);
    CHECK(b.mass_kg == p[1]);
    for (int i = 0; i < 9; ++i) CHECK(b.I_B.m[i] == d.I_B.m[i] * p[2]);
    CHECK(b.I_inv_B.m[0] == doctest::Approx(1.0 / (d.I_B.m[0] * p[2])).epsilon(1e-14));
    CHECK(b.p_BcmRef_B.x == -d.cm_offset_B_m.x * p[3]);
    CHECK(b.p_BcmRef_B.z == -d.cm_offset_B_m.z * p[3]);
    CHECK(b.aero_id == d.aero_id);
  }
  const double pb = static_cast<double>(count_b) / static_cast<double>(n);
  CHECK(std::fabs(pb - 0.3) < 5.0 * std::sqrt(0.3 * 0.7 / static_cast<double>(n)));
}

TEST_CASE("io dispersions: a class with a full inertia tensor among the choices turns off the diagonal path") {
  Fixture f;
  std::string text = kBase;
  text.replace(text.find("inertia = [0.1, 0.1, 0.1]"), 25, "inertia = [0.1, 0.1, 0.1]\nproducts = [0.01, 0, 0]");
  CHECK(f.Read(text + kMonteCarlo).model.dynamics.inertia_diagonal);  // class b is not flown
  CHECK_FALSE(
      f.Read(text + kMonteCarlo + "[dispersions]\ndebris = { names = [\"a\", \"b\"] }\n").model.dynamics.inertia_diagonal);
}

}  // namespace dtraj::test
