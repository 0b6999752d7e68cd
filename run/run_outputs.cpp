#include "run/run_outputs.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace dtraj {

EventTable MakeEventTable(const Case& c, const CaseSampleSource& source, std::vector<SampleContact> contacts) {
  EventTable t;
  t.case_name = c.name;
  for (const SurfaceSpec& s : c.surface_specs) t.surface_names.push_back(s.name);
  for (std::size_t k = 0; k < source.size(); ++k) t.sample_ids.push_back(source.SampleId(k));
  t.contacts = std::move(contacts);
  return t;
}

void WriteParaView(const Case& c, const EnsembleResult& r, std::size_t begin, const std::vector<TrackHistory>& tracks,
                   const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create the folder: " + ec.message());
  const std::filesystem::path d(dir);
  if (c.facility) WriteVtpFile((d / "scene.vtp").string(), ScenePolyData(c.facility->scene().surfaces()));
  std::vector<ImpactPoint> points;
  for (const SampleContact& x : r.contacts)
    points.push_back({x.event.p_W, x.sample, x.event.surface, static_cast<int>(x.event.kind), x.event.normal_speed_mps,
                      x.event.kinetic_energy_J});
  const Vec3d up = c.model.env.up_W();
  for (std::size_t i = 0; i < r.outcomes.size(); ++i) {
    const SampleOutcome& o = r.outcomes[i];
    if (o.status != LaneStatus::kGround) continue;
    // the body's mass is not in the outcome: the ground points carry the normal speed only
    points.push_back({o.x.p_W(), static_cast<std::int64_t>(begin + i), -1, static_cast<int>(ContactKind::kImpact),
                      std::fabs(Dot(o.x.v_W(), up)), std::nan("")});
  }
  WriteVtpFile((d / "impacts.vtp").string(), ImpactsPolyData(points));
  WriteVtpFile((d / "trajectories.vtp").string(), TrajectoriesPolyData(tracks));
  WriteBodiesSeries(dir, "bodies", tracks, c.output.animation_dt_s);
}

}  // namespace dtraj
