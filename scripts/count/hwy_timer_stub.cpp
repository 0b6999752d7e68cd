// Preloaded under valgrind only (scripts/count_instructions.sh): libhwy 1.0's
// start-up code calibrates its timer with rdtscp, which valgrind 3.19 does not
// decode (SIGILL before main). These two exported functions answer in its
// place; nothing the counted benchmarks do reads the timer.
#include <cstdint>

namespace hwy {
namespace platform {
__attribute__((visibility("default"))) std::uint64_t TimerResolution() { return 1; }
__attribute__((visibility("default"))) double InvariantTicksPerSecond() { return 1e9; }
}  // namespace platform
}  // namespace hwy
