#include "run/auto_proposal.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <utility>

#include "run/run_scenario.hpp"
#include "run/statistics.hpp"

namespace dtraj {
namespace {

// Every scalar dispersed quantity with its stream and name.
struct Quantity {
  std::uint32_t stream;
  std::string name;
  std::optional<Distribution>* dist;
};

std::vector<Quantity> Quantities(DispersionSpec* d) {
  std::vector<Quantity> q;
  const char* axes[3] = {"x", "y", "z"};
  const char* angles[3] = {"psi", "theta", "phi"};
  for (std::uint32_t i = 0; i < 3; ++i) {
    q.push_back({kStreamPosition + i, std::string("dispersions.position.") + axes[i], &d->position_m[i]});
    q.push_back({kStreamVelocity + i, std::string("dispersions.velocity.") + axes[i], &d->velocity_mps[i]});
    if (d->attitude == AttitudeDispersion::kEuler)
      q.push_back({kStreamAttitude + i, std::string("dispersions.attitude.") + angles[i], &d->euler_deg[i]});
  }
  q.push_back({kStreamRateMagnitude, "dispersions.rate_magnitude", &d->rate_magnitude_degps});
  q.push_back({kStreamMassScale, "dispersions.mass_scale", &d->mass_scale});
  q.push_back({kStreamInertiaScale, "dispersions.inertia_scale", &d->inertia_scale});
  q.push_back({kStreamCmOffsetScale, "dispersions.cm_offset_scale", &d->cm_offset_scale});
  q.push_back({kStreamReleaseTime, "dispersions.release_time", &d->release_time_s});
  std::erase_if(q, [](const Quantity& x) { return !*x.dist || (*x.dist)->kind == DistKind::kFixed; });
  return q;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string Describe(const Distribution& p) {
  switch (p.kind) {
    case DistKind::kNormal: return "normal(mean " + Num(p.mean) + ", sd " + Num(p.sd) + ")";
    case DistKind::kTruncatedNormal:
      return "truncated_normal(mean " + Num(p.mean) + ", sd " + Num(p.sd) + ", [" + Num(p.min) + ", " + Num(p.max) + "])";
    case DistKind::kUniform: return "uniform(" + Num(p.min) + ", " + Num(p.max) + ")";
    case DistKind::kLognormal: return "lognormal(mu " + Num(p.mu) + ", sigma " + Num(p.sigma) + ")";
    case DistKind::kDiscrete: {
      std::string s = "discrete(";
      double prev = 0;
      for (std::size_t i = 0; i < p.values.size(); ++i) {
        s += (i ? ", " : "") + Num(p.values[i]) + ": " + Num((p.cumulative[i] - prev) / p.cumulative.back());
        prev = p.cumulative[i];
      }
      return s + ")";
    }
    case DistKind::kFixed: return "fixed(" + Num(p.value) + ")";
  }
  return "?";
}

// shares of running sums
std::vector<double> Shares(const std::vector<double>& cumulative) {
  std::vector<double> s;
  double prev = 0;
  for (double c : cumulative) s.push_back((c - prev) / cumulative.back()), prev = c;
  return s;
}
std::vector<double> Running(const std::vector<double>& shares) {
  std::vector<double> c;
  double sum = 0;
  for (double x : shares) c.push_back(sum += x);
  return c;
}

// New shares from the weighted counts, floored at 1 % / K on the nominal's values, smoothed with the old
std::vector<double> UpdateShares(const std::vector<double>& nominal, const std::vector<double>& old,
                                 const std::vector<double>& counts, double smoothing) {
  double total = 0;
  for (double c : counts) total += c;
  const double floor = 0.01 / static_cast<double>(nominal.size());
  std::vector<double> s(nominal.size());
  double sum = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double fresh = nominal[i] > 0 ? std::max(counts[i] / total, floor) : 0.0;
    s[i] = smoothing * fresh + (1 - smoothing) * old[i];
    sum += s[i];
  }
  for (double& x : s) x /= sum;
  return s;
}

// The nominal's spread: the floor of a proposal's (5 % of it)
double NominalSpread(const Distribution& d) {
  switch (d.kind) {
    case DistKind::kNormal:
    case DistKind::kTruncatedNormal: return d.sd;
    case DistKind::kUniform: return (d.max - d.min) / std::sqrt(12.0);
    case DistKind::kLognormal: return d.sigma;
    default: return 0.0;
  }
}

// The proposal of a continuous nominal from the weighted mean m and sd s of
// the event's draws (of ln x for a lognormal), smoothed against the current one
Distribution Update(const Distribution& nominal, double m, double s, double smoothing) {
  const Distribution cur = nominal.proposal ? *nominal.proposal : nominal;
  const bool ln = nominal.kind == DistKind::kLognormal;
  const double cur_m = ln ? cur.mu : cur.kind == DistKind::kUniform ? 0.5 * (cur.min + cur.max) : cur.mean;
  const double cur_s = ln ? cur.sigma : cur.kind == DistKind::kUniform ? NominalSpread(cur) : cur.sd;
  const double mean = smoothing * m + (1 - smoothing) * cur_m;
  const double sd = std::max(smoothing * s + (1 - smoothing) * cur_s, 0.05 * NominalSpread(nominal));
  switch (nominal.kind) {
    case DistKind::kNormal: return Distribution::Normal(mean, sd);
    case DistKind::kLognormal: return Distribution::Lognormal(mean, sd);
    default: return Distribution::TruncatedNormal(std::clamp(mean, nominal.min, nominal.max), sd, nominal.min, nominal.max);
  }
}

// The samples of a pilot with the event: their draws and weights
class EliteSink final : public SampleSink {
 public:
  EliteSink(const Case& c, const CaseSampleSource& source, int column) : c_(c), source_(source), column_(column) {}
  void Consume(const SampleBatch& batch) override {
    StatisticsCollector collector(c_, source_, batch.size());
    collector.Consume(batch);
    const EventMatrix m = collector.Events();
    std::size_t r = 0;  // the finished samples are the matrix's rows, in order
    for (std::size_t k = batch.begin; k < batch.end; ++k) {
      if (batch.outcome(k).status == LaneStatus::kRunning) continue;
      ++finished_;
      double w = 1.0;
      BodyInit init;
      std::vector<StreamDraw> draws;
      if (m.Has(r++, static_cast<std::size_t>(column_))) {
        source_.Draw(k, &init, nullptr, nullptr, nullptr, &w, &draws);
        weights_.push_back(w);
        draws_.push_back(std::move(draws));
      }
    }
  }
  std::uint64_t finished() const { return finished_; }
  const std::vector<double>& weights() const { return weights_; }
  const std::vector<std::vector<StreamDraw>>& draws() const { return draws_; }

 private:
  const Case& c_;
  const CaseSampleSource& source_;
  int column_;
  std::uint64_t finished_ = 0;
  std::vector<double> weights_;
  std::vector<std::vector<StreamDraw>> draws_;
};

}  // namespace

std::vector<std::string> DescribeProposals(const Case& c) {
  Case copy = c;
  std::vector<std::string> out;
  for (const Quantity& q : Quantities(&copy.dispersions))
    if ((*q.dist)->proposal) out.push_back(q.name + ": " + Describe(*(*q.dist)->proposal));
  const DispersionSpec& d = c.dispersions;
  if (!d.debris_proposal_cumulative.empty()) {
    std::string s = "dispersions.debris: proposal weights";
    const std::vector<double> w = Shares(d.debris_proposal_cumulative);
    for (std::size_t i = 0; i < w.size(); ++i)
      s += (i ? ", " : " ") + c.debris[static_cast<std::size_t>(d.debris_classes[i])].name + " " + Num(w[i]);
    out.push_back(s);
  }
  return out;
}

AdaptReport AdaptProposals(Case* c, int threads) {
  AdaptReport report;
  if (!c->auto_proposal) return report;
  const AutoProposalSpec spec = *c->auto_proposal;
  report.event = spec.event;
  report.name = spec.name;
  // the event's column among the statistics' own events (a collector of no samples has them all)
  const int column = StatisticsCollector(*c, CaseSampleSource(*c), 0).Events().Find(spec.event, spec.name);
  if (column < 0) throw std::logic_error("AdaptProposals: the auto proposal's event is not one of the case's");
  const auto t0 = std::chrono::steady_clock::now();
  for (int it = 0; it < spec.iterations; ++it) {
    // the pilot: the case with its current proposals, samples of its own seed, nothing but the flights
    Case pilot = *c;
    pilot.monte_carlo.samples = spec.pilot;
    pilot.monte_carlo.seed = c->monte_carlo.seed ^ (0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(it + 1));
    pilot.statistics.shadow_3dof = false;
    pilot.model.stations = {};
    const CaseSampleSource source(pilot);
    EliteSink elite(pilot, source, column);
    RunScenarioOptions ro;
    ro.threads = threads;
    ro.sink = &elite;
    RunScenario(pilot, source, ro);
    const std::vector<double>& w = elite.weights();
    AdaptIteration iteration;
    iteration.samples = elite.finished();
    iteration.events = w.size();
    double sw = 0;
    for (double x : w) sw += x;
    iteration.estimate = elite.finished() > 0 ? sw / static_cast<double>(elite.finished()) : 0.0;
    if (iteration.events < spec.min_events)
      throw std::runtime_error(
          c->path + ": [monte_carlo] auto_proposal: pilot " + std::to_string(it + 1) + " of " +
          std::to_string(spec.pilot) + " samples had " + std::to_string(iteration.events) + " with the event (" +
          spec.event + " " + spec.name + "), fewer than min_events = " + std::to_string(spec.min_events) +
          ": raise pilot, or start from a proposal of your own aimed at the event");
    // each quantity's weighted mean and spread among the event's samples
    for (const Quantity& q : Quantities(&c->dispersions)) {
      const Distribution& nominal = **q.dist;
      const bool ln = nominal.kind == DistKind::kLognormal;
      if (nominal.kind == DistKind::kDiscrete) {
        std::vector<double> counts(nominal.values.size(), 0.0);
        for (std::size_t i = 0; i < w.size(); ++i)
          for (const StreamDraw& dr : elite.draws()[i])
            if (dr.stream == q.stream)
              for (std::size_t v = 0; v < nominal.values.size(); ++v)
                if (nominal.values[v] == dr.value) counts[v] += w[i];
        const std::vector<double> nom = Shares(nominal.cumulative);
        const std::vector<double> old = nominal.proposal ? Shares(nominal.proposal->cumulative) : nom;
        *q.dist = nominal.WithProposal(Distribution::Discrete(nominal.values, UpdateShares(nom, old, counts, spec.smoothing)));
        continue;
      }
      double s0 = 0, s1 = 0, s2 = 0;
      for (std::size_t i = 0; i < w.size(); ++i)
        for (const StreamDraw& dr : elite.draws()[i])
          if (dr.stream == q.stream) {
            const double x = ln ? std::log(dr.value) : dr.value;
            s0 += w[i], s1 += w[i] * x, s2 += w[i] * x * x;
          }
      if (!(s0 > 0)) continue;
      const double m = s1 / s0, sd = std::sqrt(std::max(0.0, s2 / s0 - m * m));
      *q.dist = nominal.WithProposal(Update(nominal, m, sd, spec.smoothing));
    }
    DispersionSpec& d = c->dispersions;
    if (!d.debris_classes.empty()) {
      std::vector<double> counts(d.debris_classes.size(), 0.0);
      for (std::size_t i = 0; i < w.size(); ++i)
        for (const StreamDraw& dr : elite.draws()[i])
          if (dr.stream == kStreamDebris) counts[static_cast<std::size_t>(dr.value)] += w[i];
      const std::vector<double> nom = Shares(d.debris_cumulative);
      const std::vector<double> old = d.debris_proposal_cumulative.empty() ? nom : Shares(d.debris_proposal_cumulative);
      d.debris_proposal_cumulative = Running(UpdateShares(nom, old, counts, spec.smoothing));
    }
    iteration.proposals = DescribeProposals(*c);
    report.iterations.push_back(std::move(iteration));
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace dtraj
