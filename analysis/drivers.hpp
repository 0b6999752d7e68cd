// What drives an event: for each event some samples had, which drawn inputs
// of the ensemble matter. Per event and input, the input's distribution
// among the samples with the event against all samples (quantiles), and a
// global sensitivity measure, the first-order (Sobol) index of the event's
// indicator Y on the input X_i,
//   S_i = Var(E[Y | X_i]) / Var(Y),
// estimated from the ensemble's own samples (no extra flights) by binning
// X_i into about N^(1/3) equal-count bins (a categorical input: one bin per
// category), with the between-bin variance that independence alone would
// give subtracted, so that an input that does nothing gets ~0. The method,
// its bias and its noise are in docs/physics.md, "What drives an event".
// Pure functions: no I/O.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace dtraj {

struct EventMatrix;  // analysis/statistics.hpp

// The drawn inputs of the records an EventMatrix has rows for.
struct DriverInput {
  std::vector<std::string> names;  // per parameter
  // per parameter: empty for a number; the category names of a categorical
  // parameter (its values are indices into them: a release, a debris class)
  std::vector<std::vector<std::string>> categories;
  std::vector<double> values;  // [record * names.size() + parameter]

  std::size_t parameters() const { return names.size(); }
  double At(std::size_t record, std::size_t parameter) const { return values[record * names.size() + parameter]; }
};

inline constexpr double kDriverQuantiles[5] = {0.05, 0.25, 0.5, 0.75, 0.95};

// One input's part in one event.
struct DriverRow {
  std::string event, name;  // the event's EventMatrix column (ProbabilityRow::event and ::name)
  std::string parameter;
  std::uint64_t samples_with_event = 0, samples = 0;
  int bins = 0;                 // bins of the estimate (a categorical parameter: its categories present)
  double first_order_index = 0;  // S_i, bias-corrected, in [0, 1]
  // the index's spread when the input does nothing: sqrt(2 (bins - 1)) / (N - 1)
  // (an index within a few of these is indistinguishable from 0)
  double null_sd = 0;
  int rank = 0;  // 1: the largest index of the event (equal indices in parameter order)
  // quantiles kDriverQuantiles among the event's samples and among all
  // (NaN for a categorical parameter), in the parameter's units
  double q_event[5] = {0, 0, 0, 0, 0}, q_all[5] = {0, 0, 0, 0, 0};
  // a categorical parameter: the category most frequent among the event's
  // samples and its share of them and of all samples (empty / NaN otherwise)
  std::string category;
  double category_share_event = 0, category_share_all = 0;
};

// The number of equal-count bins a numeric input of n samples is cut into:
// round(n^(1/3)), at least 2 (ties are never split, so fewer may result).
int DriverBins(std::size_t n);

// The bias-corrected first-order index of indicator y on the bin labels
// `bin` (0 .. bins-1, every label used) over the same records:
//   S = sum_b n_b (ybar_b - ybar)^2 / (N ybar (1 - ybar)) - (bins - 1) / (N - 1),
// clamped to [0, 1]; 0 when y is constant.
double FirstOrderIndex(const std::vector<char>& y, const std::vector<int>& bin, int bins);

// Every event column of `events` that some but not all records had (an end
// reason whose flags equal an earlier column's, such as ending on the ground
// and hitting it, is left out), its rows ranked by index. Works one
// parameter at a time: besides the result it holds ~12 bytes per record.
// Throws std::invalid_argument when the input's records differ from the
// matrix's.
std::vector<DriverRow> ComputeDrivers(const DriverInput& in, const EventMatrix& events);

}  // namespace dtraj
