#include "run/replay.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace dtraj {

HistoryOptions CaseHistoryOptions(const Case& c) {
  HistoryOptions h;
  h.enabled = true;
  h.every_n_steps = c.output.history_every;
  return h;
}

TrajectoryResult Replay(const Case& c, const CaseSampleSource& source, std::size_t k) {
  return SimulateTrajectory(c.model, source.Make(k), CaseHistoryOptions(c));
}

std::size_t ReplayMany(const Case& c, const CaseSampleSource& source, const std::vector<std::size_t>& ks, int threads,
                       const std::atomic<bool>* cancel,
                       const std::function<void(std::size_t k, TrajectoryResult&& result)>& done) {
  std::atomic<std::size_t> handed{0};
  const int n = threads > 0 ? threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(n);
  arena.execute([&] {
    // one replay per task: histories differ widely in length
    tbb::parallel_for(std::size_t{0}, ks.size(), [&](std::size_t i) {
      if (cancel && cancel->load()) return;
      done(ks[i], Replay(c, source, ks[i]));
      ++handed;
    });
  });
  return handed.load();
}

}  // namespace dtraj
