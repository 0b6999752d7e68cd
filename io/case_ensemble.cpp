// The case reader's ensemble sections (io/case_parser.hpp): [monte_carlo]
// and [dispersions] with their distributions (model/dispersion_spec.hpp).
#include <algorithm>
#include <cmath>
#include <map>

#include "io/case_parser.hpp"

namespace dtraj::case_io {

// --- [monte_carlo] and [dispersions] (model/dispersion_spec.hpp) -----------

void CaseParser::ReadMonteCarlo(const Section& top) {
  const toml::table* t = top.Table("monte_carlo");
  if (!t) return;
  const Section s(src_, *t, "monte_carlo", {"samples", "max_samples", "seed", "downrange", "target", "auto_proposal"});
  MonteCarloSpec& mc = sc_.monte_carlo;
  mc.enabled = true;
  // a precision-driven run decides its size: max_samples is its largest
  const bool precision = s.Has("target");
  const char* size_key = precision ? "max_samples" : "samples";
  if (precision) s.Forbid("samples", "with a target the run decides its size; give max_samples, the most it may fly");
  else s.Forbid("max_samples", "max_samples is the cap of a precision-driven run (with a target); give samples");
  // a whole number, also as a float (people write 1e6)
  s.Require(size_key);
  const double n = *s.Number(size_key);
  if (!(n >= 1.0) || std::floor(n) != n || n > kMaxSamples) {
    s.Fail(size_key, "expected a whole number from 1 to 2^53, got " + Num(n));
  }
  mc.samples = static_cast<std::uint64_t>(n);
  Locate("monte_carlo.samples", s.At(size_key));
  if (precision) ReadTargets(s);
  if (s.Has("auto_proposal")) ReadAutoProposal(s);
  s.Require("seed");
  const long long seed = *s.Integer("seed");
  if (seed < 0) s.Fail("seed", "expected an integer >= 0, got " + std::to_string(seed));
  mc.seed = static_cast<std::uint64_t>(seed);
  if (const std::optional<Vec3d> d = s.Vector3("downrange", "[x, y, z] (a direction in world axes)")) {
    sc_.downrange_W = *d;  // horizontal in part: BuildModel
    Locate("monte_carlo.downrange", s.At("downrange"));
  }
}

// target = { event = "vehicle", rel_half_width = 0.1 }, or an array of them
void CaseParser::ReadTargets(const Section& mc_s) {
  const toml::node* node = mc_s.Get("target");
  std::vector<const toml::table*> tables;
  if (const toml::table* one = node->as_table()) tables.push_back(one);
  else if (const toml::array* a = node->as_array(); a && !a->empty() && a->is_array_of_tables())
    for (const toml::node& e : *a) tables.push_back(e.as_table());
  else
    mc_s.Fail("target", std::string("expected { event = ..., rel_half_width = ... } or an array of them, got ") +
                            Shown(*node));
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const std::string name = tables.size() == 1 ? "monte_carlo.target" : "monte_carlo.target[" + std::to_string(i + 1) + "]";
    const Section ts(src_, *tables[i], name, {"event", "name", "half_width", "rel_half_width"});
    PrecisionTargetSpec t;
    ts.Require("event");
    t.event = *ts.String("event");
    t.name = ts.String("name").value_or("");
    if (ts.Has("half_width") == ts.Has("rel_half_width"))
      ts.FailTable("expected one of half_width (of the probability) or rel_half_width (of the estimate)");
    if (ts.Has("half_width")) {
      t.half_width = *ts.Number("half_width");
      if (!(t.half_width > 0.0 && t.half_width < 0.5)) ts.Fail("half_width", "expected a number in (0, 0.5), got " + Num(t.half_width));
    } else {
      t.rel_half_width = *ts.Number("rel_half_width");
      if (!(t.rel_half_width > 0.0 && t.rel_half_width < 1.0))
        ts.Fail("rel_half_width", "expected a number in (0, 1), got " + Num(t.rel_half_width));
    }
    Locate("monte_carlo.target[" + std::to_string(i + 1) + "]", ts.At(t.name.empty() ? "event" : "name"));
    sc_.targets.push_back(std::move(t));
  }
}

// auto_proposal = { event = "vehicle", pilot = 2000, iterations = 3, smoothing = 0.7, min_events = 20 }
void CaseParser::ReadAutoProposal(const Section& mc_s) {
  const toml::table* t = mc_s.Table("auto_proposal");
  if (!t) mc_s.Fail("auto_proposal", "expected { event = ..., pilot = ..., iterations = ... }");
  const Section a(src_, *t, "monte_carlo.auto_proposal", {"event", "name", "pilot", "iterations", "smoothing", "min_events"});
  AutoProposalSpec spec;
  a.Require("event");
  spec.event = *a.String("event");
  spec.name = a.String("name").value_or("");
  const auto whole = [&](const char* key, double lo, double hi, double def) {
    const double v = a.Number(key, def);
    if (!(v >= lo && v <= hi) || std::floor(v) != v)
      a.Fail(key, "expected a whole number from " + Num(lo) + " to " + Num(hi) + ", got " + Num(v));
    return v;
  };
  spec.pilot = static_cast<std::uint64_t>(whole("pilot", 100, 1e8, 2000));
  spec.iterations = static_cast<int>(whole("iterations", 1, 50, 3));
  spec.min_events = static_cast<std::uint64_t>(whole("min_events", 1, 1e8, 20));
  spec.smoothing = a.Number("smoothing", 0.7);
  if (!(spec.smoothing > 0.0 && spec.smoothing <= 1.0))
    a.Fail("smoothing", "expected a number in (0, 1], got " + Num(spec.smoothing));
  Locate("monte_carlo.auto_proposal", a.At(spec.name.empty() ? "event" : "name"));
  sc_.auto_proposal = spec;
}

void CaseParser::ReadDispersions(const Section& top) {
  const toml::table* t = top.Table("dispersions");
  if (!t) return;
  const Section s(src_, *t, "dispersions",
                  {"position", "velocity", "attitude", "rate_magnitude", "rate_direction", "mass_scale",
                   "inertia_scale", "cm_offset_scale", "debris", "release_time"});
  if (!sc_.monte_carlo.enabled) {
    s.FailTable("dispersions need a [monte_carlo] section (samples, seed) to draw them");
  }
  DispersionSpec& d = sc_.dispersions;
  Locate("dispersions", s.AtTable());
  ReadAxes(s, "position", u_.length_text, u_.length, d.position_m);
  ReadAxes(s, "velocity", u_.velocity_text, u_.velocity, d.velocity_mps);

  if (const toml::node* n = s.Get("attitude")) {
    if (const toml::table* at = n->as_table()) {
      const Section a(src_, *at, s.Key("attitude"), {"psi", "theta", "phi"});
      if (at->empty()) a.FailTable("expected at least one of psi, theta, phi (offsets in degrees)");
      const char* angles[3] = {"psi", "theta", "phi"};
      for (int i = 0; i < 3; ++i) {
        if (a.Has(angles[i])) d.euler_deg[i] = ReadDistribution(a, angles[i]);
      }
      d.attitude = AttitudeDispersion::kEuler;
    } else {
      const std::optional<std::string> v = n->is_string() ? s.String("attitude") : std::nullopt;
      if (v != "uniform") {
        s.Fail("attitude", std::string("expected \"uniform\" or a table { psi = DIST, theta = DIST, phi = DIST }"
                                       " of Euler angle offsets [deg], got ") +
                               Shown(*n));
      }
      d.attitude = AttitudeDispersion::kUniform;
    }
  }

  if (s.Has("rate_magnitude")) d.rate_magnitude_degps = ReadDistribution(s, "rate_magnitude");
  if (s.Has("rate_direction")) {
    d.rate_direction_given = true;
    d.rate_direction = s.Choice("rate_direction", {"nominal", "uniform"}, 0) == 0 ? RateDirection::kNominal
                                                                               : RateDirection::kUniform;
  }
  // with a nominal direction, every release needs nonzero body rates: BuildModel
  for (const char* k : {"rate_magnitude", "rate_direction"}) Locate(std::string("dispersions.") + k, s.At(k));

  // scale factors must stay > 0: BuildModel
  for (const char* k : {"mass_scale", "inertia_scale", "cm_offset_scale"}) Locate(std::string("dispersions.") + k, s.At(k));
  if (s.Has("mass_scale")) d.mass_scale = ReadDistribution(s, "mass_scale");
  if (s.Has("inertia_scale")) d.inertia_scale = ReadDistribution(s, "inertia_scale");
  if (s.Has("cm_offset_scale")) d.cm_offset_scale = ReadDistribution(s, "cm_offset_scale");
  if (s.Has("debris")) ReadDebrisChoice(s);
  Locate("dispersions.release_time", s.At("release_time"));
  if (s.Has("release_time")) d.release_time_s = ReadDistribution(s, "release_time");  // [s] in either unit system
}

// position = { x = DIST, y = DIST, z = DIST } (any of them)
// (offsets in the case's units `unit_text`, drawn in SI: `unit` times the distribution)
void CaseParser::ReadAxes(const Section& s, std::string_view key, const char* unit_text, double unit,
              std::optional<Distribution> (&out)[3]) {
  const toml::table* t = s.Table(key);
  if (!t) return;
  const Section a(src_, *t, s.Key(key), {"x", "y", "z"});
  if (t->empty()) a.FailTable(std::string("expected at least one of x, y, z (offsets in world axes [") + unit_text + "])");
  const char* axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    if (a.Has(axes[i])) out[i] = Scaled(ReadDistribution(a, axes[i]), unit);
  }
}

// debris = { names = ["a", "b"], weights = [0.7, 0.3] }
void CaseParser::ReadDebrisChoice(const Section& s) {
  const toml::table* t = s.Table("debris");
  const Section a(src_, *t, s.Key("debris"), {"names", "weights", "proposal_weights"});
  a.Require("names");
  const toml::node* n = a.Get("names");
  const toml::array* names = n->as_array();
  if (!names || names->empty()) {
    a.Fail("names", std::string("expected a non-empty array of debris class names, got ") + Shown(*n));
  }
  DispersionSpec& d = sc_.dispersions;
  for (std::size_t i = 0; i < names->size(); ++i) {
    const toml::node& e = *names->get(i);
    const std::string elem = " (element " + std::to_string(i + 1) + ")";
    const auto* str = e.as_string();
    if (!str) {
      throw InputError(FileLoc{file_, LineOf(e)},
                       a.Key("names") + elem + ": expected a debris class name, got " + Shown(e));
    }
    const int index = DebrisIndex(str->get());
    if (index < 0) {
      throw InputError(FileLoc{file_, LineOf(e)}, a.Key("names") + elem + ": no debris class named " +
                                                      Quoted(str->get()) + "; defined: " + DebrisNames());
    }
    if (std::find(d.debris_classes.begin(), d.debris_classes.end(), index) != d.debris_classes.end()) {
      throw InputError(FileLoc{file_, LineOf(e)},
                       a.Key("names") + elem + ": " + Quoted(str->get()) + " is listed twice");
    }
    d.debris_classes.push_back(index);
  }
  d.debris_cumulative = ReadWeights(a, "weights", d.debris_classes.size(), "names");
  if (a.Has("proposal_weights")) {  // importance sampling of the class
    d.debris_proposal_cumulative = ReadWeights(a, "proposal_weights", d.debris_classes.size(), "names");
    for (std::size_t i = 0; i < d.debris_classes.size(); ++i) {
      const double nominal = d.debris_cumulative[i] - (i ? d.debris_cumulative[i - 1] : 0.0);
      const double proposed = d.debris_proposal_cumulative[i] - (i ? d.debris_proposal_cumulative[i - 1] : 0.0);
      if (nominal > 0.0 && !(proposed > 0.0))
        a.Fail("proposal_weights", "element " + std::to_string(i + 1) +
                                       " is 0 where the nominal weight is not: every class the ensemble can draw "
                                       "needs a proposal weight > 0");
    }
  }
}

// Running sums of `key`'s weights, one per entry of `of` (equal weights when
// the key is absent); each >= 0 and not all zero.
std::vector<double> CaseParser::ReadWeights(const Section& s, std::string_view key, std::size_t count, const char* of) const {
  std::vector<double> w = s.NumberArray(key).value_or(std::vector<double>(count, 1.0));
  if (w.size() != count) {
    s.Fail(key, "expected " + std::to_string(count) + " weights (one per entry of " + of + "), got " +
                    std::to_string(w.size()));
  }
  double total = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (!(w[i] >= 0.0)) {
      s.Fail(key, "expected weights >= 0, got " + Num(w[i]) + " (element " + std::to_string(i + 1) + ")");
    }
    total += w[i];
    w[i] = total;
  }
  if (!(total > 0.0)) s.Fail(key, "expected at least one weight > 0, got all zero");
  if (!std::isfinite(total)) s.Fail(key, "the weights sum to infinity");
  return w;
}

// A distribution: an inline table { dist = "KIND", parameters... }.
Distribution CaseParser::ReadDistribution(const Section& parent, std::string_view key) const {
  const toml::node* n = parent.Get(key);
  const toml::table* t = n->as_table();
  if (!t) {
    parent.Fail(key, std::string("expected a distribution table such as { dist = \"normal\", mean = 0, sd = 1 }, "
                                 "got ") + Shown(*n));
  }
  const Section s(src_, *t, parent.Key(key),
                  {"dist", "value", "min", "max", "mean", "sd", "mu", "sigma", "median", "gsd", "values", "weights",
                   "proposal"});
  const std::vector<std::string> kinds = {"fixed", "uniform", "normal", "truncated_normal", "lognormal", "discrete"};
  const int kind = s.Choice("dist", kinds, -1);
  if (kind < 0) s.FailTable("missing required key " + Quoted(s.Key("dist")) + " (one of " + JoinQuoted(kinds) + ")");
  // which keys each kind uses; any other given key is a mistake
  const std::map<std::string, std::vector<int>> users = {
      {"value", {0}}, {"min", {1, 3}},   {"max", {1, 3}},    {"mean", {2, 3}}, {"sd", {2, 3}},      {"mu", {4}},
      {"sigma", {4}}, {"median", {4}},   {"gsd", {4}},       {"values", {5}},  {"weights", {5}}};
  for (const auto& [k, users_of] : users) {
    if (s.Has(k) && std::find(users_of.begin(), users_of.end(), kind) == users_of.end()) {
      std::vector<std::string> names;
      for (int m : users_of) names.push_back(kinds[static_cast<std::size_t>(m)]);
      s.Fail(k, "not used with dist = " + Quoted(kinds[static_cast<std::size_t>(kind)]) + " (it applies to " +
                    JoinQuoted(names) + ")");
    }
  }
  auto required = [&](const char* k) {
    s.Require(k);
    return *s.Number(k);
  };
  Distribution d;
  d.kind = static_cast<DistKind>(kind);  // the list follows the enum's order
  switch (d.kind) {
    case DistKind::kFixed: d.value = required("value"); break;
    case DistKind::kUniform:
    case DistKind::kTruncatedNormal:
      if (d.kind == DistKind::kTruncatedNormal) {
        d.mean = required("mean");
        s.Require("sd");
        d.sd = s.Positive("sd", 0.0);
      }
      d.min = required("min");
      d.max = required("max");
      if (!(d.min < d.max)) {
        s.Fail("max", "expected min < max, got min = " + Num(d.min) + " and max = " + Num(d.max));
      }
      break;
    case DistKind::kNormal:
      d.mean = required("mean");
      s.Require("sd");
      d.sd = s.Positive("sd", 0.0);
      break;
    case DistKind::kLognormal:
      if (s.Has("mu") || s.Has("sigma")) {
        for (const char* k : {"median", "gsd"}) {
          s.Forbid(k, "give mu and sigma (of ln X), or median and gsd, not both");
        }
        d.mu = required("mu");
        s.Require("sigma");
        d.sigma = s.Positive("sigma", 0.0);
      } else if (s.Has("median") || s.Has("gsd")) {
        s.Require("median");
        d.mu = std::log(s.Positive("median", 0.0));
        const double gsd = required("gsd");
        if (!(gsd > 1.0)) s.Fail("gsd", "expected a geometric standard deviation > 1, got " + Num(gsd));
        d.sigma = std::log(gsd);
      } else {
        s.FailTable("expected mu and sigma (of ln X), or median and gsd");
      }
      break;
    case DistKind::kDiscrete:
      s.Require("values");
      d.values = *s.NumberArray("values");
      if (d.values.empty()) s.Fail("values", "expected at least one value, got an empty array");
      d.cumulative = ReadWeights(s, "weights", d.values.size(), "values");
      break;
  }
  // importance sampling: drawn from the proposal, weighted by the likelihood ratio
  if (s.Has("proposal")) {
    const std::string k = s.Key("proposal");
    if (k.size() > 18 && k.compare(k.size() - 18, 18, ".proposal.proposal") == 0)
      s.Fail("proposal", "a proposal has no proposal of its own");
    const Distribution proposal = ReadDistribution(s, "proposal");
    if (!proposal.Covers(d))
      s.Fail("proposal", std::string("the proposal must be able to draw every value the distribution can (its "
                                     "support must cover the nominal's") +
                             (d.kind == DistKind::kFixed || proposal.kind == DistKind::kFixed ? "; a fixed value has none" : "") +
                             "), or the weighted estimates are biased");
    d = d.WithProposal(proposal);
  }
  return d;
}

}  // namespace dtraj::case_io
