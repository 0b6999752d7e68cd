#include "io/field_loader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "geometry/layered_field.hpp"
#include "geometry/moving_field.hpp"
#include "geometry/rigid_fit.hpp"
#include "geometry/structured_field.hpp"
#include "geometry/unstructured_field.hpp"
#include "io/cgns_reader.hpp"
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

// A fitted rigid motion's tolerance: of the grid's extent.
constexpr double kRigidTolerance = 1e-9;

// The grid's nodes in W at each snapshot (placed), the first being the
// field's own frame: the rigid motion through the snapshots' times, or null
// when the grid does not move. A change that is not rigid is an error naming
// `files[k]`, the file that placed snapshot k's nodes.
std::shared_ptr<const Motion> FittedMotion(const std::vector<std::vector<Vec3d>>& nodes_W,
                                           const std::vector<double>& times, const std::vector<std::string>& files) {
  auto same = [](const Vec3d& a, const Vec3d& b) { return a.x == b.x && a.y == b.y && a.z == b.z; };
  bool moves = false;
  for (std::size_t k = 1; k < nodes_W.size(); ++k)
    moves = moves || !std::equal(nodes_W[k].begin(), nodes_W[k].end(), nodes_W[0].begin(), nodes_W[0].end(), same);
  if (!moves) return nullptr;
  std::vector<Vec3d> p;
  std::vector<Quatd> q;
  for (std::size_t k = 0; k < nodes_W.size(); ++k) {
    RigidFit fit;
    try {
      fit = FitRigid(nodes_W[0], nodes_W[k]);
    } catch (const std::invalid_argument& e) {
      throw InputError({files[k], 0}, std::string("the grid moves between snapshots: ") + e.what());
    }
    if (!(fit.residual_m <= kRigidTolerance * std::max(fit.extent_m, 1.0))) {
      std::ostringstream m;
      m.precision(3);
      m << "the grid moves between snapshots, and not rigidly: a rigid motion fits its nodes to " << fit.residual_m
        << " m (at most " << kRigidTolerance << " of its extent " << fit.extent_m
        << " m); dtraj moves a grid only as a rigid body";
      throw InputError({files[k], 0}, m.str());
    }
    p.push_back(fit.c), q.push_back(fit.q);
  }
  try {
    return std::make_shared<const Motion>(Motion::Table("field grid", times, p, q));
  } catch (const std::invalid_argument& e) {
    throw InputError({files.back(), 0}, e.what());
  }
}

// The field as loaded (in its frame), moved by the case's motion or the fitted one.
void Move(const FieldSpec& spec, const std::vector<Motion>& motions, std::shared_ptr<const Motion> fitted,
          LoadedField* out) {
  if (spec.motion >= 0 && fitted)
    throw InputError(spec.where, "field.motion: the grid moves between snapshots by itself; give no motion");
  if (spec.motion >= 0) {
    if (static_cast<std::size_t>(spec.motion) >= motions.size())
      throw InputError(spec.where, "field.motion: motion " + std::to_string(spec.motion) + " of " +
                                       std::to_string(motions.size()));
    fitted = std::make_shared<const Motion>(motions[static_cast<std::size_t>(spec.motion)]);
  }
  if (!fitted) return;
  out->motion = fitted;
  out->field = std::make_shared<MovingField>(out->field, fitted, spec.velocity_frame);
  out->summary += "; moving with motion '" + fitted->name() + "'";
}

LoadedField LoadPlot3d(const FieldSpec& spec, const std::vector<Motion>& motions) {
  LoadedField out;
  std::string grid_path = spec.grid;
  std::vector<std::string> q_paths = spec.solutions;
  std::vector<double> meta_times;
  std::vector<std::string> grid_paths;  // a series' grid per snapshot (a grid that moves)
  Plot3dHints hints = spec.hints;
  ReferenceState ref = spec.reference;
  if (!spec.meta.empty()) {
    const Plot3dMeta meta = ReadPlot3dMeta(spec.meta);
    if (meta.files.empty()) throw InputError({spec.meta, 0}, "the meta file lists no files");
    grid_path = meta.files.front().xyz;
    for (const Plot3dSeriesEntry& e : meta.files) {
      grid_paths.push_back(e.xyz);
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

  // [field] motion_blocks: those blocks move as a layer of their own over the others
  const std::size_t nblocks = grid.blocks.size();
  std::vector<bool> moves(nblocks, false);
  for (int b : spec.motion_blocks) {
    if (b < 0 || static_cast<std::size_t>(b) >= nblocks)
      throw InputError(spec.where, "field.motion_blocks: block " + std::to_string(b + 1) + " of " +
                                       std::to_string(nblocks) + " in " + grid_path);
    moves[static_cast<std::size_t>(b)] = true;
  }
  if (!spec.motion_blocks.empty() && spec.motion < 0)
    throw InputError(spec.where, "field.motion_blocks: give field.motion too");
  // (every block listed: the whole grid moves)
  const bool split = std::find(moves.begin(), moves.end(), false) != moves.end() && !spec.motion_blocks.empty();
  // layer k of a split grid: 0 the fixed blocks, 1 the moving ones (no split: all in 0)
  auto layer_of = [&](std::size_t b) { return split && moves[b] ? 1 : 0; };
  std::size_t total_nodes[2] = {0, 0};
  for (std::size_t b = 0; b < nblocks; ++b) total_nodes[layer_of(b)] += grid.blocks[b].num_nodes();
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
  GasSnapshots snaps[2];
  for (std::size_t s = 0; s < solutions.size(); ++s) {
    std::size_t offset[2] = {0, 0};
    for (std::size_t b = 0; b < grid.blocks.size(); ++b) {
      // (ConvertQ adds the outer faces' free-stream findings to the warnings, unless the user gave a box)
      const NodalGas g = ConvertQ(solutions[s], static_cast<int>(b), ref, &out.warnings);
      const int k = layer_of(b);
      try {
        snaps[k].Add(times[s], g, offset[k], total_nodes[k]);
      } catch (const std::invalid_argument& e) {
        throw InputError(spec.where, e.what());
      }
      offset[k] += grid.blocks[b].num_nodes();
    }
    // the user's box is in grid units: checked before Place moves the grid into W
    if (ref.freestream_box) {
      const std::vector<std::string> found = CheckFreeStreamBox(grid, solutions[s], ref);
      out.warnings.insert(out.warnings.end(), found.begin(), found.end());
    }
  }
  for (StructuredBlock& b : grid.blocks)
    for (Vec3d& p : b.p_W) Place(spec, &p);
  // a series whose grid file changes: every snapshot's nodes, placed, for the rigid fit
  std::shared_ptr<const Motion> fitted;
  if (std::any_of(grid_paths.begin(), grid_paths.end(), [&](const std::string& g) { return g != grid_path; })) {
    std::vector<std::vector<Vec3d>> nodes(grid_paths.size());
    for (std::size_t k = 0; k < grid_paths.size(); ++k) {
      if (grid_paths[k] == grid_path) {
        for (const StructuredBlock& b : grid.blocks) nodes[k].insert(nodes[k].end(), b.p_W.begin(), b.p_W.end());
        continue;
      }
      const Plot3dGrid g = ReadPlot3dGrid(grid_paths[k], hints);
      bool same = g.blocks.size() == grid.blocks.size();
      for (std::size_t b = 0; same && b < g.blocks.size(); ++b)
        same = g.blocks[b].ni == grid.blocks[b].ni && g.blocks[b].nj == grid.blocks[b].nj && g.blocks[b].nk == grid.blocks[b].nk;
      if (!same) throw InputError({grid_paths[k], 0}, "the series' grids differ in their blocks or dimensions from " + grid_path);
      for (const StructuredBlock& b : g.blocks)
        for (Vec3d p : b.p_W) Place(spec, &p), nodes[k].push_back(p);
    }
    fitted = FittedMotion(nodes, times, grid_paths);
  }
  std::vector<StructuredBlock> layer_blocks[2];
  for (std::size_t b = 0; b < nblocks; ++b) layer_blocks[layer_of(b)].push_back(std::move(grid.blocks[b]));
  std::shared_ptr<StructuredField> f[2];
  try {
    for (int k = 0; k < (split ? 2 : 1); ++k)
      f[k] = std::make_shared<StructuredField>(std::move(layer_blocks[k]), std::move(snaps[k]));
  } catch (const std::invalid_argument& e) {
    throw InputError({grid_path, 0}, e.what());
  }
  std::ostringstream s;
  s << "Plot3D " << grid_path << ": " << nblocks << " block(s), " << f[0]->num_cells() + (split ? f[1]->num_cells() : 0)
    << " cells, " << solutions.size() << " snapshot(s); " << Bounds(f[0]->bounds());
  out.summary = s.str();
  out.field = f[split ? 1 : 0];
  Move(spec, motions, fitted, &out);
  if (split) {
    // the moving blocks first: where they cover a point, they serve it
    out.field = std::make_shared<LayeredField>(std::vector<std::shared_ptr<const FlowField>>{out.field, f[0]});
    out.summary += " (blocks moving: " + std::to_string(spec.motion_blocks.size()) + ", over the fixed ones)";
  }
  return out;
}

LoadedField LoadLoci(const FieldSpec& spec, const std::vector<Motion>& motions) {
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
  // a grid that moves rigidly between snapshots moves the field (the first
  // snapshot's nodes are its frame).
  const std::vector<Vec3d> vog_nodes = grid.mesh.p_W;
  if (!sols.front().p_W.empty()) grid.mesh.p_W = sols.front().p_W;
  std::vector<std::vector<Vec3d>> nodes;
  std::vector<std::string> node_files;
  for (const LociSolution& sol : sols) {
    nodes.push_back(sol.p_W.empty() ? vog_nodes : sol.p_W);
    if (nodes.back().size() != grid.mesh.p_W.size())
      throw InputError({sol.grid_pos_file, 0}, "grid_pos holds " + std::to_string(nodes.back().size()) +
                                                   " nodes, the grid " + std::to_string(grid.mesh.p_W.size()));
    for (Vec3d& p : nodes.back()) Place(spec, &p);
    node_files.push_back(sol.p_W.empty() ? spec.grid : sol.grid_pos_file);
  }
  const std::shared_ptr<const Motion> fitted = FittedMotion(nodes, times, node_files);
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
  Move(spec, motions, fitted, &out);
  return out;
}

// Appends mesh `m` to `into` as a part of its own: node and cell ids shifted
// past those already there, boundary tags kept.
void AppendMesh(const PolyMesh& m, PolyMesh* into) {
  const auto nodes = static_cast<std::int32_t>(into->p_W.size());
  const std::int32_t cells = into->num_cells;
  const std::int64_t base = into->face_nodes.size();
  if (into->face_offsets.empty()) into->face_offsets.push_back(0);
  into->p_W.insert(into->p_W.end(), m.p_W.begin(), m.p_W.end());
  for (std::int32_t n : m.face_nodes) into->face_nodes.push_back(n + nodes);
  for (std::size_t f = 0; f + 1 < m.face_offsets.size(); ++f) into->face_offsets.push_back(base + m.face_offsets[f + 1]);
  for (std::int32_t c : m.face_cl) into->face_cl.push_back(c + cells);
  for (std::int32_t c : m.face_cr) into->face_cr.push_back(c >= 0 ? c + cells : c);
  into->num_cells += m.num_cells;
}

LoadedField LoadCgns(const FieldSpec& spec, const std::vector<Motion>& motions) {
  LoadedField out;
  CgnsOptions options;
  options.reference = spec.reference;
  options.reference_given = spec.reference_given;
  CgnsField cg = ReadCgns(spec.grid, options);
  out.warnings.insert(out.warnings.end(), cg.warnings.begin(), cg.warnings.end());
  if (cg.zones.empty()) throw InputError({spec.grid, 0}, "base '" + cg.base + "' has no zones");
  const std::size_t count = cg.zones.front().gas.size();
  for (const CgnsZone& z : cg.zones)
    if (z.gas.size() != count || count == 0)
      throw InputError({spec.grid, 0}, "zone '" + z.name + "' has " + std::to_string(z.gas.size()) +
                                           " flow solution(s), zone '" + cg.zones.front().name + "' " +
                                           std::to_string(count) + "; every zone needs one per snapshot");
  const std::vector<double> times = SnapshotTimes(spec, count, cg.times_s, "CGNS flow solutions");
  // kind 0: the structured zones (as blocks), 1: the unstructured ones (as one mesh)
  std::size_t total_nodes[2] = {0, 0}, zones[2] = {0, 0};
  for (const CgnsZone& z : cg.zones) {
    const int k = z.kind == CgnsZoneKind::kStructured ? 0 : 1;
    total_nodes[k] += k == 0 ? z.block.num_nodes() : z.mesh.num_nodes();
    ++zones[k];
  }
  // A zone whose coordinates change between snapshots: its first snapshot's
  // nodes are the field's frame; every snapshot's nodes, placed, go to the rigid fit.
  bool moving = false;
  for (CgnsZone& z : cg.zones) {
    if (z.p_snapshots.empty()) continue;
    if (z.p_snapshots.size() != count)
      throw InputError({spec.grid, 0}, "zone '" + z.name + "' has " + std::to_string(z.p_snapshots.size()) +
                                           " grid coordinate sets for " + std::to_string(count) + " snapshots");
    (z.kind == CgnsZoneKind::kStructured ? z.block.p_W : z.mesh.p_W) = z.p_snapshots.front();
    moving = true;
  }
  std::shared_ptr<const Motion> fitted;
  if (moving) {
    std::vector<std::vector<Vec3d>> nodes(count);
    for (std::size_t s = 0; s < count; ++s)
      for (const CgnsZone& z : cg.zones) {
        const std::vector<Vec3d>& p = !z.p_snapshots.empty()                  ? z.p_snapshots[s]
                                      : z.kind == CgnsZoneKind::kStructured ? z.block.p_W
                                                                            : z.mesh.p_W;
        for (Vec3d q : p) Place(spec, &q), nodes[s].push_back(q);
      }
    fitted = FittedMotion(nodes, times, std::vector<std::string>(count, spec.grid));
  }
  GasSnapshots snaps[2];
  for (std::size_t s = 0; s < count; ++s) {
    std::size_t offset[2] = {0, 0};
    for (const CgnsZone& z : cg.zones) {
      const int k = z.kind == CgnsZoneKind::kStructured ? 0 : 1;
      try {
        snaps[k].Add(times[s], z.gas[s], offset[k], total_nodes[k]);
      } catch (const std::invalid_argument& e) {
        throw InputError({spec.grid, 0}, "zone '" + z.name + "': " + e.what());
      }
      offset[k] += z.gas[s].size();
    }
  }
  std::vector<StructuredBlock> blocks;
  PolyMesh mesh;
  std::vector<std::uint8_t> node_iblank;
  bool blanked = false;
  for (CgnsZone& z : cg.zones) blanked = blanked || !z.node_iblank.empty();
  for (CgnsZone& z : cg.zones) {
    if (z.kind == CgnsZoneKind::kStructured) {
      for (Vec3d& p : z.block.p_W) Place(spec, &p);
      blocks.push_back(std::move(z.block));
      continue;
    }
    for (Vec3d& p : z.mesh.p_W) Place(spec, &p);
    if (blanked) {
      if (z.node_iblank.empty()) node_iblank.resize(node_iblank.size() + z.mesh.num_nodes(), 0);
      else node_iblank.insert(node_iblank.end(), z.node_iblank.begin(), z.node_iblank.end());
    }
    AppendMesh(z.mesh, &mesh);
  }
  std::vector<std::shared_ptr<const FlowField>> layers;
  std::ostringstream s;
  s << "CGNS " << spec.grid << ": ";
  Box3 bounds;
  try {
    if (zones[0] > 0) {
      auto f = std::make_shared<StructuredField>(std::move(blocks), std::move(snaps[0]));
      s << zones[0] << " structured zone(s), " << f->num_cells() << " cells";
      bounds.Grow(f->bounds());
      layers.push_back(std::move(f));
    }
    if (zones[1] > 0) {
      auto f = std::make_shared<UnstructuredField>(std::move(mesh), std::move(snaps[1]), node_iblank);
      s << (zones[0] > 0 ? ", " : "") << zones[1] << " unstructured zone(s), " << f->mesh().num_cells << " cells";
      if (f->num_blanked_cells() > 0) s << " (" << f->num_blanked_cells() << " blanked)";
      bounds.Grow(f->bounds());
      layers.push_back(std::move(f));
    }
  } catch (const std::invalid_argument& e) {
    throw InputError({spec.grid, 0}, e.what());
  }
  s << ", " << count << " snapshot(s); " << Bounds(bounds);
  out.summary = s.str();
  out.field = layers.size() == 1 ? layers.front() : std::make_shared<LayeredField>(std::move(layers));
  Move(spec, motions, fitted, &out);
  return out;
}

}  // namespace

LoadedField LoadField(const FieldSpec& spec, const std::vector<Motion>& motions) {
  switch (spec.format) {
    case FieldFormat::kPlot3d: return LoadPlot3d(spec, motions);
    case FieldFormat::kLoci: return LoadLoci(spec, motions);
    case FieldFormat::kCgns: return LoadCgns(spec, motions);
  }
  throw std::invalid_argument("LoadField: unknown field format");
}

}  // namespace dtraj
