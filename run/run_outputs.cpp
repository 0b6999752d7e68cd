#include "run/run_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "kernel/euler.hpp"

namespace dtraj {

EventTable MakeEventTable(const Case& c, const CaseSampleSource& source, std::vector<SampleContact> contacts) {
  EventTable t;
  t.case_name = c.name;
  for (const SurfaceSpec& s : c.surface_specs) t.surface_names.push_back(s.name);
  // ids of the samples the contacts span only (--sample K of a huge ensemble needs one)
  if (!contacts.empty()) {
    const auto by_sample = [](const SampleContact& a, const SampleContact& b) { return a.sample < b.sample; };
    const auto [lo, hi] = std::minmax_element(contacts.begin(), contacts.end(), by_sample);
    t.first_sample = lo->sample;
    for (std::int64_t k = lo->sample; k <= hi->sample; ++k) {
      t.sample_ids.push_back(source.SampleId(static_cast<std::size_t>(k)));
    }
  }
  t.contacts = std::move(contacts);
  return t;
}

void AddImpactPoints(const Case& c, const SampleBatch& batch, std::vector<ImpactPoint>* points) {
  // sample by sample, its contacts then its ground end: the same points in
  // the same order however the samples were batched (a merged run's file)
  const Vec3d up = c.model.env.up_W();
  std::size_t next = 0;  // the first contact not yet taken (contacts are by sample)
  for (std::size_t k = batch.begin; k < batch.end; ++k) {
    for (; next < batch.contacts.size() && batch.contacts[next].sample == static_cast<std::int64_t>(k); ++next) {
      const SampleContact& x = batch.contacts[next];
      points->push_back({x.event.p_W, x.sample, x.event.surface, static_cast<int>(x.event.kind),
                         x.event.normal_speed_mps, x.event.kinetic_energy_J});
    }
    const SampleOutcome& o = batch.outcome(k);
    if (o.status != LaneStatus::kGround) continue;
    // the body's mass is not in the outcome: the ground points carry the normal speed only
    points->push_back({o.x.p_W(), static_cast<std::int64_t>(k), -1, static_cast<int>(ContactKind::kImpact),
                       std::fabs(Dot(o.x.v_W(), up)), std::nan("")});
  }
}

void WriteParaView(const Case& c, const std::vector<ImpactPoint>& points, const std::vector<TrackHistory>& tracks,
                   const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create the folder: " + ec.message());
  const std::filesystem::path d(dir);
  if (c.facility) WriteVtpFile((d / "scene.vtp").string(), ScenePolyData(c.facility->surfaces()));
  WriteVtpFile((d / "impacts.vtp").string(), ImpactsPolyData(points));
  WriteVtpFile((d / "trajectories.vtp").string(), TrajectoriesPolyData(tracks));
  WriteBodiesSeries(dir, "bodies", tracks, c.output.animation_dt_s);
  // moving surfaces (a rising vehicle): the scene at the bodies' frame times
  if (c.facility && c.facility->Moving()) {
    const int frames = AnimationFrames(TracksEnd(tracks), c.output.animation_dt_s);
    WriteSeries(dir, "surfaces", frames, c.output.animation_dt_s,
                [&](double t) { return ScenePolyData(c.facility->SurfacesAt(t)); });
  }
}

RunFolderWriter::RunFolderWriter(const Case& c, const CaseSampleSource& source, std::uint64_t samples,
                                 const std::string& dir)
    : c_(c), source_(source), by_status_(kNumLaneStatus, 0) {
  const std::filesystem::path d(dir);
  summary_csv = (d / "summary.csv").string();
  summary_h5 = (d / "summary.h5").string();
  EnsembleSummary header;
  header.case_name = c.name;
  header.monte_carlo = c.monte_carlo.enabled;
  header.seed = c.monte_carlo.seed;
  header.samples = samples;
  header.q_WL = LevelFrameFromGravity(c.model.env.gravity.g_W);
  header.earth = c.model.env.earth;
  header.units = c.units;
  header.parameter_names = source.ParameterNames();
  header.shadow = c.statistics.shadow_3dof;
  header.weighted = source.weighted();
  summary_ = std::make_unique<EnsembleSummaryStream>(summary_csv, summary_h5, header);
  if (c.facility) {
    events_csv = (d / "events.csv").string();
    events_h5 = (d / "events.h5").string();
    std::vector<std::string> names;
    for (const SurfaceSpec& s : c.surface_specs) names.push_back(s.name);
    events_ = std::make_unique<EventsStream>(events_csv, events_h5, c.name, std::move(names));
  }
  if (c.statistics.enabled) statistics_ = std::make_unique<StatisticsCollector>(c, source, samples);
}

RunFolderWriter::~RunFolderWriter() = default;

void RunFolderWriter::Consume(const SampleBatch& batch) {
  std::vector<EnsembleRow> rows;
  for (std::size_t k = batch.begin; k < batch.end; ++k) {
    const SampleOutcome& o = batch.outcome(k);
    if (o.status == LaneStatus::kRunning) continue;  // not flown
    rows.push_back(MakeEnsembleRow(c_, source_, k, o, batch.shadow_outcome(k)));
    if (k < list_below_) finished_below_.push_back(k);
    ++by_status_[static_cast<std::size_t>(o.status)];
    out_of_table_ += o.out_of_table_steps > 0;
  }
  finished_ += rows.size();
  summary_->Append(std::move(rows));
  contacts_ += batch.contacts.size();
  if (events_) {
    EventTable t;
    t.first_sample = static_cast<std::int64_t>(batch.begin);
    for (std::size_t k = batch.begin; k < batch.end; ++k) t.sample_ids.push_back(source_.SampleId(k));
    t.contacts = batch.contacts;
    events_->Append(t);
  }
  if (statistics_) statistics_->Consume(batch);
  if (c_.output.paraview) AddImpactPoints(c_, batch, &points_);
}

void RunFolderWriter::SetEnsembleSize(std::uint64_t samples) {
  summary_->SetSamples(samples);
  if (statistics_) statistics_->SetSamples(samples);
}

void RunFolderWriter::Finish() {
  summary_->Finish();
  if (events_) events_->Finish();
}

}  // namespace dtraj
