// The extension module dtraj._dtraj: pybind11 bindings of the case reader,
// InMemoryRun (run/in_memory_run.hpp) and the column tables. Type conversion only, so
// that a port to nanobind is mechanical; the Python API and its documentation
// are dtraj/__init__.py's.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <atomic>
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <sstream>

#include "io/aero_db_io.hpp"
#include "io/case_reader.hpp"
#include "io/column_table.hpp"
#include "io/statistics_writers.hpp"
#include "kernel/aero_sphere.hpp"
#include "kernel/build_info.hpp"
#include "run/in_memory_run.hpp"
#include "run/run_folder.hpp"

namespace py = pybind11;

namespace dtraj::python {
namespace {

// An InputError's message without its "FILE:LINE: " prefix.
std::string InputErrorMessage(const InputError& e) {
  std::string prefix = e.loc().file;
  if (e.loc().line > 0) {  // appends only: GCC 12's false -Wrestrict on "..." + string&&
    prefix += ':';
    prefix += std::to_string(e.loc().line);
  }
  prefix += ": ";
  const std::string what = e.what();
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

// dtraj.InputError (a ValueError), made at import; raised with the file,
// the line and the message as attributes.
PyObject* g_input_error = nullptr;

// A table as [(name, values)]: numbers as float64 arrays viewing the table's
// own vectors (no copy: each array keeps the table alive), text as lists of str.
py::list Columns(ColumnTable&& table) {
  const auto owner = std::make_shared<const ColumnTable>(std::move(table));
  py::list out;
  for (const ColumnTable::Column& c : owner->columns()) {
    if (c.is_text) {
      out.append(py::make_tuple(c.name, py::cast(c.text)));
    } else {
      py::capsule keep(new std::shared_ptr<const ColumnTable>(owner),
                       [](void* p) { delete static_cast<std::shared_ptr<const ColumnTable>*>(p); });
      out.append(py::make_tuple(
          c.name, py::array_t<double>(std::vector<py::ssize_t>{static_cast<py::ssize_t>(c.numbers.size())},
                                      c.numbers.data(), keep)));
    }
  }
  return out;
}

// Statistics tables, or None without [statistics].
template <class F>
py::object StatisticsColumns(const InMemoryRun& s, F table) {
  if (!s.Statistics()) return py::none();
  return Columns(table(*s.Statistics()));
}

}  // namespace
}  // namespace dtraj::python

PYBIND11_MODULE(_dtraj, m) {
  using namespace dtraj;
  using namespace dtraj::python;
  m.doc() = "dtraj's engine (the Python API is the dtraj package)";

  g_input_error = PyErr_NewException("dtraj.InputError", PyExc_ValueError, nullptr);
  m.add_object("InputError", py::handle(g_input_error));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object err = py::reinterpret_borrow<py::object>(g_input_error)(e.what());
      err.attr("file") = e.loc().file;
      err.attr("line") = e.loc().line;
      err.attr("message") = InputErrorMessage(e);
      PyErr_SetObject(g_input_error, err.ptr());
    }
  });

  py::class_<Case>(m, "Case")
      .def(py::init<const Case&>())
      .def_readonly("path", &Case::path)
      .def_readwrite("name", &Case::name)
      .def_readonly("warnings", &Case::warnings)
      .def_property_readonly("monte_carlo", [](const Case& c) { return c.monte_carlo.enabled; })
      .def_property(
          "samples", [](const Case& c) { return c.monte_carlo.samples; },
          [](Case& c, std::uint64_t n) { c.monte_carlo.samples = n; })
      .def_property(
          "seed", [](const Case& c) { return c.monte_carlo.seed; },
          [](Case& c, std::uint64_t s) { c.monte_carlo.seed = s; })
      .def_property(
          "statistics", [](const Case& c) { return c.statistics.enabled; },
          [](Case& c, bool on) { c.statistics.enabled = on; })
      .def_property_readonly("size", [](const Case& c) { return CaseSampleSource(c).size(); })
      .def_property_readonly("releases",
                             [](const Case& c) {
                               std::vector<std::string> v;
                               for (const ReleaseSpec& r : c.releases) v.push_back(r.id);
                               return v;
                             })
      .def_property_readonly("debris",
                             [](const Case& c) {
                               std::vector<std::string> v;
                               for (const DebrisSpec& d : c.debris) v.push_back(d.name);
                               return v;
                             })
      .def_property_readonly("surfaces", [](const Case& c) {
        std::vector<std::string> v;
        for (const SurfaceSpec& s : c.surface_specs) v.push_back(s.name);
        return v;
      });

  // the SIMD target the batch paths run on (chosen for the CPU; forcing one
  // changes the speed, never a result)
  m.def("simd_target", &SimdTarget);
  m.def("simd_targets", &SimdTargets);
  m.def("force_simd_target", &ForceSimdTarget, py::arg("name"));

  // what a scenario built in Python holds in memory: aero tables and meshes
  py::class_<AeroDatabase>(m, "AeroTable")
      .def_readonly("ref_area_m2", &AeroDatabase::ref_area_m2)
      .def_readonly("ref_length_m", &AeroDatabase::ref_length_m)
      .def_readonly("provenance", &AeroDatabase::provenance)
      .def("text", [](const AeroDatabase& db) {  // the .aero file's text
        std::ostringstream os;
        WriteAeroDatabase(db, os);
        return os.str();
      })
      .def("describe", &DescribeAeroDatabase);
  m.def("sphere_aero", &MakeSphereDatabase, py::arg("mach"), py::arg("cd"), py::arg("ref_area_m2"),
        py::arg("ref_length_m"), py::arg("alpha_step_deg"), py::arg("beta_step_deg"), py::arg("provenance"));
  m.def("parse_aero", &ParseAeroDatabase, py::arg("text"), py::arg("name"));
  m.def("read_aero", &ReadAeroDatabase, py::arg("path"));
  py::class_<TriangleMesh>(m, "Mesh")
      .def(py::init([](std::string name, const std::vector<std::array<double, 3>>& vertices,
                       const std::vector<std::array<std::int32_t, 3>>& triangles) {
             TriangleMesh mesh{std::move(name), {}, triangles};
             for (const auto& v : vertices) mesh.vertices.push_back({v[0], v[1], v[2]});
             return mesh;
           }),
           py::arg("name"), py::arg("vertices"), py::arg("triangles"))
      .def_readonly("name", &TriangleMesh::name)
      .def_property_readonly("vertices",
                             [](const TriangleMesh& mesh) {
                               std::vector<std::array<double, 3>> v;
                               for (const Vec3d& p : mesh.vertices) v.push_back({p.x, p.y, p.z});
                               return v;
                             })
      .def_readonly("triangles", &TriangleMesh::triangles);
  py::class_<ScenarioInputs>(m, "ScenarioInputs")
      .def(py::init<>())
      .def("add_aero", [](ScenarioInputs& in, const std::string& name, const AeroDatabase& db) { in.aero[name] = db; })
      .def("add_mesh", [](ScenarioInputs& in, const std::string& name, const TriangleMesh& mesh) { in.meshes[name] = mesh; });

  // shards and their merge (run/run_folder.hpp): what a Dask or job-array fan-out calls
  m.def(
      "run_shard",
      [](const Case& c, std::size_t begin, std::size_t end, const std::string& dir, int threads, std::size_t batch) {
        FolderRunOptions fo;
        fo.threads = threads;
        if (batch > 0) fo.batch_samples = batch;
        const ShardReport r = RunShard(c, begin, end, dir, fo);
        py::gil_scoped_acquire gil;
        py::dict d;
        d["begin"] = r.begin;
        d["end"] = r.end;
        d["flown"] = r.flown;
        d["seconds"] = r.seconds;
        d["missing"] = r.missing;
        d["warnings"] = r.warnings;
        return d;
      },
      py::arg("case"), py::arg("begin"), py::arg("end"), py::arg("dir"), py::arg("threads"), py::arg("batch"),
      py::call_guard<py::gil_scoped_release>());
  m.def(
      "merge",
      [](const Case& c, const std::vector<std::string>& shards, const std::string& out, int threads, bool history) {
        FolderRunOptions fo;
        fo.threads = threads;
        fo.history = history;
        const FolderRunReport r = MergeIntoFolder(c, shards, out, fo);
        py::gil_scoped_acquire gil;
        py::dict d;
        d["samples"] = r.samples;
        d["finished"] = r.finished;
        d["contacts"] = r.contacts;
        d["histories"] = r.histories;
        d["summary_csv"] = r.summary_csv;
        d["events_csv"] = r.events_csv;
        d["statistics_dir"] = r.statistics_dir;
        return d;
      },
      py::arg("case"), py::arg("shards"), py::arg("out"), py::arg("threads"), py::arg("history"),
      py::call_guard<py::gil_scoped_release>());

  m.def("read_case", &ReadCase, py::arg("path"), py::call_guard<py::gil_scoped_release>());
  m.def(
      "parse_case",
      [](const std::string& text, const std::string& path, const ScenarioInputs* inputs) {
        return ParseCase(text, path, inputs);
      },
      py::arg("text"), py::arg("path"), py::arg("inputs") = nullptr, py::call_guard<py::gil_scoped_release>());

  py::class_<InMemoryRun>(m, "InMemoryRun")
      .def_property_readonly("begin", [](const InMemoryRun& s) { return s.report().begin; })
      .def_property_readonly("end", [](const InMemoryRun& s) { return s.report().end; })
      .def_property_readonly("finished", [](const InMemoryRun& s) { return s.report().finished; })
      .def_property_readonly("cancelled", [](const InMemoryRun& s) { return s.report().cancelled; })
      .def_property_readonly("seconds", [](const InMemoryRun& s) { return s.report().seconds; })
      .def_property_readonly("samples", &InMemoryRun::samples)
      .def_property_readonly("interrupted", &InMemoryRun::interrupted)
      .def("summary", [](const InMemoryRun& s) { return Columns(s.Summary()); })
      .def("events", [](const InMemoryRun& s) { return Columns(s.Events()); })
      .def("probabilities", [](const InMemoryRun& s) { return StatisticsColumns(s, ProbabilityTable); })
      .def("envelopes", [](const InMemoryRun& s) { return StatisticsColumns(s, EnvelopeTable); })
      .def("impact_planes", [](const InMemoryRun& s) { return StatisticsColumns(s, ImpactPlaneTable); })
      .def("zones", [](const InMemoryRun& s) { return StatisticsColumns(s, ZoneTable); })
      .def("energies", [](const InMemoryRun& s) { return StatisticsColumns(s, EnergyTable); })
      .def("targets",
           [](const InMemoryRun& s) -> py::object {
             if (!s.Precision()) return py::none();
             return Columns(TargetTable(*s.Precision(), s.Statistics() ? s.Statistics()->run_id : std::string()));
           })
      .def_property_readonly("stopped_by",
                             [](const InMemoryRun& s) -> py::object {
                               if (!s.Precision()) return py::none();
                               return py::str(s.Precision()->stopped_by);
                             })
      .def("shadow",
           [](const InMemoryRun& s) -> py::object {
             if (!s.Statistics() || !s.Statistics()->shadow.enabled) return py::none();
             return Columns(ShadowTable(*s.Statistics()));
           })
      .def("shadow_samples",
           [](const InMemoryRun& s) -> py::object {
             if (!s.Statistics() || !s.Statistics()->shadow.enabled) return py::none();
             return Columns(ShadowSampleTable(*s.Statistics()));
           })
      .def("drivers", [](const InMemoryRun& s) { return StatisticsColumns(s, DriverTable); })
      .def("impacts",
           [](const InMemoryRun& s) -> py::object {
             if (!s.Statistics()) return py::none();
             py::list out;
             for (const ImpactDensity& d : s.Statistics()->densities) {
               out.append(py::make_tuple(d.surface, Columns(ImpactBinTable(d, s.Statistics()->run_id))));
             }
             return out;
           })
      .def("replay", [](const InMemoryRun& s, std::size_t k) {
        ColumnTable t;
        {
          const py::gil_scoped_release nogil;
          t = s.Replay(k);
        }
        return Columns(std::move(t));
      });

  // Flies the run with the GIL released. `poll(done, total, elapsed_s, targets)` is
  // called on this thread at each progress report (RunScenario's throttle)
  // after a check for signals (Ctrl-C); it returns True to stop. An
  // exception from either stops the run and is returned beside the session
  // (whose finished samples are kept), not raised.
  m.def(
      "run",
      [](const Case& c, int threads, std::size_t begin, std::size_t end, std::size_t batch_samples,
         const py::object& poll) {
        RunScenarioOptions request;
        request.threads = threads;
        request.begin = begin;
        request.end = end;
        request.batch_samples = batch_samples;
        std::atomic<bool> cancel{false};
        py::object error = py::none();
        auto progress = [&](const RunProgress& p) {
          const py::gil_scoped_acquire gil;
          if (cancel.load()) return;
          try {
            if (PyErr_CheckSignals() != 0) throw py::error_already_set();
            py::object targets = py::none();  // a precision-driven run's, as of its last look
            if (p.targets) {
              py::list list;
              for (const TargetStatus& t : *p.targets)
                list.append(py::dict(py::arg("event") = t.target.event, py::arg("name") = t.target.name,
                                     py::arg("count") = t.k, py::arg("samples") = t.n, py::arg("p") = t.interval.p,
                                     py::arg("lo") = t.interval.lo, py::arg("hi") = t.interval.hi,
                                     py::arg("met") = t.met));
              targets = list;
            }
            if (!poll.is_none() && poll(p.done, p.total, p.elapsed_s, targets).cast<bool>()) cancel.store(true);
          } catch (py::error_already_set& e) {
            error = e.value();
            cancel.store(true);
          }
        };
        Case copy = c;  // while the GIL keeps other Python threads off `c`
        std::unique_ptr<InMemoryRun> session;
        {
          const py::gil_scoped_release nogil;
          request.progress = progress;
          request.cancel = &cancel;
          session = std::make_unique<InMemoryRun>(std::move(copy), std::move(request));
        }
        return py::make_tuple(std::move(session), error);
      },
      py::arg("case"), py::arg("threads"), py::arg("begin"), py::arg("end"), py::arg("batch_samples"),
      py::arg("poll"));
}
