// Importance sampling through the engine: a sphere dropped from rest lands at
// its dispersed x offset, X ~ N(0, 1) m, so P(3 <= X <= 5) is known exactly.
// Drawn from a proposal aimed at that zone, the weighted estimate covers the
// exact value with the precision plain sampling needs over ten times the
// samples for; every summary weight is the likelihood ratio of its draw; a
// proposal equal to the nominal gives the plain run's statistics; bad
// proposals are refused at their line.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <map>
#include <string>
#include <vector>

#include "io/case_reader.hpp"
#include "run/run_folder.hpp"
#include "support/cli.hpp"
#include "support/errors.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

const std::string kSphere = std::string(DTRAJ_SOURCE_DIR) + "/examples/default/sphere.aero";

std::string DropCase(const std::string& x_dispersion, const std::string& more = "") {
  return "name = \"drop\"\n"
         "[[debris]]\nname = \"a\"\naero = \"" + kSphere + "\"\nmass = 0.5\ninertia = [5e-4, 5e-4, 5e-4]\n"
         "[[debris]]\nname = \"b\"\naero = \"" + kSphere + "\"\nmass = 0.5\ninertia = [5e-4, 5e-4, 5e-4]\n"
         "[environment]\natmosphere = \"uniform\"\n"
         "[integrator]\nmethod = \"rk4\"\ndt = 0.02\n[end]\nt_max = 10.0\n"
         "[initial]\nposition = [0.0, 0.0, 5.0]\ndebris = \"a\"\n"
         "[monte_carlo]\nseed = 11\nsamples = 4000\n"
         "[dispersions]\nposition = { x = " + x_dispersion + " }\n" + more +
         "[statistics]\nenvelope = false\nbin = 0.5\n"
         "[[statistics.zones]]\nname = \"far\"\nsurface = \"ground\"\nmin = [3, -1, -1]\nmax = [5, 1, 1]\n"
         "[output]\nhistory = false\nparaview = false\n";
}

const double kExact = 0.5 * (std::erfc(3 / std::sqrt(2.0)) - std::erfc(5 / std::sqrt(2.0)));  // P(3 <= X <= 5)
const std::string kNominal = "{ dist = \"normal\", mean = 0.0, sd = 1.0";

FolderRunReport Run(const TempDir& tmp, const std::string& name, const std::string& text) {
  std::ofstream(tmp / (name + ".toml")) << text;
  FolderRunOptions o;
  o.threads = 2;
  o.history = false;
  return RunIntoFolder(ReadCase(tmp / (name + ".toml")), tmp / name, o);
}

// The CSV's rows as maps from column to text
std::vector<std::map<std::string, std::string>> Rows(const std::string& path) {
  const std::vector<std::string> lines = Lines(ReadText(path));
  const std::vector<std::string> head = Split(lines.at(0));
  std::vector<std::map<std::string, std::string>> rows;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = Split(lines[i]);
    std::map<std::string, std::string> row;
    for (std::size_t j = 0; j < head.size() && j < f.size(); ++j) row[head[j]] = f[j];
    rows.push_back(row);
  }
  return rows;
}

std::map<std::string, std::string> Row(const std::string& path, const std::string& group, const std::string& name) {
  for (const auto& r : Rows(path))
    if (r.at("group") == group && r.at("name") == name) return r;
  FAIL("no row " << group << "/" << name << " in " << path);
  return {};
}

TEST_CASE("importance sampling: a proposal aimed at a rare zone estimates it, ten times cheaper than plain sampling") {
  TempDir tmp("dtraj-importance");
  const FolderRunReport r =
      Run(tmp, "is", DropCase(kNominal + ", proposal = { dist = \"normal\", mean = 3.0, sd = 1.5 } }"));
  REQUIRE(r.statistics.has_value());
  CHECK(r.statistics->weighted);
  const auto far = Row(r.statistics_dir + "/probabilities.csv", "all", "far");
  const double p = std::stod(far.at("p")), lo = std::stod(far.at("lo95")), hi = std::stod(far.at("hi95"));
  INFO("P(far) = " << p << " [" << lo << ", " << hi << "], exact " << kExact << ", ess " << far.at("ess"));
  CHECK(lo <= kExact);
  CHECK(hi >= kExact);
  CHECK(std::stoull(far.at("count")) > 1000);  // a third of the proposal's draws land there
  // the same half width from plain sampling: z^2 p (1 - p) / h^2 samples, over ten times these 4000
  const double h = (hi - lo) / 2;
  CHECK(1.959963984540054 * 1.959963984540054 * kExact * (1 - kExact) / (h * h) > 40000.0);
  // each sample's weight is phi(x) / q(x) at its drawn offset (the summary's dx_m), to round-off
  int checked = 0;
  for (const auto& row : Rows(r.summary_csv)) {
    const double x = std::stod(row.at("dx_m")), z = (x - 3.0) / 1.5;
    const double w = 1.5 * std::exp(-0.5 * x * x + 0.5 * z * z);
    CHECK(std::stod(row.at("weight")) == doctest::Approx(w).epsilon(1e-12));
    if (++checked == 200) break;
  }
  // the impact density on the ground: the summed weights of the zone's bins are its probability
  double in_zone = 0;
  for (const auto& bin : Rows(r.statistics_dir + "/impacts_ground.csv")) {
    const double u = std::stod(bin.at("u_m")), v = std::stod(bin.at("v_m"));
    if (u > 3.0 && u < 5.0 && std::fabs(v) < 1.0) in_zone += std::stod(bin.at("density_per_m2")) * 0.25;  // 0.5 m bins
  }
  CHECK(in_zone == doctest::Approx(p).epsilon(1e-9));
  CHECK(r.statistics->ess < 0.3 * 4000);  // the weights' own effective size: far from the nominal
  CHECK(!r.warnings.empty());             // ... and said so
}

TEST_CASE("importance sampling: a proposal equal to the nominal gives the plain run's statistics, weight 1") {
  TempDir tmp("dtraj-importance");
  const FolderRunReport plain = Run(tmp, "plain", DropCase(kNominal + " }"));
  const FolderRunReport same = Run(tmp, "same", DropCase(kNominal + ", proposal = " + kNominal + " } }"));
  CHECK_FALSE(plain.statistics->weighted);
  CHECK(same.statistics->weighted);
  CHECK(same.statistics->ess == doctest::Approx(4000.0));
  const auto a = Rows(plain.statistics_dir + "/probabilities.csv"), b = Rows(same.statistics_dir + "/probabilities.csv");
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    CAPTURE(a[i].at("name"));
    CHECK(a[i].at("count") == b[i].at("count"));
    if (a[i].at("samples") == "0") continue;  // a group without samples (class b): NaN in both
    for (const char* col : {"p", "lo95", "hi95"})
      CHECK(std::stod(a[i].at(col)) == doctest::Approx(std::stod(b[i].at(col))).epsilon(1e-12));
    CHECK(std::stod(b[i].at("ess")) == doctest::Approx(std::stod(a[i].at("samples"))).epsilon(1e-9));
  }
  // the summaries: the same rows, the weighted one with a weight column of ones
  const auto sa = Rows(plain.summary_csv), sb = Rows(same.summary_csv);
  REQUIRE(sa.size() == sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i) {
    CHECK(sa[i].at("x_m") == sb[i].at("x_m"));
    CHECK(sb[i].at("weight") == "1");
  }
  CHECK(sa[0].count("weight") == 0);
  // densities: the summed weights of ones are the counts
  CHECK(WithoutRunId(ReadText(plain.statistics_dir + "/impacts_ground.csv")) ==
        WithoutRunId(ReadText(same.statistics_dir + "/impacts_ground.csv")));
}

TEST_CASE("importance sampling: a class drawn by proposal weights carries their ratio") {
  TempDir tmp("dtraj-importance");
  const FolderRunReport r = Run(tmp, "classes", DropCase(kNominal + " }",
                                                        "debris = { names = [\"a\", \"b\"], weights = [0.9, 0.1], "
                                                        "proposal_weights = [1, 1] }\n"));
  int a = 0, b = 0;
  for (const auto& row : Rows(r.summary_csv)) {
    const double w = std::stod(row.at("weight"));
    const bool is_a = row.at("debris") == "a";
    (is_a ? a : b) += 1;
    CHECK(w == doctest::Approx(is_a ? 0.9 / 0.5 : 0.1 / 0.5).epsilon(1e-14));
  }
  CHECK(std::abs(a - b) < 300);  // drawn half and half
  // the class's share, estimated: the ratio estimate of the "debris" group is P(event | class)
  const auto ground_a = Row(r.statistics_dir + "/probabilities.csv", "debris", "ground");
  CHECK(std::stod(ground_a.at("p")) == doctest::Approx(1.0));
}

TEST_CASE("importance sampling: the cross-entropy proposal finds the rare zone by itself, the same in every process") {
  TempDir tmp("dtraj-importance");
  std::string text = DropCase(kNominal + " }");
  text.replace(text.find("samples = 4000"), 14,
               "samples = 4000\nauto_proposal = { event = \"far\", pilot = 10000, iterations = 3, min_events = 10 }");
  const FolderRunReport r = Run(tmp, "auto", text);
  REQUIRE(r.adapt.has_value());
  REQUIRE(r.adapt->iterations.size() == 3);
  // each pilot finds more of the zone: from 1.35e-3 of the nominal's samples to most of the proposal's
  CHECK(r.adapt->iterations[0].events >= 10);
  CHECK(r.adapt->iterations[2].events > 2000);
  for (const AdaptIteration& it : r.adapt->iterations)  // every pilot's own estimate is near the exact one
    CHECK(std::fabs(it.estimate - kExact) < 0.5 * kExact);
  const std::string proposal = r.adapt->iterations.back().proposals.at(0);
  CHECK(Has(proposal, "dispersions.position.x: normal(mean 3."));
  const auto far = Row(r.statistics_dir + "/probabilities.csv", "all", "far");
  const double lo = std::stod(far.at("lo95")), hi = std::stod(far.at("hi95"));
  INFO("P(far) = " << far.at("p") << " [" << lo << ", " << hi << "], exact " << kExact);
  CHECK(lo <= kExact);
  CHECK(hi >= kExact);
  const double h = (hi - lo) / 2;  // plain sampling's samples for that half width: over 100 times these 4000
  CHECK(1.959963984540054 * 1.959963984540054 * kExact * (1 - kExact) / (h * h) > 400000.0);
  // the manifest names the method, the pilots and the proposal; a second run finds the same (deterministic)
  const std::string manifest = ReadText(r.manifest);
  CHECK(Has(manifest, "\"method\": \"cross-entropy\""));
  CHECK(Has(manifest, proposal));
  const FolderRunReport again = Run(tmp, "again", text);
  CHECK(again.adapt->iterations.back().proposals == r.adapt->iterations.back().proposals);
  CHECK(ReadText(again.summary_csv) == ReadText(r.summary_csv));
  // too rare for the pilot: a clear error, nothing flown
  std::string rare = text;
  rare.replace(rare.find("pilot = 10000"), 13, "pilot = 1000");
  std::ofstream(tmp / "rare.toml") << rare;
  try {
    RunIntoFolder(ReadCase(tmp / "rare.toml"), tmp / "rare", FolderRunOptions{});
    FAIL("a pilot without enough events ran");
  } catch (const std::runtime_error& e) {
    CHECK(Has(e.what(), "pilot 1 of 1000 samples had"));
    CHECK(Has(e.what(), "raise pilot"));
  }
}

TEST_CASE("importance sampling: bad proposals are refused at their line") {
  TempDir tmp("dtraj-importance");
  const auto error = [&](const std::string& x, const std::string& more = "") {
    return ErrorOf([&] { ParseCase(DropCase(x, more), tmp / "case.toml"); });
  };
  const std::string narrow =
      error("{ dist = \"uniform\", min = -1.0, max = 1.0, proposal = { dist = \"uniform\", min = 0.0, max = 2.0 } }");
  CHECK(Has(narrow, "case.toml:26: dispersions.position.x.proposal: the proposal must be able to draw every value"));
  CHECK(Has(error("{ dist = \"fixed\", value = 1.0, proposal = { dist = \"normal\", mean = 0.0, sd = 1.0 } }"),
            "a fixed value has none"));
  CHECK(Has(error(kNominal + ", proposal = " + kNominal + ", proposal = " + kNominal + " } } }"),
            "a proposal has no proposal of its own"));
  CHECK(Has(error(kNominal + ", proposal = { dist = \"normal\", mean = 0.0, sd = -1.0 } }"), "sd"));
  CHECK(Has(error(kNominal + " }", "debris = { names = [\"a\", \"b\"], weights = [1, 1], proposal_weights = [1, 0] }\n"),
            "element 2 is 0 where the nominal weight is not"));
  const std::string scale = error(kNominal + " }", "mass_scale = { dist = \"lognormal\", mu = 0.0, sigma = 0.1, proposal = "
                                                   "{ dist = \"normal\", mean = 1.0, sd = 0.1 } }\n");
  CHECK(Has(scale, "case.toml:27: dispersions.mass_scale: its proposal: a scale factor must stay > 0"));
  // a precision-driven run counts unweighted samples
  std::string text = DropCase(kNominal + ", proposal = " + kNominal + " } }");
  text.replace(text.find("samples = 4000"), 14, "max_samples = 4000\ntarget = { event = \"far\", rel_half_width = 0.5 }");
  CHECK(Has(ErrorOf([&] { ParseCase(text, tmp / "case.toml"); }), "remove the proposals or the target"));
  std::string auto_bad = DropCase(kNominal + " }");
  auto_bad.replace(auto_bad.find("samples = 4000"), 14, "samples = 4000\nauto_proposal = { event = \"near\" }");
  CHECK(Has(ErrorOf([&] { ParseCase(auto_bad, tmp / "case.toml"); }),
            "monte_carlo.auto_proposal.event: unknown event \"near\""));
  auto_bad.replace(auto_bad.find("event = \"near\""), 14, "event = \"far\", smoothing = 0");
  CHECK(Has(ErrorOf([&] { ParseCase(auto_bad, tmp / "case.toml"); }), "smoothing: expected a number in (0, 1]"));
}

}  // namespace
}  // namespace dtraj::test
