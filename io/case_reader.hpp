// The case file: one TOML file that describes a run (debris classes, the
// environment, integrator settings, end conditions, the releases, Monte Carlo
// dispersions and the outputs). The schema is specified in
// docs/case_format.md, with commented examples in examples/default/case.toml
// and examples/monte_carlo/case.toml; keep them in step. The reader
// translates the file into a Scenario (model/scenario.hpp), loading the files
// it names, and builds the model (Case, model/model.hpp) with BuildModel.
#pragma once

#include <map>
#include <string>
#include <string_view>

#include "io/facility_loader.hpp"
#include "io/field_loader.hpp"
#include "io/input_error.hpp"
#include "model/model.hpp"
#include "model/sample_source.hpp"
#include "model/scenario.hpp"

namespace dtraj {

// Aero tables and surface meshes a program already holds in memory, by
// name: a case text's `aero = "NAME"` or `mesh = "NAME"` takes the one of
// that name instead of reading a file (the Python package builds scenarios
// this way). A name that is not here is a path, as in a case file.
struct ScenarioInputs {
  std::map<std::string, AeroDatabase> aero;
  std::map<std::string, TriangleMesh> meshes;  // in mesh units: scale, rotate_deg, translate apply
};

// Reads and validates a case file and everything it refers to (aero
// databases, release and wind CSV files). Throws InputError naming the file,
// the line and what was expected; nothing is written anywhere.
Case ReadCase(const std::string& path);

// Same, from TOML text in memory; `path` names the file in messages, and
// relative paths inside resolve against its folder.
Case ParseCase(std::string_view toml_text, const std::string& path, const ScenarioInputs* inputs = nullptr);

// The Scenario of a case file (every file it names loaded, origins recorded
// for messages), before BuildModel: ReadCase(path) = BuildModel(ReadScenario(path)).
// A program may adjust it before building the model.
Scenario ReadScenario(const std::string& path);
Scenario ParseScenario(std::string_view toml_text, const std::string& path, const ScenarioInputs* inputs = nullptr);

// Names of the enum choices as they appear in case files.
const char* MethodName(Method m);

}  // namespace dtraj
