// `dtraj merge OUT SHARD...`: the result set of an ensemble flown as shards
// (`dtraj run CASE --shard i/N`, or --range A:B), written into OUT by the run
// layer (run/run_folder.hpp MergeIntoFolder) as one run of the whole
// ensemble writes it. The case is the one the shards' manifests name, unless
// --case gives it (shards flown on other machines, other paths); its
// contents and every input's must be those the shards were flown with.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "app/commands.hpp"
#include "app/run_console.hpp"
#include "io/case_reader.hpp"
#include "run/run_folder.hpp"
#include "run/shards.hpp"

namespace dtraj::cli {

int Merge(const MergeOptions& opt) {
  const ShardManifest first = ReadManifest(opt.shards.front());
  const std::string case_path = opt.case_path.empty() ? first.case_path : opt.case_path;
  if (case_path.empty()) throw std::runtime_error(opt.shards.front() + ": its manifest names no case file; give --case");
  Case c = ReadCase(case_path);
  for (const std::string& w : c.warnings) std::cerr << "dtraj: warning: " << w << "\n";

  const SigintGuard sigint;
  ProgressDisplay progress(isatty(fileno(stderr)) != 0);
  const FolderRunReport r =
      MergeIntoFolder(c, opt.shards, opt.out_dir, ConsoleFolderOptions(opt.threads, opt.no_history, &progress));
  progress.Clear();
  std::cout << "merged " << opt.shards.size() << (opt.shards.size() == 1 ? " shard" : " shards") << "\n";
  PrintReport(c, r, opt.out_dir);
  return r.cancelled ? 130 : 0;
}

}  // namespace dtraj::cli
