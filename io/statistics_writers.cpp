#include "io/statistics_writers.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "io/column_table.hpp"

namespace dtraj {
namespace {

namespace fs = std::filesystem;

ColumnTable Probabilities(const EnsembleStatistics& s) {
  ColumnTable t;
  std::vector<std::string> group, group_name, event, name;
  std::vector<double> k, n, p, lo, hi, ess;
  for (const ProbabilityRow& r : s.probabilities) {
    group.push_back(r.group), group_name.push_back(r.group_name), event.push_back(r.event), name.push_back(r.name);
    k.push_back(static_cast<double>(r.prob.k)), n.push_back(static_cast<double>(r.prob.n));
    p.push_back(r.prob.p), lo.push_back(r.prob.lo), hi.push_back(r.prob.hi), ess.push_back(r.prob.ess);
  }
  t.AddText("group", group);
  t.AddText("group_name", group_name);
  t.AddText("event", event);
  t.AddText("name", name);
  t.AddNumbers("count", k);
  t.AddNumbers("samples", n);
  t.AddNumbers("p", p);
  t.AddNumbers("lo95", lo);
  t.AddNumbers("hi95", hi);
  if (s.weighted) t.AddNumbers("ess", ess);  // importance-sampled: the effective sample size of each interval
  return t;
}

ColumnTable Envelope(const EnsembleStatistics& s) {
  static const char* kNames[7] = {"q0.5_m", "q5_m", "q25_m", "q50_m", "q75_m", "q95_m", "q99.5_m"};
  ColumnTable t;
  std::vector<std::string> release;
  std::vector<double> station, d, ref, reached, q[7];
  for (const EnvelopeRow& r : s.envelopes) {
    release.push_back(r.release);
    station.push_back(r.station), d.push_back(r.downrange_m), ref.push_back(r.reference_m);
    reached.push_back(static_cast<double>(r.reached));
    for (int i = 0; i < 7; ++i) q[i].push_back(r.q[i]);
  }
  t.AddText("release", release);
  t.AddNumbers("station", station);
  t.AddNumbers("downrange_m", d);
  t.AddNumbers("reference_m", ref);
  t.AddNumbers("reached", reached);
  for (int i = 0; i < 7; ++i) t.AddNumbers(kNames[i], q[i]);
  return t;
}

ColumnTable Planes(const EnsembleStatistics& s) {
  ColumnTable t;
  std::vector<std::string> surface;
  std::vector<double> v[17];
  for (const ImpactDensity& d : s.densities) {
    surface.push_back(d.surface);
    const double x[17] = {d.u_W.x, d.u_W.y, d.u_W.z, d.v_W.x, d.v_W.y, d.v_W.z, d.normal_W.x, d.normal_W.y,
                          d.normal_W.z, d.u0_m, d.v0_m, d.bin_m, double(d.nu), double(d.nv),
                          static_cast<double>(d.impacts), static_cast<double>(d.samples), 0};
    for (int i = 0; i < 16; ++i) v[i].push_back(x[i]);
  }
  static const char* kNames[16] = {"ux", "uy", "uz", "vx", "vy", "vz", "nx", "ny", "nz", "u0_m", "v0_m", "bin_m",
                                   "nu", "nv", "impacts", "samples"};
  t.AddText("surface", surface);
  for (int i = 0; i < 16; ++i) t.AddNumbers(kNames[i], v[i]);
  // a moving surface's map is unrolled in its own frame (u = radius x azimuth, v = station)
  std::vector<std::string> frame;
  std::vector<double> radius;
  for (const ImpactDensity& d : s.densities) {
    frame.push_back(d.unrolled ? "unrolled" : "W");
    radius.push_back(d.unrolled ? d.radius_m : std::nan(""));
  }
  t.AddText("frame", frame);
  t.AddNumbers("radius_m", radius);
  return t;
}

ColumnTable Zones(const EnsembleStatistics& s) {
  ColumnTable t;
  std::vector<std::string> name, surface;
  std::vector<double> v[6];
  for (const Zone& z : s.zones) {
    name.push_back(z.name);
    surface.push_back(z.surface < 0 ? "ground" : s.surface_names[static_cast<std::size_t>(z.surface)]);
    const double x[6] = {z.min_W.x, z.min_W.y, z.min_W.z, z.max_W.x, z.max_W.y, z.max_W.z};
    for (int i = 0; i < 6; ++i) v[i].push_back(x[i]);
  }
  static const char* kNames[6] = {"min_x_m", "min_y_m", "min_z_m", "max_x_m", "max_y_m", "max_z_m"};
  t.AddText("name", name);
  t.AddText("surface", surface);
  for (int i = 0; i < 6; ++i) t.AddNumbers(kNames[i], v[i]);
  return t;
}

ColumnTable Energies(const EnsembleStatistics& s) {
  ColumnTable t;
  std::vector<std::string> surface, debris;
  std::vector<double> impacts, threshold, above, q[6];
  for (const EnergyRow& r : s.energies) {
    surface.push_back(r.surface);
    debris.push_back(r.debris);
    impacts.push_back(static_cast<double>(r.impacts));
    threshold.push_back(s.energy_threshold_J > 0.0 ? s.energy_threshold_J : std::nan(""));
    above.push_back(s.energy_threshold_J > 0.0 ? static_cast<double>(r.above) : std::nan(""));
    for (int i = 0; i < 6; ++i) q[i].push_back(r.q[i]);
  }
  static const char* kNames[6] = {"q5_J", "q25_J", "q50_J", "q75_J", "q95_J", "max_J"};
  t.AddText("surface", surface);
  t.AddText("debris", debris);
  t.AddNumbers("impacts", impacts);
  t.AddNumbers("threshold_J", threshold);
  t.AddNumbers("above", above);
  for (int i = 0; i < 6; ++i) t.AddNumbers(kNames[i], q[i]);
  return t;
}

ColumnTable Drivers(const EnsembleStatistics& s) {
  ColumnTable t;
  std::vector<std::string> event, name, parameter, category;
  std::vector<double> with, samples, bins, index, null_sd, rank, q_event[5], q_all[5], share_event, share_all;
  for (const DriverRow& r : s.drivers) {
    event.push_back(r.event);
    name.push_back(r.name);
    parameter.push_back(r.parameter);
    with.push_back(static_cast<double>(r.samples_with_event));
    samples.push_back(static_cast<double>(r.samples));
    bins.push_back(r.bins);
    index.push_back(r.first_order_index);
    null_sd.push_back(r.null_sd);
    rank.push_back(r.rank);
    for (int i = 0; i < 5; ++i) q_event[i].push_back(r.q_event[i]), q_all[i].push_back(r.q_all[i]);
    category.push_back(r.category);
    share_event.push_back(r.category_share_event);
    share_all.push_back(r.category_share_all);
  }
  static const char* kQ[5] = {"q5", "q25", "q50", "q75", "q95"};
  t.AddText("event", event);
  t.AddText("name", name);
  t.AddText("parameter", parameter);
  t.AddNumbers("samples_with_event", with);
  t.AddNumbers("samples", samples);
  t.AddNumbers("bins", bins);
  t.AddNumbers("first_order_index", index);
  t.AddNumbers("null_sd", null_sd);
  t.AddNumbers("rank", rank);
  for (int i = 0; i < 5; ++i) t.AddNumbers(std::string(kQ[i]) + "_event", q_event[i]);
  for (int i = 0; i < 5; ++i) t.AddNumbers(std::string(kQ[i]) + "_all", q_all[i]);
  t.AddText("category", category);
  t.AddNumbers("category_share_event", share_event);
  t.AddNumbers("category_share_all", share_all);
  return t;
}

ColumnTable Bins(const ImpactDensity& d) {
  ColumnTable t;
  std::vector<double> iu, iv, u, v, count, density;
  for (int j = 0; j < d.nv; ++j)
    for (int i = 0; i < d.nu; ++i) {
      iu.push_back(i), iv.push_back(j);
      u.push_back(d.u0_m + (i + 0.5) * d.bin_m), v.push_back(d.v0_m + (j + 0.5) * d.bin_m);
      count.push_back(static_cast<double>(d.counts[static_cast<std::size_t>(j * d.nu + i)]));
      density.push_back(d.Density(i, j));
    }
  t.AddNumbers("iu", iu);
  t.AddNumbers("iv", iv);
  t.AddNumbers("u_m", u);
  t.AddNumbers("v_m", v);
  t.AddNumbers("count", count);
  t.AddNumbers("density_per_m2", density);
  return t;
}

// shadow.csv: each event of the "all" group in 6-DOF and in the 3-DOF shadow
ColumnTable Shadow(const EnsembleStatistics& s) {
  ColumnTable t;
  std::vector<std::string> event, name;
  std::vector<double> v[11];
  for (const ShadowRow& r : s.shadow.rows) {
    event.push_back(r.event), name.push_back(r.name);
    const PairedProportions& x = r.test;
    const double row[11] = {static_cast<double>(x.n), static_cast<double>(x.k_a), x.p_a, static_cast<double>(x.k_b),
                            x.p_b, static_cast<double>(x.only_a), static_cast<double>(x.only_b), x.difference, x.lo,
                            x.hi, x.p_value};
    for (int i = 0; i < 11; ++i) v[i].push_back(row[i]);
  }
  static const char* kNames[11] = {"samples", "k_6dof", "p_6dof", "k_3dof", "p_3dof", "only_6dof", "only_3dof",
                                   "difference", "lo95", "hi95", "mcnemar_p"};
  t.AddText("event", event);
  t.AddText("name", name);
  for (int i = 0; i < 11; ++i) t.AddNumbers(kNames[i], v[i]);
  return t;
}

// shadow_samples.csv: every sample whose outcome of an event differs
ColumnTable ShadowSamples(const EnsembleStatistics& s) {
  ColumnTable t;
  std::vector<double> sample;
  std::vector<std::string> event, name, mode;
  for (const ShadowSample& x : s.shadow.samples) {
    sample.push_back(static_cast<double>(x.sample));
    event.push_back(x.event), name.push_back(x.name), mode.push_back(x.in_6dof ? "6dof" : "3dof");
  }
  t.AddNumbers("sample", sample);
  t.AddText("event", event);
  t.AddText("name", name);
  t.AddText("only_in", mode);
  return t;
}

}  // namespace

ColumnTable WithRunId(ColumnTable t, const std::string& run_id) {
  if (!run_id.empty()) t.AddText("run_id", std::vector<std::string>(t.rows(), run_id));
  return t;
}

ColumnTable ProbabilityTable(const EnsembleStatistics& s) { return WithRunId(Probabilities(s), s.run_id); }
ColumnTable EnvelopeTable(const EnsembleStatistics& s) { return WithRunId(Envelope(s), s.run_id); }
ColumnTable ImpactPlaneTable(const EnsembleStatistics& s) { return WithRunId(Planes(s), s.run_id); }
ColumnTable ZoneTable(const EnsembleStatistics& s) { return WithRunId(Zones(s), s.run_id); }
ColumnTable EnergyTable(const EnsembleStatistics& s) { return WithRunId(Energies(s), s.run_id); }
ColumnTable ImpactBinTable(const ImpactDensity& d, const std::string& run_id) { return WithRunId(Bins(d), run_id); }
ColumnTable ShadowTable(const EnsembleStatistics& s) { return WithRunId(Shadow(s), s.run_id); }
ColumnTable ShadowSampleTable(const EnsembleStatistics& s) { return WithRunId(ShadowSamples(s), s.run_id); }
ColumnTable DriverTable(const EnsembleStatistics& s) { return WithRunId(Drivers(s), s.run_id); }

std::string SafeName(const std::string& surface) {
  std::string s = surface;
  for (char& c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-')) c = '_';
  return s;
}

std::string ImpactTableName(const std::string& surface) { return "impacts_" + SafeName(surface) + ".csv"; }

std::vector<std::string> WriteStatistics(const std::string& dir, const std::string& case_name,
                                         const EnsembleStatistics& s) {
  std::vector<std::string> written;
  auto csv = [&](const std::string& name, const ColumnTable& t) {
    const std::string path = (fs::path(dir) / name).string();
    WriteCsvFile(path, t);
    written.push_back(path);
  };
  csv("probabilities.csv", ProbabilityTable(s));
  csv("envelope.csv", EnvelopeTable(s));
  csv("impact_planes.csv", ImpactPlaneTable(s));
  csv("zones.csv", ZoneTable(s));
  csv("energies.csv", EnergyTable(s));
  for (const ImpactDensity& d : s.densities) csv(ImpactTableName(d.surface), ImpactBinTable(d, s.run_id));
  csv("drivers.csv", DriverTable(s));
  if (s.shadow.enabled) {
    csv("shadow.csv", ShadowTable(s));
    csv("shadow_samples.csv", ShadowSampleTable(s));
  }

  const std::string h5_path = (fs::path(dir) / "statistics.h5").string();
  try {
    Hdf5Builder h5;
    h5.SetText("/", "case", case_name);
    h5.SetText("/", "dtraj_version", DTRAJ_VERSION);
    h5.SetCount("/", "samples", s.samples);
    h5.SetCount("/", "samples_finished", s.finished);
    if (!s.run_id.empty()) {  // the run's manifest, beside the statistics folder
      h5.SetText("/", "run_id", s.run_id);
      h5.SetText("/", "manifest", "../manifest.json");
    }
    h5.AddTable("/probabilities", Probabilities(s));
    h5.AddTable("/envelope", Envelope(s));
    h5.AddTable("/zones", Zones(s));
    h5.AddTable("/energies", Energies(s));
    if (s.shadow.enabled) {
      h5.AddGroup("/shadow");
      h5.SetCount("/shadow", "pairs", s.shadow.pairs);
      h5.AddTable("/shadow/events", Shadow(s));
      h5.AddTable("/shadow/samples", ShadowSamples(s));
    }
    h5.AddTable("/drivers", Drivers(s));
    h5.AddGroup("/impacts");
    for (const ImpactDensity& d : s.densities) {
      const std::string g = "/impacts/" + SafeName(d.surface);
      h5.AddTable(g, Bins(d));
      h5.SetNumbers(g, "u_W", {d.u_W.x, d.u_W.y, d.u_W.z});
      h5.SetNumbers(g, "v_W", {d.v_W.x, d.v_W.y, d.v_W.z});
      h5.SetNumbers(g, "normal_W", {d.normal_W.x, d.normal_W.y, d.normal_W.z});
      h5.SetNumbers(g, "origin_bin_m", {d.u0_m, d.v0_m, d.bin_m});
      h5.SetCount(g, "nu", static_cast<std::uint64_t>(d.nu));
      h5.SetCount(g, "nv", static_cast<std::uint64_t>(d.nv));
      h5.SetCount(g, "impacts", d.impacts);
      h5.SetText(g, "frame", d.unrolled ? "unrolled" : "W");
      if (d.unrolled) h5.SetNumbers(g, "radius_m", {d.radius_m});
    }
    h5.Write(h5_path);
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    throw std::runtime_error(what.rfind(h5_path, 0) == 0 ? what : h5_path + ": " + what);
  }
  written.push_back(h5_path);
  return written;
}

}  // namespace dtraj
