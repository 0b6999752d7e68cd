#include "io/field_loader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "geometry/structured_field.hpp"
#include "geometry/unstructured_field.hpp"
#include "io/loci_reader.hpp"

namespace dtraj {

namespace fs = std::filesystem;

namespace {

std::string Bounds(const Box3& b) {
  std::ostringstream s;
  s.precision(6);
  s << "x [" << b.lo.x << ", " << b.hi.x << "] y [" << b.lo.y << ", " << b.hi.y << "] z [" << b.lo.z << ", " << b.hi.z
    << "] m";
  return s.str();
}

// Snapshot times: the user's, else those the files carry, else 0 for one.
std::vector<double> SnapshotTimes(const FieldSpec& spec, std::size_t count, const std::vector<double>& from_files,
                                  const char* what) {
  if (!spec.times_s.empty()) {
    if (spec.times_s.size() != count)
      throw InputError(spec.where, "field.times has " + std::to_string(spec.times_s.size()) + " entries for " +
                                       std::to_string(count) + " " + what);
    return spec.times_s;
  }
  if (count == 1) return {0.0};
  bool usable = from_files.size() == count;
  for (std::size_t k = 1; usable && k < count; ++k) usable = from_files[k] > from_files[k - 1];
  for (double t : from_files) usable = usable && std::isfinite(t);
  if (!usable)
    throw InputError(spec.where, std::string("the ") + what +
                                     " carry no increasing times; give field.times (one per snapshot, in s)");
  return from_files;
}

void Place(const FieldSpec& spec, Vec3d* p) { *p = spec.origin_W + *p * spec.length_unit_m; }

LoadedField LoadPlot3d(const FieldSpec& spec) {
  LoadedField out;
  std::string grid_path = spec.grid;
  std::vector<std::string> q_paths = spec.solutions;
  std::vector<double> meta_times;
  Plot3dHints hints = spec.hints;
  ReferenceState ref = spec.reference;
  if (!spec.meta.empty()) {
    const Plot3dMeta meta = ReadPlot3dMeta(spec.meta);
    if (meta.files.empty()) throw InputError({spec.meta, 0}, "the meta file lists no files");
    grid_path = meta.files.front().xyz;
    for (const Plot3dSeriesEntry& e : meta.files) {
      if (e.xyz != grid_path)
        throw InputError({spec.meta, 0}, "the series changes its grid file (" + e.xyz +
                                             "); dtraj needs one grid for all snapshots");
      if (e.q.empty()) throw InputError({spec.meta, 0}, "a series entry has no q file");
      q_paths.push_back(e.q);
      meta_times.push_back(e.time);
    }
    // the case's hints win over the meta file's
    auto fill = [](auto& dst, const auto& src) { if (!dst) dst = src; };
    fill(hints.encoding, meta.hints.encoding);
    fill(hints.byte_order, meta.hints.byte_order);
    fill(hints.marker_bytes, meta.hints.marker_bytes);
    fill(hints.multi, meta.hints.multi);
    fill(hints.ndim, meta.hints.ndim);
    fill(hints.real_bytes, meta.hints.real_bytes);
    fill(hints.iblank, meta.hints.iblank);
    if (meta.gamma) ref.gamma = *meta.gamma;
    if (meta.R) ref.R_JpkgK = *meta.R;
  }
  if (q_paths.empty()) throw InputError(spec.where, "field.solutions: at least one Q file is needed");
  Plot3dGrid grid = ReadPlot3dGrid(grid_path, hints);
  out.warnings.insert(out.warnings.end(), grid.warnings.begin(), grid.warnings.end());

  std::size_t total_nodes = 0;
  for (const StructuredBlock& b : grid.blocks) total_nodes += b.num_nodes();
  std::vector<Plot3dSolution> solutions;
  std::vector<double> header_times;
  for (const std::string& q : q_paths) {
    solutions.push_back(ReadPlot3dSolution(q, grid));
    const Plot3dSolution& s = solutions.back();
    out.warnings.insert(out.warnings.end(), s.warnings.begin(), s.warnings.end());
    header_times.push_back(s.blocks.empty() ? 0.0 : s.blocks.front().time);
  }
  const std::vector<double> times =
      SnapshotTimes(spec, solutions.size(), meta_times.empty() ? header_times : meta_times, "Q files");
  GasSnapshots snaps;
  for (std::size_t s = 0; s < solutions.size(); ++s) {
    std::size_t offset = 0;
    for (std::size_t b = 0; b < grid.blocks.size(); ++b) {
      // (ConvertQ adds the outer faces' free-stream findings to the warnings, unless the user gave a box)
      const NodalGas g = ConvertQ(solutions[s], static_cast<int>(b), ref, &out.warnings);
      try {
        snaps.Add(times[s], g, offset, total_nodes);
      } catch (const std::invalid_argument& e) {
        throw InputError(spec.where, e.what());
      }
      offset += grid.blocks[b].num_nodes();
    }
    // the user's box is in grid units: checked before Place moves the grid into W
    if (ref.freestream_box) {
      const std::vector<std::string> found = CheckFreeStreamBox(grid, solutions[s], ref);
      out.warnings.insert(out.warnings.end(), found.begin(), found.end());
    }
  }
  for (StructuredBlock& b : grid.blocks)
    for (Vec3d& p : b.p_W) Place(spec, &p);
  const std::size_t nblocks = grid.blocks.size();
  std::shared_ptr<StructuredField> f;
  try {
    f = std::make_shared<StructuredField>(std::move(grid.blocks), std::move(snaps));
  } catch (const std::invalid_argument& e) {
    throw InputError({grid_path, 0}, e.what());
  }
  std::ostringstream s;
  s << "Plot3D " << grid_path << ": " << nblocks << " block(s), " << f->num_cells() << " cells, "
    << solutions.size() << " snapshot(s); " << Bounds(f->bounds());
  out.summary = s.str();
  out.field = std::move(f);
  return out;
}

LoadedField LoadLoci(const FieldSpec& spec) {
  LoadedField out;
  VogGrid grid = ReadVog(spec.grid);
  out.warnings.insert(out.warnings.end(), grid.warnings.begin(), grid.warnings.end());
  const std::string case_name = spec.case_name.empty() ? fs::path(spec.grid).stem().string() : spec.case_name;
  std::vector<std::string> its = spec.iterations;
  if (its.empty()) its = ListLociIterations(spec.output_dir, case_name);
  if (its.empty())
    throw InputError({spec.output_dir, 0}, "no solutions of case \"" + case_name + "\" (no r_sca.*_" + case_name +
                                               " files)");
  std::vector<LociSolution> sols;
  std::vector<double> file_times;
  for (const std::string& it : its) {
    sols.push_back(ReadLociSolution(spec.output_dir, case_name, it, grid.mesh.num_nodes(), spec.pambient_Pa));
    file_times.push_back(sols.back().time_s);
  }
  const std::vector<double> times = SnapshotTimes(spec, sols.size(), file_times, "Loci iterations");
  GasSnapshots snaps;
  for (std::size_t s = 0; s < sols.size(); ++s) {
    try {
      snaps.Add(times[s], sols[s].gas, 0, grid.mesh.num_nodes());
    } catch (const std::invalid_argument& e) {
      throw InputError(spec.where, e.what());
    }
  }
  // Node positions written with the solution (grid_pos) replace the .vog's;
  // a grid that moves between snapshots is not supported.
  if (!sols.front().p_W.empty()) grid.mesh.p_W = sols.front().p_W;
  for (const LociSolution& sol : sols) {
    auto same = [](const Vec3d& a, const Vec3d& b) { return a.x == b.x && a.y == b.y && a.z == b.z; };
    if (!sol.p_W.empty() &&
        !std::equal(sol.p_W.begin(), sol.p_W.end(), grid.mesh.p_W.begin(), grid.mesh.p_W.end(), same))
      throw InputError({sol.grid_pos_file, 0}, "the grid moves between iterations (its grid_pos differs from the "
                                               "first iteration's); dtraj needs one grid for all snapshots");
  }
  // Overset blanking (grid_iblank) holds for every snapshot alike; a moving
  // overset assembly, whose blanking changes between snapshots, is not supported.
  const LociSolution& first = sols.front();
  for (const LociSolution& sol : sols) {
    if (sol.iblank == first.iblank) continue;
    auto lacks = [](const LociSolution& a, const LociSolution& b) {
      return "iteration " + a.iteration + " has no grid_iblank file, iteration " + b.iteration + " has";
    };
    const std::string how = sol.iblank.empty()     ? lacks(sol, first)
                            : first.iblank.empty() ? lacks(first, sol)
                                                   : "iteration " + sol.iteration + "'s differs from iteration " +
                                                         first.iteration + "'s";
    throw InputError({sol.iblank.empty() ? first.iblank_file : sol.iblank_file, 0},
                     "the iblank differs between iterations (" + how +
                         "); a moving overset assembly is not supported: dtraj needs one iblank for all snapshots");
  }
  for (Vec3d& p : grid.mesh.p_W) Place(spec, &p);
  std::shared_ptr<UnstructuredField> f;
  try {
    f = std::make_shared<UnstructuredField>(std::move(grid.mesh), std::move(snaps), first.iblank);
  } catch (const std::invalid_argument& e) {
    throw InputError({spec.grid, 0}, e.what());
  }
  std::ostringstream s;
  s << "Loci " << spec.grid << ": " << f->mesh().num_cells << " cells";
  if (!first.iblank.empty()) s << " (" << f->num_blanked_cells() << " blanked by " << first.iblank_file << ")";
  s << ", " << sols.size() << " snapshot(s); " << Bounds(f->bounds());
  out.summary = s.str();
  out.field = std::move(f);
  return out;
}

}  // namespace

LoadedField LoadField(const FieldSpec& spec) {
  return spec.format == FieldFormat::kPlot3d ? LoadPlot3d(spec) : LoadLoci(spec);
}

}  // namespace dtraj
