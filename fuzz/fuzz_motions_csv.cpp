// The time table of a [[motions]] frame (docs/case_format.md, "[[motions]]";
// io/case_motions.cpp ReadMotionTable) through the case reader: the input is
// the table of a fixed case whose release rides on the frame, so the CSV
// splitter, the table's column and row checks, Motion::Table's velocity
// estimates and the release's pose at its time all see it. An accepted table
// must give finite velocities (what the frame moves a release with); its pose
// is then taken at times before, inside and after the seeds' spans.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "fuzz/case_files.hpp"

namespace {
constexpr const char* kCase =  // after kCaseDebris (fuzz/case_files.hpp)
    "[[motions]]\n"
    "name = \"crane\"\n"
    "table = \"fuzz_motions.csv\"\n"
    "[initial]\n"
    "frame = \"crane\"\n"
    "time = 1.0\n"
    "position = [0.5, 0.0, 2.0]\n"
    "velocity = [1.0, 0.0, 0.0]\n";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dtraj;
  fuzz::ReadCaseNaming(kCase, "fuzz_motions.csv", data, size, [](const Case& c) {
    for (const Motion& m : c.motions) {
      for (const Vec3d& v : m.velocities()) {
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
          std::fprintf(stderr, "dtraj fuzz: motion '%s' accepted with a non-finite velocity\n", m.name().c_str());
          std::abort();
        }
      }
      for (const double t : {-1.0, 0.0, 0.5, 1.0, 1.999, 2.0, 3.25, 4.0, 100.0}) (void)m.At(t);
    }
  });
  return 0;
}
