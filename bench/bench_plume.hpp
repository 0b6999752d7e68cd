// The plume of the field benchmarks (bench_field.cpp), shared with the stage
// benchmarks (bench_stages.cpp): the Plot3D plume read through the case's
// loader, and the tumbling bricks released in its core.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "kernel/flow_field.hpp"
#include "kernel/trajectory.hpp"

namespace dtraj::bench {

// The plume grid (61 x 61 x 81 curvilinear nodes) and its gas, written as a
// Plot3D grid and Q file and read back; built once.
std::shared_ptr<const FlowField> PlotPlume();
// n bricks released in the plume core.
std::vector<BodyInit> PlumeBodies(std::size_t n);

}  // namespace dtraj::bench
