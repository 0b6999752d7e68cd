// `dtraj field info`: what a CFD file holds, as dtraj reads it (detected
// layout, blocks or cells, bounds, variable ranges), before a case uses it:
// Plot3D, Loci or CGNS, told apart by the file.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "app/commands.hpp"
#include "io/cgns_reader.hpp"
#include "io/input_error.hpp"
#include "io/loci_reader.hpp"
#include "io/plot3d_reader.hpp"

namespace dtraj::cli {

namespace fs = std::filesystem;

namespace {

bool StartsWith(const std::string& path, const std::string& magic) {
  std::ifstream in(path, std::ios::binary);
  std::string head(magic.size(), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  return in.gcount() == static_cast<std::streamsize>(magic.size()) && head == magic;
}

bool IsVog(const std::string& path) {
  return fs::path(path).extension() == ".vog" || StartsWith(path, "\x89HDF\r\n\x1a\n");
}

int LociInfo(const FieldInfoOptions& opt) {
  const VogGrid grid = ReadVog(opt.files[0]);
  std::vector<LociSolution> sols;
  for (std::size_t k = 1; k < opt.files.size(); ++k) {
    const std::string& dir = opt.files[k];
    if (!fs::is_directory(dir)) throw InputError({dir, 0}, "expected a Loci output/ directory after the .vog");
    const std::string name = opt.case_name.empty() ? fs::path(opt.files[0]).stem().string() : opt.case_name;
    const std::vector<std::string> its = ListLociIterations(dir, name);
    if (its.empty()) throw InputError({dir, 0}, "no solutions of case \"" + name + "\" (no r_sca.*_" + name + " files)");
    for (const std::string& it : its)
      sols.push_back(ReadLociSolution(dir, name, it, grid.mesh.num_nodes(), opt.pambient_Pa));
  }
  std::cout << DescribeVog(grid, sols);  // its text includes the warnings
  return 0;
}

// A CGNS file: by its extension, else when the library opens it (before the
// HDF5 signature test: a CGNS file in HDF5 storage has one too). A .vog is
// never asked.
bool IsCgns(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".cgns") return true;
  return ext != ".vog" && IsCgnsFile(path);
}

int CgnsInfo(const FieldInfoOptions& opt) {
  if (opt.files.size() > 1)
    throw InputError({opt.files[1], 0}, "a CGNS file holds its solutions: give it alone");
  const CgnsField field = ReadCgns(opt.files[0]);
  std::cout << DescribeCgns(field);  // its text includes the warnings
  return 0;
}

int Plot3dInfo(const FieldInfoOptions& opt) {
  std::string grid_path = opt.files[0];
  std::vector<std::string> rest(opt.files.begin() + 1, opt.files.end());
  if (StartsWith(grid_path, "{")) {  // a ParaView .p3d meta file
    const Plot3dMeta meta = ReadPlot3dMeta(grid_path);
    if (meta.files.empty()) throw InputError({grid_path, 0}, "the meta file lists no files");
    grid_path = meta.files.front().xyz;
    for (const Plot3dSeriesEntry& e : meta.files) {
      if (!e.q.empty()) rest.push_back(e.q);
      if (!e.function.empty()) rest.push_back(e.function);
    }
  }
  const Plot3dGrid grid = ReadPlot3dGrid(grid_path);
  std::vector<Plot3dSolution> sols;
  std::vector<Plot3dFunction> funcs;
  std::vector<std::string> warnings = grid.warnings;
  for (const std::string& f : rest) {
    // A solution file is a Q file unless it only reads as a function file.
    try {
      sols.push_back(ReadPlot3dSolution(f, grid));
      warnings.insert(warnings.end(), sols.back().warnings.begin(), sols.back().warnings.end());
    } catch (const InputError& q_error) {
      try {
        funcs.push_back(ReadPlot3dFunction(f, grid));
        warnings.insert(warnings.end(), funcs.back().warnings.begin(), funcs.back().warnings.end());
      } catch (const InputError&) {
        throw q_error;
      }
    }
  }
  std::cout << DescribePlot3d(grid, sols, funcs);
  for (const std::string& w : warnings) std::cerr << "dtraj: warning: " << w << "\n";
  return 0;
}

}  // namespace

int FieldInfo(const FieldInfoOptions& opt) {
  if (opt.files.empty()) throw std::invalid_argument("field info: give at least one file");
  const std::string& first = opt.files[0];
  std::error_code ec;
  if (!fs::is_regular_file(first, ec)) throw InputError({first, 0}, "file not found");
  if (IsCgns(first)) return CgnsInfo(opt);
  return IsVog(first) ? LociInfo(opt) : Plot3dInfo(opt);
}

}  // namespace dtraj::cli
