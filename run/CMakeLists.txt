# The run layer: RunScenario (sample ranges, batches to a SampleSink,
# progress, cancellation), replays with histories, the statistics of a run,
# its memory estimate and `dtraj run`'s folder of results; what the CLI and
# every embedding call.
add_library(dtraj_run run_scenario.cpp replay.cpp run_outputs.cpp statistics.cpp run_memory.cpp run_folder.cpp in_memory_run.cpp shards.cpp precision.cpp provenance.cpp auto_proposal.cpp)
add_library(dtraj::run ALIAS dtraj_run)
target_link_libraries(dtraj_run PUBLIC dtraj::io dtraj::kernel dtraj::analysis PRIVATE TBB::tbb OpenSSL::Crypto dtraj_warnings
  # header-only, in one source file (the shard manifest): not part of the package's interface
  $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:dtraj_version>)

dtraj_install_headers(run
  auto_proposal.hpp
  in_memory_run.hpp
  precision.hpp
  provenance.hpp
  replay.hpp
  run_folder.hpp
  run_memory.hpp
  run_outputs.hpp
  run_scenario.hpp
  shards.hpp
  statistics.hpp)
