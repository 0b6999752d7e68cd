#include "app/run_console.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <map>
#include <string>

#include "io/case_reader.hpp"
#include "io/output_writers.hpp"
#include "run/run_memory.hpp"

namespace dtraj::cli {

std::atomic<bool> g_cancel{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the SIGINT handler may only touch a lock-free atomic");

namespace {

extern "C" void OnSigint(int) { g_cancel.store(true); }

std::string Duration(double s) {
  const long long t = static_cast<long long>(s + 0.5);
  char buf[64];
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%lldh%02lldm", t / 3600, (t / 60) % 60);
  } else if (t >= 60) {
    std::snprintf(buf, sizeof buf, "%lldm%02llds", t / 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%llds", t);
  }
  return buf;
}

}  // namespace

SigintGuard::SigintGuard() {
  g_cancel.store(false);
  struct sigaction sa {};
  sa.sa_handler = OnSigint;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  installed_ = sigaction(SIGINT, &sa, &old_) == 0;
}

SigintGuard::~SigintGuard() {
  if (installed_) sigaction(SIGINT, &old_, nullptr);
}

namespace {

std::string G4(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

// "0.0123 [0.0101, 0.0148]"
std::string FormatInterval(const Proportion& p) { return G4(p.p) + " [" + G4(p.lo) + ", " + G4(p.hi) + "]"; }

}  // namespace

void ProgressDisplay::Update(const RunProgress& p) {
  if (!enabled_ || p.elapsed_s <= 0) return;
  const double rate = static_cast<double>(p.done) / p.elapsed_s;
  const double pct = p.total > 0 ? 100.0 * static_cast<double>(p.done) / static_cast<double>(p.total) : 100.0;
  const std::string left = p.done > 0 ? Duration(static_cast<double>(p.total - std::min(p.done, p.total)) / rate) : "?";
  if (p.targets) {  // a precision-driven run: to the next look, and each target as of the last one
    std::string targets;
    for (const TargetStatus& t : *p.targets)
      targets += "; " + t.target.name + " " + (t.n > 0 ? FormatInterval(t.interval) : std::string("?")) +
                 (t.met ? " met" : "");
    std::fprintf(stderr, "\rdtraj: %zu samples, next look %zu, %.0f/s%s\033[K", p.done, p.total, rate, targets.c_str());
  } else {
    std::fprintf(stderr, "\rdtraj: %zu/%zu samples (%.0f%%), %.0f/s, %s left\033[K", p.done, p.total, pct, rate,
                 left.c_str());
  }
  printed_ = true;
}

void ProgressDisplay::Clear() {
  if (printed_) std::fprintf(stderr, "\r\033[K");
  printed_ = false;
}

std::string DescribeCase(const Case& c, std::size_t samples) {
  std::string s = "dtraj: case '" + c.name + "' (" + c.path + "): ";
  const std::size_t n = c.releases.size();
  if (c.monte_carlo.enabled) {
    s += "Monte Carlo, " + std::to_string(samples) + (samples == 1 ? " sample" : " samples") + " of " +
         std::to_string(n) + (n == 1 ? " release" : " releases") + ", seed " + std::to_string(c.monte_carlo.seed) +
         ", ";
  } else {
    s += std::to_string(n) + (n == 1 ? " trajectory, " : " trajectories, ");
  }
  s += std::string(c.model.dynamics.dof == Dof::k3 ? "3-DOF, " : "6-DOF, ") + MethodName(c.model.integrator.method);
  return s;
}

namespace {

// Per facility surface hit, the drawn input with the largest first-order
// index of the hit (drivers.csv's rank 1), on one line.
void PrintTopDrivers(const EnsembleStatistics& st, std::ostream& os) {
  bool header = false;
  for (const DriverRow& d : st.drivers) {
    if (d.event != "hit" || d.name == "ground" || d.rank != 1) continue;
    if (!header) os << "top driver per surface hit (first-order index of the hit; statistics/drivers.csv):\n";
    header = true;
    char line[256];
    std::snprintf(line, sizeof line, "  %-13s %-16s S = %.3f  (an input that does nothing: ~%.2g)\n", d.name.c_str(),
                  d.parameter.c_str(), d.first_order_index, d.null_sd);
    os << line;
  }
}

}  // namespace

void PrintProbabilities(const EnsembleStatistics& st, std::ostream& os) {
  bool header = false;
  for (const ProbabilityRow& r : st.probabilities) {
    if (r.group != "all" || (r.event != "hit" && r.event != "zone" && r.event != "energy")) continue;
    if (!header) {
      if (st.weighted)  // importance-sampled: each row's interval is Wilson's at its effective sample size
        os << "probabilities (importance-sampled: weighted estimates, 95 % intervals; the weights' effective sample "
              "size is " << G4(st.ess) << " of " << r.prob.n << " samples):\n";
      else
        os << "probabilities (95 % Wilson intervals, " << r.prob.n << " samples):\n";
      header = true;
    }
    char line[256];
    const std::string name = r.event == "energy" ? r.name + " > " + FormatNumber(st.energy_threshold_J) + " J" : r.name;
    std::snprintf(line, sizeof line, "  %-6s %-24s %9.5f  [%.5f, %.5f]  (%llu)\n", r.event.c_str(), name.c_str(),
                  r.prob.p, r.prob.lo, r.prob.hi, static_cast<unsigned long long>(r.prob.k));
    os << line;
  }
  const std::vector<ProbabilityRow> riskiest = RiskiestReleaseTimes(st);
  if (!riskiest.empty()) os << "riskiest release-time window per surface (highest P(hit)):\n";
  for (const ProbabilityRow& r : riskiest) {
    char line[256];
    std::snprintf(line, sizeof line, "  %-13s released in [%s) s: %.5f  [%.5f, %.5f]  (%llu of %llu)\n",
                  r.name.c_str(), r.group_name.c_str(), r.prob.p, r.prob.lo, r.prob.hi,
                  static_cast<unsigned long long>(r.prob.k), static_cast<unsigned long long>(r.prob.n));
    os << line;
  }
  PrintTopDrivers(st, os);
}

void PrintShadow(const EnsembleStatistics& st, std::ostream& os) {
  if (!st.shadow.enabled) return;
  bool header = false;
  for (const ShadowRow& r : st.shadow.rows) {
    if (r.event != "hit" || r.name == "ground") continue;  // the facility surfaces
    if (!header) {
      os << "6-DOF against its 3-DOF shadow (" << st.shadow.pairs
         << " paired samples; statistics/shadow.csv, shadow_samples.csv):\n";
      header = true;
    }
    const PairedProportions& x = r.test;
    char line[256];
    std::snprintf(line, sizeof line, "  hit    %-24s 6-DOF %.5f  3-DOF %.5f  only 6-DOF %llu, only 3-DOF %llu  McNemar p %.3g\n",
                  r.name.c_str(), x.p_a, x.p_b, static_cast<unsigned long long>(x.only_a),
                  static_cast<unsigned long long>(x.only_b), x.p_value);
    os << line;
  }
}

FolderRunOptions ConsoleFolderOptions(int threads, bool no_history, ProgressDisplay* progress) {
  FolderRunOptions fo;
  fo.threads = threads;
  fo.history = !no_history;
  fo.memory_bytes = MemoryLimitBytes();
  fo.cancel = &g_cancel;
  fo.progress = [progress](const RunProgress& p) { progress->Update(p); };
  return fo;
}

void PrintPrecision(const PrecisionReport& r, std::ostream& os) {
  const std::string why = r.stopped_by == "targets"       ? "every target met"
                          : r.stopped_by == "max_samples" ? "max_samples reached, not every target met"
                                                          : "interrupted";
  os << "precision: " << r.samples << " of at most " << r.plan.looks.back() << " samples (look " << r.looks << " of "
     << r.plan.looks.size() << "): " << why << "\n";
  os << "  each interval is exact at " << G4(100.0 * (1.0 - r.plan.look_alpha()))
     << " % per look, so >= " << FormatNumber(100.0 * (1.0 - r.plan.alpha)) << " % wherever the run stopped\n";
  for (const TargetStatus& t : r.targets) {
    const PrecisionGoal& g = t.target.goal;
    const std::string goal = g.half_width > 0 ? "+-" + FormatNumber(g.half_width)
                                              : "+-" + FormatNumber(100.0 * g.rel_half_width) + " %";
    os << "  " << t.target.event << " " << t.target.name << ": " << t.k << " of " << t.n << ", P = "
       << (t.n > 0 ? FormatInterval(t.interval) : std::string("(no look reached)")) << ", goal " << goal
       << (t.met ? ": met" : ": not met") << "\n";
  }
}

void PrintReport(const Case& c, const FolderRunReport& r, const std::string& out) {
  std::cout << DescribeCase(c, r.samples) << "\n";
  std::cout << "finished: " << r.finished << " of " << r.samples << " in "
            << FormatNumber(std::round(r.seconds * 1e3) / 1e3) << " s\n";
  std::cout << "end reasons:\n";
  std::map<std::string, std::uint64_t> by_reason;  // by name, as listed before
  for (int i = 0; i < kNumLaneStatus; ++i) {
    const std::uint64_t count = r.by_status[static_cast<std::size_t>(i)];
    if (count > 0) by_reason[LaneStatusName(static_cast<LaneStatus>(i))] = count;
  }
  for (const auto& [reason, count] : by_reason) std::cout << "  " << reason << ": " << count << "\n";
  if (r.out_of_table > 0)
    std::cout << "out of table: " << r.out_of_table << (r.out_of_table == 1 ? " sample" : " samples")
              << " left the aero table's range (clamped; summary column out_of_table_steps)\n";
  if (r.adapt) {  // the pilots of the automatic proposal, and what it found
    const AdaptReport& a = *r.adapt;
    std::cout << "auto proposal (cross-entropy, " << a.iterations.size() << " pilots toward " << a.event << " "
              << a.name << ", " << G4(a.seconds) << " s):";
    for (const AdaptIteration& it : a.iterations) std::cout << " " << it.events << "/" << it.samples;
    std::cout << " samples with the event\n";
    if (!a.iterations.empty())
      for (const std::string& p : a.iterations.back().proposals) std::cout << "  " << p << "\n";
  }
  if (r.precision) PrintPrecision(*r.precision, std::cout);
  if (r.statistics) PrintProbabilities(*r.statistics, std::cout);
  if (r.statistics) PrintShadow(*r.statistics, std::cout);
  std::cout << "summary: " << r.summary_csv << ", " << r.summary_h5 << "\n";
  if (!r.events_csv.empty())
    std::cout << "events: " << r.events_csv << ", " << r.events_h5 << " (" << r.contacts << " surface contacts)\n";
  if (r.histories > 0) {
    std::cout << "histories: " << r.trajectories_dir << "/<id>.csv (" << r.histories
              << (r.histories == 1 ? " trajectory" : " trajectories") << ")\n";
  }
  if (r.statistics) std::cout << "statistics: " << r.statistics_dir << "/ (probabilities, envelopes, impact densities)\n";
  if (!r.manifest.empty()) std::cout << "manifest: " << r.manifest << " (run " << r.run_id << ": build, inputs' SHA-256, stopping, machine)\n";
  if (!r.paraview_dir.empty())
    std::cout << "ParaView: " << r.paraview_dir << "/ (scene.vtp, impacts.vtp, trajectories.vtp, bodies.pvd)\n";
  std::cout << "plots: dtraj report " << out << "\n";
}

}  // namespace dtraj::cli
