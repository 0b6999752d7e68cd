#include "analysis/statistics.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dtraj {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Largest bin count per axis of an impact density (keeps a stray far point
// from making a huge, empty grid).
constexpr int kMaxBins = 400;
// Bins across the larger extent when the case does not set the bin size.
constexpr int kAutoBins = 40;

Vec3d Unit(const Vec3d& v) { return (1.0 / Norm(v)) * v; }

// The plane an impact density is drawn on: the plan view (downrange,
// cross-range) for the ground and for surfaces hit from above or from all
// sides; otherwise the wall's own plane, u horizontal along it and v up it.
void ChoosePlane(const StatisticsInput& in, const std::vector<const ImpactRecord*>& pts, ImpactDensity* d) {
  d->u_W = in.downrange_W;
  d->v_W = in.cross_W;
  d->normal_W = in.up_W;
  if (pts.empty() || pts.front()->surface == kGroundSurface) return;
  Vec3d n{0, 0, 0};
  for (const ImpactRecord* p : pts) n = n + p->n_W;
  n = (1.0 / static_cast<double>(pts.size())) * n;
  if (Norm(n) < 0.5) return;  // hit from every side: no one plane shows it
  n = Unit(n);
  if (std::fabs(Dot(n, in.up_W)) > 0.9) return;  // a floor or a roof
  d->u_W = Unit(Cross(in.up_W, n));
  d->v_W = Cross(n, d->u_W);
  d->normal_W = n;
}

// The unrolled map of a moving surface: the radius of its impacts about its
// frame's z axis (their median; 1 m if they all lie on the axis).
double UnrolledRadius(const std::vector<const ImpactRecord*>& pts) {
  std::vector<double> r;
  for (const ImpactRecord* p : pts) r.push_back(std::hypot(p->p_S.x, p->p_S.y));
  if (r.empty()) return 1.0;
  std::nth_element(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2), r.end());
  const double med = r[r.size() / 2];
  return med > 0 ? med : 1.0;
}

ImpactDensity Bin(const StatisticsInput& in, const std::vector<std::int64_t>& record_of, const std::string& name,
                  const std::vector<const ImpactRecord*>& pts, bool unrolled) {
  ImpactDensity d;
  d.surface = name;
  d.samples = in.samples;
  d.unrolled = unrolled;
  if (unrolled) d.radius_m = UnrolledRadius(pts);
  else ChoosePlane(in, pts, &d);
  if (pts.empty()) return d;
  // the map's coordinates of an impact
  auto uv = [&](const ImpactRecord* p, double* u, double* v) {
    if (d.unrolled) {
      double a = std::atan2(p->p_S.y, p->p_S.x);
      if (a < 0) a += 2 * kPi;
      *u = d.radius_m * a, *v = p->p_S.z;
    } else {
      *u = Dot(p->p_W, d.u_W), *v = Dot(p->p_W, d.v_W);
    }
  };
  double u_lo = std::numeric_limits<double>::infinity(), u_hi = -u_lo, v_lo = u_lo, v_hi = -u_lo;
  for (const ImpactRecord* p : pts) {
    double u, v;
    uv(p, &u, &v);
    u_lo = std::min(u_lo, u), u_hi = std::max(u_hi, u);
    v_lo = std::min(v_lo, v), v_hi = std::max(v_hi, v);
  }
  // at least 1 m across: a lone impact gets a readable bin, not a point
  const double extent = std::max({u_hi - u_lo, v_hi - v_lo, 1.0});
  double bin = in.bin_m > 0 ? in.bin_m : NiceCeil(extent / kAutoBins);
  if (extent / bin > kMaxBins - 1) bin = NiceCeil(extent / (kMaxBins - 1));
  d.bin_m = bin;
  d.u0_m = std::floor(u_lo / bin) * bin;
  d.v0_m = std::floor(v_lo / bin) * bin;
  d.nu = std::min(kMaxBins, static_cast<int>(std::floor((u_hi - d.u0_m) / bin)) + 1);
  d.nv = std::min(kMaxBins, static_cast<int>(std::floor((v_hi - d.v0_m) / bin)) + 1);
  d.counts.assign(static_cast<std::size_t>(d.nu) * static_cast<std::size_t>(d.nv), 0);
  if (in.weighted) d.weights.assign(d.counts.size(), 0.0);
  for (const ImpactRecord* p : pts) {
    double u, v;
    uv(p, &u, &v);
    const int iu = std::clamp(static_cast<int>(std::floor((u - d.u0_m) / bin)), 0, d.nu - 1);
    const int iv = std::clamp(static_cast<int>(std::floor((v - d.v0_m) / bin)), 0, d.nv - 1);
    const std::size_t bin_index = static_cast<std::size_t>(iv) * static_cast<std::size_t>(d.nu) + static_cast<std::size_t>(iu);
    ++d.counts[bin_index];
    if (in.weighted) d.weights[bin_index] += in.records[static_cast<std::size_t>(record_of[static_cast<std::size_t>(p->sample)])].weight;
    ++d.impacts;
  }
  return d;
}

bool InBox(const Zone& z, const Vec3d& p) {
  return p.x >= z.min_W.x && p.x <= z.max_W.x && p.y >= z.min_W.y && p.y <= z.max_W.y && p.z >= z.min_W.z &&
         p.z <= z.max_W.z;
}

void AddGroupRows(const StatisticsInput& in, const EventMatrix& m, const std::string& group, const std::string& name,
                  const std::vector<std::size_t>& members, std::vector<ProbabilityRow>* out) {
  const std::uint64_t n = members.size();
  std::vector<double> w;
  std::vector<char> y(members.size());
  if (in.weighted)
    for (std::size_t r : members) w.push_back(in.records[r].weight);
  for (std::size_t c = 0; c < m.columns(); ++c) {
    std::uint64_t k = 0;
    for (std::size_t r : members) k += m.Has(r, c);
    if (!in.weighted) {
      out->push_back({group, name, m.event[c], m.name[c], WilsonInterval(k, n)});
      continue;
    }
    for (std::size_t i = 0; i < members.size(); ++i) y[i] = m.Has(members[i], c);
    // the whole ensemble's probability, unbiased; a group's, relative to the group's own (estimated) share
    out->push_back({group, name, m.event[c], m.name[c], WeightedProportion(w, y, group != "all")});
  }
}

// Sorted values with their weights, and their percentiles (weighted or not).
void Percentiles(std::vector<std::pair<double, double>>* vw, bool weighted, const double* qs, int nq, double* out) {
  std::sort(vw->begin(), vw->end());
  if (weighted) {
    for (int i = 0; i < nq; ++i) out[i] = WeightedQuantile(*vw, qs[i]);
    return;
  }
  std::vector<double> v;
  v.reserve(vw->size());
  for (const auto& [x, wx] : *vw) v.push_back(x);
  for (int i = 0; i < nq; ++i) out[i] = Quantile(v, qs[i]);
}

// The contacts' kinetic energies per facility surface, all classes and each.
void Energies(const StatisticsInput& in, const std::vector<std::int64_t>& record_of, std::vector<EnergyRow>* out) {
  const std::size_t nsurf = in.surface_names.size(), nd = in.debris_names.size();
  std::vector<std::vector<std::pair<double, double>>> e(nsurf * (nd + 1));  // [surface * (nd + 1) + 0 (all) or 1 + class]
  for (const ImpactRecord& c : in.contacts) {
    if (!std::isfinite(c.kinetic_energy_J) || c.sample < 0 || static_cast<std::size_t>(c.sample) >= record_of.size())
      continue;
    const std::int64_t r = record_of[static_cast<std::size_t>(c.sample)];
    if (r < 0) continue;
    const std::size_t base = static_cast<std::size_t>(c.surface) * (nd + 1);
    const SampleRecord& rec = in.records[static_cast<std::size_t>(r)];
    e[base].emplace_back(c.kinetic_energy_J, rec.weight);
    e[base + 1 + static_cast<std::size_t>(rec.debris)].emplace_back(c.kinetic_energy_J, rec.weight);
  }
  for (std::size_t s = 0; s < nsurf; ++s) {
    if (e[s * (nd + 1)].empty()) continue;
    for (std::size_t d = 0; d <= nd; ++d) {
      std::vector<std::pair<double, double>>& v = e[s * (nd + 1) + d];
      if (d > 0 && v.empty()) continue;
      EnergyRow row;
      row.surface = in.surface_names[s];
      row.debris = d == 0 ? "all" : in.debris_names[d - 1];
      row.impacts = v.size();
      Percentiles(&v, in.weighted, kEnergyQuantiles, 5, row.q);
      if (in.energy_threshold_J > 0.0)
        for (const auto& [x, wx] : v) row.above += x > in.energy_threshold_J;
      row.q[5] = v.back().first;
      out->push_back(row);
    }
  }
}

std::string ShortestText(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// The "release_time" groups: samples by release time in bins [T1, T2) of
// in.release_time_bin_s (0: NiceCeil of a tenth of the span), empty bins
// left out; none when every sample was released at the same time.
void ReleaseTimeGroups(const StatisticsInput& in, const EventMatrix& m, std::vector<ProbabilityRow>* out) {
  if (in.records.empty()) return;
  double lo = in.records[0].t_release_s, hi = lo;
  for (const SampleRecord& r : in.records) {
    lo = std::min(lo, r.t_release_s);
    hi = std::max(hi, r.t_release_s);
  }
  if (!(hi > lo)) return;
  constexpr int kMaxTimeBins = 1000;
  double bin = in.release_time_bin_s > 0.0 ? in.release_time_bin_s : NiceCeil((hi - lo) / 10.0);
  bin = std::max(bin, (hi - lo) / (kMaxTimeBins - 1));  // a bin too fine for the span is widened
  const double start = std::floor(lo / bin) * bin;
  const int nb = std::min(kMaxTimeBins, static_cast<int>(std::floor((hi - start) / bin)) + 1);
  std::vector<std::vector<std::size_t>> members(static_cast<std::size_t>(nb));
  for (std::size_t r = 0; r < in.records.size(); ++r) {
    const int b = std::clamp(static_cast<int>(std::floor((in.records[r].t_release_s - start) / bin)), 0, nb - 1);
    members[static_cast<std::size_t>(b)].push_back(r);
  }
  for (int b = 0; b < nb; ++b) {
    if (members[static_cast<std::size_t>(b)].empty()) continue;
    // edges rounded to 12 significant digits: 6 x 0.4 reads 2.4, not 2.4000000000000004
    auto edge = [&](int i) {
      const double e = start + i * bin;
      if (e == 0.0) return ShortestText(0.0);
      const double scale = std::pow(10.0, 11 - std::floor(std::log10(std::fabs(e))));
      return ShortestText(std::round(e * scale) / scale);
    };
    const std::string name = edge(b) + ":" + edge(b + 1);
    AddGroupRows(in, m, "release_time", name, members[static_cast<std::size_t>(b)], out);
  }
}

void Envelopes(const StatisticsInput& in, std::vector<EnvelopeRow>* out) {
  const std::size_t nr = in.release_names.size();
  if (in.station_count <= 0 || in.reference_stations.size() != nr) return;
  std::vector<std::vector<double>> held(nr);
  for (std::size_t r = 0; r < nr; ++r) held[r] = HeldReference(in.reference_stations[r]);
  std::vector<std::vector<std::pair<double, double>>> dev(nr + 1);  // per release, then pooled: (deviation, weight)
  for (int j = 0; j < in.station_count; ++j) {
    for (auto& v : dev) v.clear();
    for (const SampleRecord& s : in.records) {
      if (!s.stations) continue;
      const double c = s.stations[j];
      if (std::isnan(c)) continue;
      const std::vector<double>& ref = held[static_cast<std::size_t>(s.release)];
      const double x = c - (static_cast<std::size_t>(j) < ref.size() ? ref[static_cast<std::size_t>(j)] : 0.0);
      dev[static_cast<std::size_t>(s.release)].emplace_back(x, s.weight);
      dev[nr].emplace_back(x, s.weight);
    }
    for (std::size_t r = 0; r <= nr; ++r) {
      if (r == nr && nr == 1) break;  // one release: the pooled rows would repeat it
      std::vector<std::pair<double, double>>& v = dev[r];
      EnvelopeRow row;
      row.release = r < nr ? in.release_names[r] : "all";
      row.station = j;
      row.downrange_m = (j + 1) * in.station_step_m;
      row.reference_m = r < nr && static_cast<std::size_t>(j) < held[r].size() ? held[r][static_cast<std::size_t>(j)] : kNaN;
      row.reached = v.size();
      Percentiles(&v, in.weighted, kEnvelopeQuantiles, 7, row.q);
      out->push_back(row);
    }
  }
}

}  // namespace

namespace {

// Wilson's score interval of an estimate p from nn (possibly effective, not
// whole) samples; at p = 0 (or 1) it ends exactly at 0 (or 1).
void WilsonScore(double p, double nn, double z, double* lo, double* hi) {
  const double z2 = z * z;
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z / (1 + z2 / nn) * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
  *lo = p <= 0.0 ? 0.0 : std::max(0.0, centre - half);  // clamp the round-off
  *hi = p >= 1.0 ? 1.0 : std::min(1.0, centre + half);
}

}  // namespace

Proportion WilsonInterval(std::uint64_t k, std::uint64_t n, double z) {
  Proportion r;
  r.k = k;
  r.n = n;
  r.ess = static_cast<double>(n);
  if (n == 0) {
    r.p = r.lo = r.hi = kNaN;
    return r;
  }
  const double nn = static_cast<double>(n);
  r.p = static_cast<double>(k) / nn;
  WilsonScore(k == n ? 1.0 : r.p, nn, z, &r.lo, &r.hi);
  return r;
}

double KishEss(const std::vector<double>& w) {
  double s = 0, s2 = 0;
  for (double x : w) s += x, s2 += x * x;
  return s2 > 0 ? s * s / s2 : 0.0;
}

Proportion WeightedProportion(const std::vector<double>& w, const std::vector<char>& y, bool ratio, double z) {
  if (w.size() != y.size()) throw std::invalid_argument("WeightedProportion: one event flag per weight expected");
  Proportion r;
  r.n = w.size();
  for (char e : y) r.k += e != 0;
  double sw = 0, swy = 0;
  for (std::size_t i = 0; i < w.size(); ++i) sw += w[i], swy += y[i] ? w[i] : 0.0;
  const double n = static_cast<double>(w.size());
  // no weight, or one overflowed (a likelihood ratio past 1e308): no estimate rather than a wrong one
  if (w.empty() || !(sw > 0) || !std::isfinite(sw)) {
    r.p = r.lo = r.hi = r.ess = kNaN;
    return r;
  }
  r.p = ratio ? swy / sw : swy / n;
  double v = 0;  // the estimate's variance
  for (std::size_t i = 0; i < w.size(); ++i) {
    const double d = ratio ? w[i] * ((y[i] ? 1.0 : 0.0) - r.p) : (y[i] ? w[i] : 0.0) - r.p;
    v += d * d;
  }
  v /= ratio ? sw * sw : n * n;
  const double p = std::clamp(r.p, 0.0, 1.0);  // weights can carry an unbiased estimate past 1
  r.ess = v > 0 && p > 0 && p < 1 ? p * (1 - p) / v : KishEss(w);
  WilsonScore(p, r.ess, z, &r.lo, &r.hi);
  return r;
}

double WeightedQuantile(const std::vector<std::pair<double, double>>& all, double q) {
  // values of weight 0 (the nominal cannot draw them) are not there at all
  std::vector<std::pair<double, double>> kept;
  const bool drop = std::any_of(all.begin(), all.end(), [](const auto& v) { return !(v.second > 0); });
  if (drop)
    for (const auto& v : all)
      if (v.second > 0) kept.push_back(v);
  const std::vector<std::pair<double, double>>& sorted = drop ? kept : all;
  if (sorted.empty()) return kNaN;
  double total = 0;
  for (const auto& [x, w] : sorted) total += w;
  const double span = total - sorted.back().second;  // value i sits at (weight below it) / span: the last at 1
  if (!(span > 0)) return sorted.back().first;
  double below = 0;
  for (std::size_t i = 0; i + 1 < sorted.size(); ++i) {
    const double at = below / span, next = (below + sorted[i].second) / span;
    if (q <= next && next > at) return sorted[i].first + (q - at) / (next - at) * (sorted[i + 1].first - sorted[i].first);
    below += sorted[i].second;
  }
  return sorted.back().first;
}

double NiceCeil(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= x * (1 - 1e-12)) return m * p;
  return 10.0 * p;
}

double Quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const double h = q * static_cast<double>(sorted.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (h - static_cast<double>(i)) * (sorted[i + 1] - sorted[i]);
}

double ImpactDensity::Density(int iu, int iv) const {
  const std::size_t i = static_cast<std::size_t>(iv) * static_cast<std::size_t>(nu) + static_cast<std::size_t>(iu);
  const double c = weights.empty() ? static_cast<double>(counts[i]) : weights[i];
  return samples > 0 ? c / (static_cast<double>(samples) * bin_m * bin_m) : kNaN;
}

std::vector<double> HeldReference(const std::vector<double>& reference) {
  std::vector<double> held(reference.size());
  double last = 0.0;
  for (std::size_t j = 0; j < reference.size(); ++j) {
    if (!std::isnan(reference[j])) last = reference[j];
    held[j] = last;
  }
  return held;
}

namespace {

// What every statistic starts from: the record of each sample number, every
// impact point (the contacts, and the ends on the ground), and the events.
struct Prepared {
  std::vector<std::int64_t> record_of;  // sample number -> record (-1: not finished)
  std::vector<ImpactRecord> points;
  EventMatrix events;
};

Prepared Prepare(const StatisticsInput& in) {
  const std::size_t ns = in.surface_names.size() + 1, nz = in.zones.size(), nrec = in.records.size();
  Prepared out;
  std::vector<std::int64_t>& record_of = out.record_of;
  record_of.assign(static_cast<std::size_t>(in.samples), -1);
  for (std::size_t r = 0; r < nrec; ++r) {
    const SampleRecord& s = in.records[r];
    if (s.sample < 0 || static_cast<std::uint64_t>(s.sample) >= in.samples)
      throw std::invalid_argument("statistics: record of sample " + std::to_string(s.sample) + " outside the ensemble of " +
                                  std::to_string(in.samples));
    if (s.release < 0 || static_cast<std::size_t>(s.release) >= in.release_names.size() || s.debris < 0 ||
        static_cast<std::size_t>(s.debris) >= in.debris_names.size())
      throw std::invalid_argument("statistics: sample " + std::to_string(s.sample) +
                                  " names a release or debris class that does not exist");
    record_of[static_cast<std::size_t>(s.sample)] = static_cast<std::int64_t>(r);
  }
  for (const Zone& z : in.zones)
    if (z.surface < kGroundSurface || z.surface >= static_cast<int>(in.surface_names.size()))
      throw std::invalid_argument("statistics: zone '" + z.name + "' names a surface that does not exist");

  std::vector<ImpactRecord>& points = out.points;
  points.reserve(in.contacts.size() + nrec);
  for (const ImpactRecord& c : in.contacts) {
    if (c.surface < 0 || c.surface >= static_cast<int>(in.surface_names.size()))
      throw std::invalid_argument("statistics: contact of sample " + std::to_string(c.sample) +
                                  " on a surface that does not exist");
    points.push_back(c);
  }
  for (const SampleRecord& s : in.records)
    if (s.status == LaneStatus::kGround) points.push_back({s.sample, kGroundSurface, ContactKind::kImpact, s.p_end_W, in.up_W});

  // the columns, in the order of a group's probability rows
  EventMatrix& m = out.events;
  const bool energy = in.energy_threshold_J > 0.0;
  auto column = [&](const std::string& event, const std::string& name) {
    m.event.push_back(event);
    m.name.push_back(name);
  };
  for (std::size_t s = 0; s < ns; ++s) column("hit", s == 0 ? "ground" : in.surface_names[s - 1]);
  for (std::size_t z = 0; z < nz; ++z) column("zone", in.zones[z].name);
  const std::size_t end0 = m.columns();
  for (int st = 1; st < kNumLaneStatus; ++st) column("end", LaneStatusName(static_cast<LaneStatus>(st)));
  const std::size_t out_of_table = m.columns();
  column("end", "out_of_table_excursion");
  const std::size_t energy0 = m.columns() - 1;  // + surface index + 1 (the ground has none)
  if (energy)
    for (std::size_t s = 1; s < ns; ++s) column("energy", in.surface_names[s - 1]);
  const std::size_t nc = m.columns();
  m.records = nrec;
  m.flags.assign(nrec * nc, 0);
  for (std::size_t r = 0; r < nrec; ++r) {
    const SampleRecord& s = in.records[r];
    if (s.status != LaneStatus::kRunning) m.flags[r * nc + end0 + static_cast<std::size_t>(s.status) - 1] = 1;
    m.flags[r * nc + out_of_table] = s.out_of_table;
  }
  for (const ImpactRecord& p : points) {
    const std::int64_t r = p.sample >= 0 && static_cast<std::uint64_t>(p.sample) < in.samples
                               ? record_of[static_cast<std::size_t>(p.sample)]
                               : -1;
    if (r < 0) continue;  // a sample that did not finish
    char* row = m.flags.data() + static_cast<std::size_t>(r) * nc;
    const std::size_t s = static_cast<std::size_t>(p.surface + 1);
    row[s] = 1;
    if (energy && s > 0 && p.kinetic_energy_J > in.energy_threshold_J) row[energy0 + s] = 1;
    for (std::size_t z = 0; z < nz; ++z)
      if (in.zones[z].surface == p.surface && InBox(in.zones[z], p.p_W)) row[ns + z] = 1;
  }
  return out;
}

}  // namespace

int EventMatrix::Find(const std::string& ev, const std::string& nm) const {
  for (std::size_t c = 0; c < columns(); ++c)
    if (event[c] == ev && name[c] == nm) return static_cast<int>(c);
  return -1;
}

EventMatrix SampleEvents(const StatisticsInput& in) { return Prepare(in).events; }

EnsembleStatistics ComputeStatistics(const StatisticsInput& in) {
  const std::size_t ns = in.surface_names.size() + 1, nrec = in.records.size();
  const Prepared prep = Prepare(in);
  const EventMatrix& f = prep.events;
  std::vector<std::vector<const ImpactRecord*>> by_surface(ns);
  for (const ImpactRecord& p : prep.points) {
    const std::int64_t r = p.sample >= 0 && static_cast<std::uint64_t>(p.sample) < in.samples
                               ? prep.record_of[static_cast<std::size_t>(p.sample)]
                               : -1;
    if (r >= 0) by_surface[static_cast<std::size_t>(p.surface + 1)].push_back(&p);
  }

  EnsembleStatistics out;
  out.samples = in.samples;
  out.finished = nrec;
  out.surface_names = in.surface_names;
  out.zones = in.zones;
  std::vector<std::size_t> all(nrec);
  for (std::size_t r = 0; r < nrec; ++r) all[r] = r;
  out.weighted = in.weighted;
  if (in.weighted) {
    std::vector<double> w;
    for (const SampleRecord& r : in.records) w.push_back(r.weight);
    out.ess = KishEss(w);
  }
  AddGroupRows(in, f, "all", "all", all, &out.probabilities);
  for (std::size_t d = 0; d < in.debris_names.size(); ++d) {
    std::vector<std::size_t> m;
    for (std::size_t r = 0; r < nrec; ++r)
      if (static_cast<std::size_t>(in.records[r].debris) == d) m.push_back(r);
    AddGroupRows(in, f, "debris", in.debris_names[d], m, &out.probabilities);
  }
  for (std::size_t q = 0; q < in.release_names.size(); ++q) {
    std::vector<std::size_t> m;
    for (std::size_t r = 0; r < nrec; ++r)
      if (static_cast<std::size_t>(in.records[r].release) == q) m.push_back(r);
    AddGroupRows(in, f, "release", in.release_names[q], m, &out.probabilities);
  }
  ReleaseTimeGroups(in, f, &out.probabilities);

  for (std::size_t s = 0; s < ns; ++s) {
    if (s > 0 && by_surface[s].empty()) continue;
    const bool moves = s > 0 && s - 1 < in.surface_moves.size() && in.surface_moves[s - 1];
    out.densities.push_back(Bin(in, prep.record_of, s == 0 ? "ground" : in.surface_names[s - 1], by_surface[s], moves));
  }
  Envelopes(in, &out.envelopes);
  out.energy_threshold_J = in.energy_threshold_J;
  Energies(in, prep.record_of, &out.energies);
  return out;
}

std::vector<ProbabilityRow> RiskiestReleaseTimes(const EnsembleStatistics& st) {
  std::vector<ProbabilityRow> out;
  for (const ProbabilityRow& r : st.probabilities) {
    if (r.group != "release_time" || r.event != "hit" || r.name == "ground" || r.prob.k == 0) continue;
    auto it = std::find_if(out.begin(), out.end(), [&](const ProbabilityRow& o) { return o.name == r.name; });
    if (it == out.end()) out.push_back(r);
    else if (r.prob.p > it->prob.p) *it = r;
  }
  return out;
}

}  // namespace dtraj
