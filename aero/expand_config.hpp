// The small config file of `dtraj aero expand --config FILE` (TOML): the
// reference values, axis convention and symmetry of a set of CFD runs, so
// they need not be repeated on every command line. Command-line options
// override it. Keys (all optional):
//   symmetry = "octant" | "revolution"     ref_area = 0.06      ref_length = 0.3
//   qbar = 5000                            moment_ref = [x, y, z]  (file axes, m)
//   axes = "cfd" | "body" | "-x,+y,-z"      out_ref = [x, y, z]  (body axes, m)
//   tolerance = 1e-6    alpha_step = 5    beta_step = 5    shape = "..."   provenance = "..."
#pragma once

#include <array>
#include <optional>
#include <string>

namespace dtraj::aero {

struct ExpandConfig {
  std::optional<std::string> symmetry, axes, shape, provenance;
  std::optional<double> ref_area, ref_length, qbar, tolerance, alpha_step, beta_step;
  std::optional<std::array<double, 3>> moment_ref, out_ref;
};

// Throws InputError (FILE:LINE) for TOML syntax errors, unknown keys and
// values of the wrong type.
ExpandConfig ReadExpandConfig(const std::string& path);

}  // namespace dtraj::aero
