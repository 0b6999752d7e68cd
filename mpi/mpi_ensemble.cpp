#include "mpi/mpi_ensemble.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "io/atomic_file.hpp"
#include "run/auto_proposal.hpp"
#include "run/run_scenario.hpp"
#include "run/shards.hpp"
#include "run/statistics.hpp"

namespace dtraj {
namespace fs = std::filesystem;

namespace {

constexpr int kTagAssign = 1;  // rank 0 -> rank: {begin, end} of a chunk; begin == end: no more
constexpr int kTagResult = 2;  // rank -> rank 0: the chunk's part bytes (run/shards.hpp EncodePart)

void Check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

// Keeps the one batch of a chunk flown as one batch.
class KeepBatch final : public SampleSink {
 public:
  void Consume(const SampleBatch& b) override { batch = b; }
  SampleBatch batch;
};

RunScenarioOptions ChunkOptions(const MpiRunOptions& opt, std::size_t begin, std::size_t end, SampleSink* sink) {
  RunScenarioOptions ro;
  ro.threads = opt.folder.threads;
  ro.begin = begin;
  ro.end = end;
  ro.batch_samples = end - begin;  // a chunk is one batch: one part
  ro.sink = sink;
  return ro;
}

void Assign(MPI_Comm comm, int rank, std::size_t begin, std::size_t end) {
  const std::uint64_t range[2] = {begin, end};
  Check(MPI_Send(range, 2, MPI_UINT64_T, rank, kTagAssign, comm), "send a chunk");
}

// Rank 0's side: the chunks to hand out, the ranks still working, and the
// parts as they come in.
class Coordinator {
 public:
  Coordinator(MPI_Comm comm, int ranks, std::string checkpoint, std::uint64_t digest,
              std::deque<std::pair<std::size_t, std::size_t>> chunks, std::size_t total, const MpiRunOptions& opt)
      : comm_(comm), ranks_(ranks), dir_(std::move(checkpoint)), digest_(digest), chunks_(std::move(chunks)),
        total_(total), opt_(opt), start_(std::chrono::steady_clock::now()) {}

  // Every other rank gets its first chunk (or none).
  void Start() {
    for (int r = 1; r < ranks_; ++r) Next(r);
  }

  // Takes the results that have arrived (without waiting when `wait` is false).
  void Serve(bool wait) {
    for (;;) {
      int flag = 0;
      MPI_Status st;
      if (wait && busy_ > 0) {
        Check(MPI_Probe(MPI_ANY_SOURCE, kTagResult, comm_, &st), "wait for a result");
        flag = 1;
      } else {
        Check(MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, comm_, &flag, &st), "probe for results");
      }
      if (!flag) return;
      int count = 0;
      Check(MPI_Get_count(&st, MPI_BYTE, &count), "size a result");
      std::string bytes(static_cast<std::size_t>(count), '\0');
      Check(MPI_Recv(bytes.data(), count, MPI_BYTE, st.MPI_SOURCE, kTagResult, comm_, MPI_STATUS_IGNORE),
            "receive a result");
      --busy_;
      const PartFile part = DecodePart(bytes, "the chunk from rank " + std::to_string(st.MPI_SOURCE));
      if (part.case_digest != digest_)
        throw std::runtime_error("rank " + std::to_string(st.MPI_SOURCE) + " flew another case (digest " +
                                 DigestHex(part.case_digest) + ", rank 0's " + DigestHex(digest_) + ")");
      WritePartBytes((fs::path(dir_) / PartName(part.batch.begin, part.batch.end)).string(), bytes);
      Done(part.batch.size());
      Next(st.MPI_SOURCE);
      if (wait && busy_ == 0) return;
    }
  }

  bool Take(std::pair<std::size_t, std::size_t>* chunk) {
    if (chunks_.empty()) return false;
    *chunk = chunks_.front();
    chunks_.pop_front();
    return true;
  }

  void Done(std::size_t samples) {
    done_ += samples;
    Report();
  }

  void Report() {
    if (opt_.folder.progress)
      opt_.folder.progress(RunProgress{
          done_ + in_flight_, total_,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count()});
  }

  void SetInFlight(std::size_t n) { in_flight_ = n; }
  int busy() const { return busy_; }

 private:
  void Next(int rank) {
    std::pair<std::size_t, std::size_t> chunk;
    if (Take(&chunk)) {
      Assign(comm_, rank, chunk.first, chunk.second);
      ++busy_;
    } else {
      Assign(comm_, rank, 0, 0);  // no more: the rank leaves the loop
    }
  }

  MPI_Comm comm_;
  int ranks_;
  std::string dir_;
  std::uint64_t digest_;
  std::deque<std::pair<std::size_t, std::size_t>> chunks_;
  std::size_t total_, done_ = 0, in_flight_ = 0;
  const MpiRunOptions& opt_;
  int busy_ = 0;
  std::chrono::steady_clock::time_point start_;
};

// A rank other than 0: flies the chunks it is given and sends them back.
void Work(MPI_Comm comm, const Case& c, const CaseSampleSource& source, std::uint64_t digest, const MpiRunOptions& opt) {
  for (;;) {
    std::uint64_t range[2] = {0, 0};
    Check(MPI_Recv(range, 2, MPI_UINT64_T, 0, kTagAssign, comm, MPI_STATUS_IGNORE), "receive a chunk");
    if (range[0] == range[1]) return;
    KeepBatch keep;
    RunScenario(c, source, ChunkOptions(opt, range[0], range[1], &keep));
    std::string bytes = EncodePart(keep.batch, digest);
    Check(MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, kTagResult, comm), "send a result");
  }
}

}  // namespace

FolderRunReport MpiRunIntoFolder(MPI_Comm comm, Case c, const std::string& dir, const MpiRunOptions& opt) {
  int rank = 0, ranks = 1;
  Check(MPI_Comm_rank(comm, &rank), "rank");
  Check(MPI_Comm_size(comm, &ranks), "size");
  const fs::path checkpoint = fs::path(dir) / "checkpoint";
  // every rank sees the same case, so every rank refuses it alike (no rank is left waiting)
  if (!c.targets.empty())
    throw std::invalid_argument(c.path + " is a precision-driven run ([monte_carlo] target): where it stops depends on "
                                "every sample before, so the ranks cannot split it; run it with `dtraj run`, or give "
                                "it a fixed size (samples)");

  // rank 0 decides the ensemble (a resume's is its checkpoint's) and every rank checks it flies the same
  std::uint64_t setup[2] = {CaseSampleSource(c).size(), 0};  // samples, digest
  std::optional<FolderLock> lock;
  if (rank == 0) {
    std::error_code ec;
    fs::create_directories(checkpoint, ec);
    if (ec) throw std::runtime_error(checkpoint.string() + ": cannot create the folder: " + ec.message());
    lock.emplace(checkpoint.string(), "dtraj-mpi");
    RemoveStaleTemporaries(checkpoint.string());
    if (opt.resume) {
      const ShardManifest m = CheckedManifest(checkpoint.string(), &c);  // version, digest; the size is its
      setup[0] = m.samples;
      setup[1] = m.digest;
    } else {
      for (const PartRange& p : ListParts(checkpoint.string())) fs::remove(p.path, ec);  // a fresh start
      const ShardManifest m = MakeManifest(c, CaseSampleSource(c).size(), 0, CaseSampleSource(c).size());
      WriteManifest(checkpoint.string(), m);
      setup[1] = m.digest;
    }
  }
  Check(MPI_Bcast(setup, 2, MPI_UINT64_T, 0, comm), "broadcast the ensemble");
  if (c.monte_carlo.enabled) c.monte_carlo.samples = setup[0];
  const std::uint64_t digest = rank == 0 ? setup[1] : CaseDigest(c);  // rank 0's is checked (or made) above
  if (digest != setup[1])
    throw std::runtime_error("rank " + std::to_string(rank) + ": the case or a file it reads differs from rank 0's (digest " +
                             DigestHex(digest) + ", rank 0's " + DigestHex(setup[1]) +
                             "): every rank must read the same files, unchanged since");

  const Case unprepared = c;  // what ResumeIntoFolder takes
  AdaptProposals(&c, opt.folder.threads);  // [monte_carlo] auto_proposal: the same proposals on every rank
  PrepareEnvelopes(&c);       // the stations every part carries, on every rank alike
  const CaseSampleSource source(c);
  const std::size_t n = source.size();

  if (rank != 0) {
    Work(comm, c, source, digest, opt);
    return {};
  }

  // the chunks: what no part holds yet, cut to the chunk size
  std::size_t chunk = opt.chunk_samples;
  if (chunk == 0) chunk = std::clamp<std::size_t>(n / (8 * static_cast<std::size_t>(ranks)), 1, 8192);
  std::deque<std::pair<std::size_t, std::size_t>> chunks;
  std::size_t total = 0;
  for (const auto& [a, b] : MissingRanges(ListParts(checkpoint.string()), 0, n)) {
    for (std::size_t k = a; k < b; k += chunk) chunks.emplace_back(k, std::min(b, k + chunk));
    total += b - a;
  }
  Coordinator coord(comm, ranks, checkpoint.string(), digest, std::move(chunks), total, opt);
  coord.Start();
  PartWriter parts(checkpoint.string(), digest);
  std::pair<std::size_t, std::size_t> mine;
  while (coord.Take(&mine)) {  // rank 0 flies too, serving the others at each progress report
    RunScenarioOptions ro = ChunkOptions(opt, mine.first, mine.second, &parts);
    ro.progress = [&](const RunProgress& p) {
      coord.SetInFlight(p.done);
      coord.Serve(false);
    };
    RunScenario(c, source, ro);
    coord.SetInFlight(0);
    coord.Done(mine.second - mine.first);
    coord.Serve(false);
  }
  coord.Serve(true);  // the others' last chunks
  lock.reset();

  // every part is in: the result set, as a resume of a complete checkpoint writes it
  FolderRunOptions fo = opt.folder;
  return ResumeIntoFolder(unprepared, dir, fo);
}

}  // namespace dtraj
