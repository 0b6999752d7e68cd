// Loci / Loci-CHEM output/ directory reader (docs/field_formats.md §2.2, §2.2).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "io/hdf5_util.hpp"
#include "io/loci_reader.hpp"

namespace dtraj {
namespace {

namespace fs = std::filesystem;

std::string OutputFile(const std::string& dir, const std::string& stem, const std::string& iteration,
                       const std::string& case_name) {
  return (fs::path(dir) / (stem + "." + iteration + "_" + case_name)).string();
}

bool NonEmptyFile(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec) && fs::file_size(path, ec) > 0;
}

// The group holding variable `var`: /<var>, else the only group of the file (extract's fallback).
std::string StoreGroup(const h5::File& f, const std::string& var) {
  if (f.IsGroup("/" + var)) return "/" + var;
  std::vector<std::string> groups;
  for (const std::string& c : f.Children("/")) {
    if (f.IsGroup("/" + c)) groups.push_back(c);
  }
  if (groups.size() == 1) return "/" + groups[0];
  std::string list;
  for (const std::string& gname : groups) list += (list.empty() ? "" : ", ") + gname;
  f.Fail("no group /" + var + " (expected the store of '" + var + "'; the file has " +
         std::to_string(groups.size()) + " groups" + (list.empty() ? "" : ": " + list) + ")");
}

// Σ(last - first + 1) over the Interval Set of `group`, or -1 when it has none.
std::int64_t IntervalCount(const h5::File& f, const std::string& group) {
  const std::string set = group + "/Interval Set";
  if (!f.Exists(set)) return -1;
  const std::vector<std::int64_t> iv = f.ReadInts(set);
  if (iv.size() % 2 != 0) f.Fail(set + " has " + std::to_string(iv.size()) + " values, expected (first,last) pairs");
  std::int64_t n = 0;
  for (std::size_t k = 0; k < iv.size(); k += 2) {
    if (iv[k + 1] < iv[k]) {
      f.Fail(set + " pair " + std::to_string(k / 2) + " = (" + std::to_string(iv[k]) + ", " + std::to_string(iv[k + 1]) +
             ") is reversed");
    }
    n += iv[k + 1] - iv[k] + 1;
  }
  return n;
}

void CheckCount(const h5::File& f, const std::string& group, std::size_t n_data, std::size_t num_nodes) {
  const std::int64_t n_set = IntervalCount(f, group);
  if (n_set >= 0 && static_cast<std::size_t>(n_set) != n_data) {
    f.Fail(group + "/data has " + std::to_string(n_data) + " values but its Interval Set counts " +
           std::to_string(n_set) + " entities");
  }
  if (n_data != num_nodes) {
    f.Fail(group + "/data has " + std::to_string(n_data) + " values, expected one per grid node (" +
           std::to_string(num_nodes) + ")");
  }
}

// Non-finite nodal values are an error naming the file, the store, the count
// and the first node: a NaN would otherwise pass the reader and end every lane
// that meets it (`names[k]` names component k of a value in the message).
void CheckFinite(const h5::File& f, const std::string& group, std::size_t num_values, std::size_t components,
                 const std::function<double(std::size_t node, std::size_t k)>& value, const char* const* names) {
  std::int64_t nan = 0, inf = 0;
  std::size_t first = 0;
  std::string first_what;
  for (std::size_t i = 0; i < num_values; ++i) {
    for (std::size_t k = 0; k < components; ++k) {
      const double x = value(i, k);
      if (std::isfinite(x)) continue;
      if (nan + inf == 0) {
        first = i;
        first_what = std::string(names[k]) + (std::isnan(x) ? " NaN" : " infinite");
      }
      ++(std::isnan(x) ? nan : inf);
    }
  }
  if (nan + inf == 0) return;
  std::string counts;
  if (nan > 0) counts += std::to_string(nan) + " NaN";
  if (inf > 0) counts += (counts.empty() ? "" : ", ") + std::to_string(inf) + " infinite";
  f.Fail(group + "/data: " + std::to_string(nan + inf) + " non-finite values (" + counts + "), the first at node " +
         std::to_string(first) + " (" + first_what + "): expected finite solution values");
}

// The nodal values of the store of `var` in `path`, read by read(file, data
// dataset) and checked to count one per node and to be finite.
template <class Read>
auto ReadStore(const std::string& path, const std::string& var, std::size_t num_nodes, Read&& read) {
  const h5::File f(path);
  const std::string group = StoreGroup(f, var);
  auto v = read(f, group + "/data");
  CheckCount(f, group, v.size(), num_nodes);
  using Value = typename decltype(v)::value_type;
  if constexpr (std::is_same_v<Value, double>) {
    static const char* const kScalar[] = {"value"};
    CheckFinite(f, group, v.size(), 1, [&](std::size_t i, std::size_t) { return v[i]; }, kScalar);
  } else if constexpr (std::is_same_v<Value, Vec3d>) {
    static const char* const kXyz[] = {"x", "y", "z"};
    CheckFinite(f, group, v.size(), 3, [&](std::size_t i, std::size_t k) { return k == 0 ? v[i].x : k == 1 ? v[i].y : v[i].z; },
                kXyz);
  }
  return v;
}

std::vector<double> ReadScalarStore(const std::string& path, const std::string& var, std::size_t num_nodes) {
  return ReadStore(path, var, num_nodes, [](const h5::File& f, const std::string& data) {
    const H5T_class_t cls = f.TypeClass(data);
    if (cls != H5T_FLOAT && cls != H5T_INTEGER) f.Fail(data + " is not a real array (expected float32 or float64)");
    return f.ReadReals(data);
  });
}

std::vector<Vec3d> ReadVectorStore(const std::string& path, const std::string& var, std::size_t num_nodes) {
  return ReadStore(path, var, num_nodes, [](const h5::File& f, const std::string& data) { return f.ReadXyz(data); });
}

// A uchar store (grid_iblank): ReadBytes refuses any other type.
std::vector<std::uint8_t> ReadByteStore(const std::string& path, const std::string& var, std::size_t num_nodes) {
  return ReadStore(path, var, num_nodes, [](const h5::File& f, const std::string& data) { return f.ReadBytes(data); });
}

void RequireFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(FileLoc{path, 0}, "missing (expected " + what + ")");
}

// "ncycle stime" of a timestep_txt file; nullopt when the file is absent.
std::optional<double> ReadTimestep(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  std::ifstream in(path);
  std::string a, b;
  in >> a >> b;
  char* end = nullptr;
  const double t = std::strtod(b.c_str(), &end);
  if (a.empty() || b.empty() || end == b.c_str() || *end != '\0' || !std::isfinite(t)) {
    throw InputError(FileLoc{path, 1}, "expected 'ncycle stime' (two numbers), found '" + a + " " + b + "'");
  }
  return t;
}

bool IsInteger(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

}  // namespace

std::vector<std::string> ListLociIterations(const std::string& output_dir, const std::string& case_name) {
  std::error_code ec;
  if (!fs::is_directory(output_dir, ec)) {
    throw InputError(FileLoc{output_dir, 0}, "not a directory (expected a Loci output/ directory)");
  }
  const std::string prefix = "r_sca.", suffix = "_" + case_name;
  std::vector<std::string> its;
  for (const fs::directory_entry& e : fs::directory_iterator(output_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() <= prefix.size() + suffix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
    const std::string it = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    // extract: the part after the last '.' is <it>_<case>; Loci's <it> (a cycle
    // number, or a time such as 10ms) has no '_', which keeps case "a" apart from "run_a"
    if (it.find('.') != std::string::npos || it.find('_') != std::string::npos) continue;
    its.push_back(it);
  }
  // by time when every iteration has a timestep file, else numerically when all are integers, else by name
  std::vector<std::optional<double>> times;
  bool all_timed = !its.empty();
  for (const std::string& it : its) {
    times.push_back(ReadTimestep(OutputFile(output_dir, "timestep_txt", it, case_name)));
    all_timed = all_timed && times.back().has_value();
  }
  std::vector<std::size_t> order(its.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const bool all_int = std::all_of(its.begin(), its.end(), IsInteger);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (all_timed && *times[a] != *times[b]) return *times[a] < *times[b];
    if (all_int && its[a].size() != its[b].size()) {
      // numeric order without overflow: compare without leading zeros
      const auto strip = [](const std::string& s) { return s.substr(std::min(s.find_first_not_of('0'), s.size() - 1)); };
      const std::string x = strip(its[a]), y = strip(its[b]);
      if (x.size() != y.size()) return x.size() < y.size();
      if (x != y) return x < y;
    }
    return its[a] < its[b];
  });
  std::vector<std::string> out;
  for (std::size_t i : order) out.push_back(its[i]);
  return out;
}

LociSolution ReadLociSolution(const std::string& output_dir, const std::string& case_name,
                              const std::string& iteration, std::size_t num_nodes,
                              std::optional<double> pambient_Pa) {
  LociSolution s;
  s.iteration = iteration;
  auto file = [&](const std::string& stem) { return OutputFile(output_dir, stem, iteration, case_name); };

  // nodal scalars and the velocity vector
  const std::string what = " of iteration " + iteration + " (" + std::to_string(num_nodes) + " nodal values)";
  struct Scalar {
    const char* var;
    std::vector<double>* out;
  };
  std::vector<double> pg;
  const Scalar scalars[] = {{"r", &s.gas.rho_kgpm3}, {"t", &s.gas.T_K}, {"pg", &pg}, {"a", &s.gas.a_mps}};
  for (const Scalar& sc : scalars) {
    const std::string path = file(std::string(sc.var) + "_sca");
    RequireFile(path, std::string("the '") + sc.var + "' store" + what);
    *sc.out = ReadScalarStore(path, sc.var, num_nodes);
  }
  {
    const std::string path = file("v_vec");
    RequireFile(path, "the 'v' vector store" + what);
    const std::vector<Vec3d> v = ReadVectorStore(path, "v", num_nodes);
    s.gas.vx_mps.resize(v.size());
    s.gas.vy_mps.resize(v.size());
    s.gas.vz_mps.resize(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      s.gas.vx_mps[i] = v[i].x;
      s.gas.vy_mps[i] = v[i].y;
      s.gas.vz_mps[i] = v[i].z;
    }
  }

  // P = pg + Pambient
  const std::string pamb_path = file("Pambient_par");
  std::error_code ec;
  if (fs::is_regular_file(pamb_path, ec)) {
    const h5::File f(pamb_path);
    const std::string group = StoreGroup(f, "Pambient");
    const std::vector<double> v = f.ReadReals(group + "/data");
    if (v.size() != 1) f.Fail(group + "/data has " + std::to_string(v.size()) + " values, expected 1 (a parameter)");
    if (!std::isfinite(v[0])) f.Fail(group + "/data is not finite");
    s.pambient_Pa = v[0];
  } else if (pambient_Pa) {
    s.pambient_Pa = *pambient_Pa;
  } else {
    throw InputError(FileLoc{pamb_path, 0},
                     "missing (expected the Pambient parameter: the pressures in pg_sca are gauge, P = pg + "
                     "Pambient; give Pambient in the case file if the solver did not write it)");
  }
  s.gas.p_Pa.resize(pg.size());
  for (std::size_t i = 0; i < pg.size(); ++i) s.gas.p_Pa[i] = pg[i] + s.pambient_Pa;

  // time
  if (const std::optional<double> t = ReadTimestep(file("timestep_txt"))) s.time_s = *t;

  // grid positions: grid_pos.<it>_<case>, then grid_pos.<case>, else the .vog (empty)
  for (const std::string& path :
       {file("grid_pos"), (fs::path(output_dir) / ("grid_pos." + case_name)).string()}) {
    if (!NonEmptyFile(path)) continue;
    s.p_W = ReadVectorStore(path, "pos", num_nodes);
    s.grid_pos_file = path;
    break;
  }

  // overset blanking: grid_iblank.<it>_<case>; any entry of that name must read
  // (a blanked cell must never be served), absent: nothing blanked
  const std::string iblank_path = file("grid_iblank");
  if (fs::exists(iblank_path, ec)) {
    s.iblank = ReadByteStore(iblank_path, "iblank", num_nodes);
    s.iblank_file = iblank_path;
  }

  // other nodal variables present
  const std::string tail = "." + iteration + "_" + case_name;
  for (const fs::directory_entry& e : fs::directory_iterator(output_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() <= tail.size() || name.compare(name.size() - tail.size(), tail.size(), tail) != 0) continue;
    const std::string head = name.substr(0, name.size() - tail.size());
    const std::size_t us = head.rfind('_');
    if (us == std::string::npos || head.find('.') != std::string::npos) continue;
    const std::string var = head.substr(0, us), type = head.substr(us + 1);
    if (type != "sca" && type != "vec") continue;
    if ((type == "sca" && (var == "r" || var == "t" || var == "pg" || var == "a")) || (type == "vec" && var == "v")) {
      continue;
    }
    s.extra_variables.push_back(head);
  }
  std::sort(s.extra_variables.begin(), s.extra_variables.end());
  return s;
}

}  // namespace dtraj
