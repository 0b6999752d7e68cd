// `dtraj aero check`: consistency checks of a database over the full sphere
// of flow directions: range coverage, alpha-independence at beta = +-90 deg,
// continuity across the seams (alpha = +-180 deg, and with a declared
// symmetry its mirror planes), symmetry consistency, damping signs.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "aero/symmetry.hpp"
#include "kernel/aero_database.hpp"

namespace dtraj::aero {

enum class CheckStatus { kPass, kSkip, kWarn, kFail };

struct CheckResult {
  std::string name;                 // e.g. "range coverage"
  CheckStatus status = CheckStatus::kPass;
  std::string detail;               // one line
  std::vector<std::string> where;   // offending nodes (the first few), one line each
  std::size_t count = 0;            // number of offending values
};

struct CheckOptions {
  std::optional<Symmetry> symmetry;  // none: symmetry and mirror-seam checks skipped
  double tolerance = 1e-6;           // largest accepted deviation of a coefficient [1]
  std::size_t max_listed = 5;        // offending nodes listed per check
};

// Runs every check; a kFail means the table contradicts physics or the
// declared symmetry, or does not cover the sphere of flow directions.
std::vector<CheckResult> CheckDatabase(const AeroDatabase& db, const CheckOptions& opt);

// "PASS name: detail" lines, offending nodes indented below; a last line
// counts failures and warnings.
std::string FormatCheckReport(const std::string& file, const std::vector<CheckResult>& results);

bool AnyFailed(const std::vector<CheckResult>& results);

}  // namespace dtraj::aero
