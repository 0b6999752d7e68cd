#include "io/ensemble_writers.hpp"

#include <cstdio>
#include <filesystem>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "io/case_reader.hpp"
#include "io/column_table.hpp"
#include "io/output_writers.hpp"
#include "kernel/euler.hpp"

namespace dtraj {
namespace fs = std::filesystem;

namespace {

// One summary column: a text or a number per row.
struct Column {
  std::string name;
  std::function<std::string(const EnsembleRow&)> text;  // set for text columns
  std::function<double(const EnsembleRow&)> number;     // set for number columns
};

std::vector<Column> MakeColumns(const EnsembleSummary& s) {
  std::vector<Column> cols;
  auto text = [&](const char* name, std::function<std::string(const EnsembleRow&)> f) {
    cols.push_back({name, std::move(f), nullptr});
  };
  auto number = [&](std::string name, std::function<double(const EnsembleRow&)> f) {
    cols.push_back({std::move(name), nullptr, std::move(f)});
  };
  const Units u = UnitsOf(s.units);
  const std::string L = u.length_name, V = u.velocity_name;
  // the columns of the release-list summary first, in their order
  text("id", [](const EnsembleRow& r) { return r.id; });
  text("debris", [](const EnsembleRow& r) { return r.debris; });
  text("end_reason", [](const EnsembleRow& r) { return std::string(LaneStatusName(r.outcome.status)); });
  number("t_end_s", [](const EnsembleRow& r) { return r.outcome.t_s; });
  const std::string state[6] = {"x_" + L, "y_" + L, "z_" + L, "vx_" + V, "vy_" + V, "vz_" + V};
  for (int i = 0; i < 6; ++i) {
    const double unit = i < 3 ? u.length : u.velocity;
    number(state[i], [i, unit](const EnsembleRow& r) { return r.outcome.x.s[i] / unit; });
  }
  number("steps", [](const EnsembleRow& r) { return r.outcome.steps; });
  number("rejected", [](const EnsembleRow& r) { return r.outcome.rejected; });
  number("evals", [](const EnsembleRow& r) { return r.outcome.evals; });
  number("out_of_table_steps", [](const EnsembleRow& r) { return r.outcome.out_of_table_steps; });
  number("rate_clamp_steps", [](const EnsembleRow& r) { return r.outcome.rate_clamp_steps; });
  number("atmosphere_clamp_steps", [](const EnsembleRow& r) { return r.outcome.atmosphere_clamp_steps; });
  number("min_step_steps", [](const EnsembleRow& r) { return r.outcome.min_step_steps; });
  // then the ensemble's
  number("sample", [](const EnsembleRow& r) { return static_cast<double>(r.sample); });
  text("release", [](const EnsembleRow& r) { return r.release; });
  // Euler angles relative to the level frame at the end point (local NED with the Earth model)
  auto euler = [&s](const EnsembleRow& r) {
    const Quatd q_WL = s.earth.on ? NedFrameAt(s.earth, r.outcome.x.p_W()) : s.q_WL;
    return Euler321FromQuat(Conj(q_WL) * r.outcome.x.q_WB());
  };
  number("psi_deg", [euler](const EnsembleRow& r) { return euler(r).psi * kRadToDeg; });
  number("theta_deg", [euler](const EnsembleRow& r) { return euler(r).theta * kRadToDeg; });
  number("phi_deg", [euler](const EnsembleRow& r) { return euler(r).phi * kRadToDeg; });
  const char* rates[3] = {"p_degps", "q_degps", "r_degps"};
  for (int i = 0; i < 3; ++i) {
    number(rates[i], [i](const EnsembleRow& r) { return r.outcome.x.s[BodyState<double>::kRate + i] * kRadToDeg; });
  }
  const double unit = u.length;
  number("max_cross_range_" + L, [unit](const EnsembleRow& r) { return r.outcome.max_cross_range_m / unit; });
  for (std::size_t j = 0; j < s.parameter_names.size(); ++j) {
    number(s.parameter_names[j], [j](const EnsembleRow& r) { return r.params[j]; });
  }
  if (s.weighted) number("weight", [](const EnsembleRow& r) { return r.weight; });
  if (s.shadow) {  // the 3-DOF shadow's end (appended: the columns before keep their places)
    text("shadow_end_reason", [](const EnsembleRow& r) { return std::string(LaneStatusName(r.shadow.status)); });
    auto finished = [](const EnsembleRow& r) { return r.shadow.status != LaneStatus::kRunning; };
    number("shadow_t_end_s", [finished](const EnsembleRow& r) { return finished(r) ? r.shadow.t_s : std::nan(""); });
    const char* xyz[3] = {"shadow_x_", "shadow_y_", "shadow_z_"};
    for (int i = 0; i < 3; ++i)
      number(xyz[i] + L, [i, unit, finished](const EnsembleRow& r) {
        return finished(r) ? r.shadow.x.s[i] / unit : std::nan("");
      });
  }
  return cols;
}

ColumnTable ToColumns(const EnsembleSummary& s) {
  ColumnTable t;
  for (const Column& c : MakeColumns(s)) {
    if (c.text) {
      std::vector<std::string> v;
      v.reserve(s.rows.size());
      for (const EnsembleRow& r : s.rows) v.push_back(c.text(r));
      t.AddText(c.name, std::move(v));
    } else {
      std::vector<double> v;
      v.reserve(s.rows.size());
      for (const EnsembleRow& r : s.rows) v.push_back(c.number(r));
      t.AddNumbers(c.name, std::move(v));
    }
  }
  return t;
}

}  // namespace

EnsembleRow MakeEnsembleRow(const Case& c, const CaseSampleSource& source, std::size_t k, const SampleOutcome& o,
                            const SampleOutcome* shadow) {
  EnsembleRow row;
  BodyInit init;
  int release = 0, debris = 0;
  source.Draw(k, &init, &row.params, &release, &debris, &row.weight);
  row.sample = k;
  row.id = source.SampleId(k);
  row.release = c.releases[static_cast<std::size_t>(release)].id;
  row.debris = c.debris[static_cast<std::size_t>(debris)].name;
  row.outcome = o;
  if (shadow) row.shadow = *shadow;
  return row;
}

EnsembleSummary MakeEnsembleSummary(const Case& c, const CaseSampleSource& source, const EnsembleResult& r,
                                    std::size_t begin, const EnsembleResult* shadow) {
  EnsembleSummary s;
  s.case_name = c.name;
  s.monte_carlo = c.monte_carlo.enabled;
  s.seed = c.monte_carlo.seed;
  s.samples = source.size();
  s.q_WL = LevelFrameFromGravity(c.model.env.gravity.g_W);
  s.earth = c.model.env.earth;
  s.units = c.units;
  s.parameter_names = source.ParameterNames();
  s.shadow = c.statistics.shadow_3dof;
  s.weighted = source.weighted();
  if (shadow && shadow->outcomes.size() != r.outcomes.size()) shadow = nullptr;
  s.rows.reserve(r.finished);
  for (std::size_t i = 0; i < r.outcomes.size(); ++i) {
    if (r.outcomes[i].status == LaneStatus::kRunning) continue;  // not flown
    s.rows.push_back(MakeEnsembleRow(c, source, begin + i, r.outcomes[i], shadow ? &shadow->outcomes[i] : nullptr));
  }
  return s;
}

std::vector<std::string> EnsembleSummaryColumns(const std::vector<std::string>& parameter_names, bool shadow) {
  EnsembleSummary s;
  s.parameter_names = parameter_names;
  s.shadow = shadow;
  std::vector<std::string> names;
  for (const Column& c : MakeColumns(s)) names.push_back(c.name);
  return names;
}

ColumnTable EnsembleSummaryTable(const EnsembleSummary& s) { return ToColumns(s); }

void WriteEnsembleSummaryCsv(std::ostream& os, const EnsembleSummary& s) { WriteCsv(os, ToColumns(s)); }

void WriteEnsembleSummaryCsvFile(const std::string& path, const EnsembleSummary& s) {
  WriteCsvFile(path, ToColumns(s));
}

void WriteEnsembleSummaryHdf5(const std::string& path, const EnsembleSummary& s) {
  EnsembleSummaryStream stream("", path, s);
  stream.Append(s.rows);
  stream.Finish();
}

EnsembleSummaryStream::EnsembleSummaryStream(const std::string& csv_path, const std::string& h5_path,
                                             const EnsembleSummary& header)
    : h5_(h5_path) {
  s_ = header;
  s_.rows.clear();
  table_ = std::make_unique<TableStream>(csv_path, h5_path, "/summary", ToColumns(s_));
}

EnsembleSummaryStream::~EnsembleSummaryStream() = default;

std::uint64_t EnsembleSummaryStream::rows() const { return table_->rows(); }

void EnsembleSummaryStream::Append(std::vector<EnsembleRow> rows) {
  s_.rows = std::move(rows);
  table_->Append(ToColumns(s_));
  s_.rows.clear();
}

void EnsembleSummaryStream::Finish() {
  try {
    table_->SetText("case", s_.case_name);
    table_->SetText("dtraj_version", DTRAJ_VERSION);
    table_->SetFlag("monte_carlo", s_.monte_carlo);
    if (s_.monte_carlo) table_->SetCount("seed", s_.seed);
    table_->SetCount("samples", s_.samples);
    table_->SetCount("samples_finished", table_->rows());
    table_->SetFlag("interrupted", table_->rows() < s_.samples);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(h5_ + ": " + e.what());
  }
  table_->Commit();
}

}  // namespace dtraj
