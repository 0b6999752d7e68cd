#include "run/provenance.hpp"

#include <openssl/evp.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "dtraj/version.hpp"
#include "io/atomic_file.hpp"
#include "io/input_error.hpp"
#include "kernel/build_info.hpp"
#include "run/shards.hpp"

namespace dtraj {
namespace fs = std::filesystem;
namespace {

// An incremental SHA-256 (OpenSSL's EVP interface).
class Sha256 {
 public:
  Sha256() : ctx_(EVP_MD_CTX_new(), &EVP_MD_CTX_free) {
    if (!ctx_ || EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr) != 1)
      throw std::runtime_error("SHA-256: OpenSSL cannot start a digest");
  }
  void Add(std::string_view bytes) {
    if (EVP_DigestUpdate(ctx_.get(), bytes.data(), bytes.size()) != 1) throw std::runtime_error("SHA-256: update failed");
  }
  std::string Hex() {
    std::array<unsigned char, EVP_MAX_MD_SIZE> md{};
    unsigned int len = 0;
    if (EVP_DigestFinal_ex(ctx_.get(), md.data(), &len) != 1) throw std::runtime_error("SHA-256: final failed");
    static const char* const kHex = "0123456789abcdef";
    std::string out;
    for (unsigned int i = 0; i < len; ++i) {
      out += kHex[md[i] >> 4];
      out += kHex[md[i] & 15];
    }
    return out;
  }

 private:
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx_;
};

InputHash HashFile(const std::string& path, const std::string& shown) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(FileLoc{path, 0}, "cannot read this input to hash it for the run's manifest");
  Sha256 h;
  InputHash r;
  r.path = shown;
  std::array<char, 1 << 16> buf{};
  while (in) {
    in.read(buf.data(), buf.size());
    const std::streamsize got = in.gcount();
    if (got <= 0) break;
    h.Add(std::string_view(buf.data(), static_cast<std::size_t>(got)));
    r.bytes += static_cast<std::uint64_t>(got);
  }
  if (in.bad()) throw InputError(FileLoc{path, 0}, "read error while hashing this input");
  r.sha256 = h.Hex();
  return r;
}

std::string FirstCpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) {
        std::string v = line.substr(colon + 1);
        v.erase(0, v.find_first_not_of(" \t"));
        return v;
      }
    }
  }
  return "unknown";
}

nlohmann::ordered_json TargetJson(const TargetStatus& t) {
  nlohmann::ordered_json j;
  j["event"] = t.target.event;
  j["name"] = t.target.name;
  if (t.target.goal.half_width > 0) j["half_width"] = t.target.goal.half_width;
  else j["rel_half_width"] = t.target.goal.rel_half_width;
  j["count"] = t.k;
  j["samples"] = t.n;
  if (t.n > 0) {
    j["p"] = t.interval.p;
    j["lo"] = t.interval.lo;
    j["hi"] = t.interval.hi;
  }
  j["met"] = t.met;
  return j;
}

}  // namespace

std::string Sha256Hex(std::string_view bytes) {
  Sha256 h;
  h.Add(bytes);
  return h.Hex();
}

std::string Sha256OfFile(const std::string& path) { return HashFile(path, path).sha256; }

std::vector<InputHash> HashInputs(const Case& c) {
  std::vector<InputHash> out;
  for (const std::string& input : c.inputs) {
    std::error_code ec;
    if (fs::is_directory(input, ec)) {  // the same files, in the same order, as CaseDigest
      std::vector<fs::path> files;
      for (const auto& e : fs::recursive_directory_iterator(input, ec))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const fs::path& f : files)
        out.push_back(HashFile(f.string(), (fs::path(input) / fs::relative(f, input, ec)).generic_string()));
    } else {
      out.push_back(HashFile(input, input));
    }
  }
  return out;
}

std::string RunId(const Case& c, std::uint64_t samples, const std::vector<InputHash>& inputs) {
  Sha256 h;
  const std::string head = CurrentVersion() + "\n" + std::to_string(samples) + " " +
                           std::to_string(c.monte_carlo.enabled ? c.monte_carlo.seed : 0) + "\n";
  h.Add(head);
  h.Add(c.text);
  for (const InputHash& i : inputs) h.Add("\n" + i.sha256);
  return h.Hex().substr(0, 16);
}

std::string RunId(const Case& c, std::uint64_t samples) { return RunId(c, samples, HashInputs(c)); }

BuildInfo ThisBuild() {
  return {CurrentVersion(), kBuildType, kCompiler, *kArch ? kArch : "(compiler default)", SimdTarget()};
}

MachineInfo ThisMachine() {
  MachineInfo m;
  m.cpu = FirstCpuModel();
  m.cores = std::thread::hardware_concurrency();
  std::array<char, 256> host{};
  m.host = gethostname(host.data(), host.size() - 1) == 0 ? std::string(host.data()) : "unknown";
  return m;
}

std::string UtcTimestamp(std::int64_t unix_seconds) {
  const std::time_t t = static_cast<std::time_t>(unix_seconds);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string RunManifestJson(const RunManifest& m) {
  nlohmann::ordered_json j;
  j["format"] = "dtraj-run 1";
  j["run_id"] = m.run_id;
  j["dtraj"] = {{"version", m.build.version},
                {"build_type", m.build.build_type},
                {"compiler", m.build.compiler},
                {"arch", m.build.arch},
                {"simd_target", m.build.simd_target}};
  j["case"] = {{"path", m.case_path}, {"name", m.case_name}, {"sha256", m.case_sha256}};
  nlohmann::ordered_json inputs = nlohmann::ordered_json::array();
  for (const InputHash& i : m.inputs) inputs.push_back({{"path", i.path}, {"bytes", i.bytes}, {"sha256", i.sha256}});
  j["inputs"] = inputs;
  j["monte_carlo"] = m.monte_carlo;
  if (m.monte_carlo) j["seed"] = m.seed;
  j["samples"] = m.samples;
  j["samples_finished"] = m.finished;
  j["interrupted"] = m.interrupted;
  j["how"] = m.how;
  nlohmann::ordered_json stop;
  stop["rule"] = m.stopping;
  if (m.precision) {
    const PrecisionReport& p = *m.precision;
    stop["max_samples"] = p.plan.looks.back();
    stop["looks"] = p.plan.looks;
    stop["looks_reached"] = p.looks;
    stop["confidence"] = 1.0 - p.plan.alpha;
    stop["per_look_confidence"] = 1.0 - p.plan.look_alpha();
    stop["interval"] = "Clopper-Pearson at 1 - alpha/J per look (Bonferroni over the J planned looks)";
    stop["met"] = p.met;
    stop["stopped_by"] = p.stopped_by;
    nlohmann::ordered_json targets = nlohmann::ordered_json::array();
    for (const TargetStatus& t : p.targets) targets.push_back(TargetJson(t));
    stop["targets"] = targets;
  } else {
    stop["met"] = !m.interrupted;
    stop["stopped_by"] = m.interrupted ? "interrupted" : "samples";
  }
  j["stopping"] = stop;
  if (m.weighted) {
    nlohmann::ordered_json is;
    is["proposals"] = m.proposals;
    is["ess"] = m.ess;
    if (m.adapt) {
      nlohmann::ordered_json pilots = nlohmann::ordered_json::array();
      for (const AdaptIteration& it : m.adapt->iterations)
        pilots.push_back({{"samples", it.samples}, {"events", it.events}, {"estimate", it.estimate}, {"proposals", it.proposals}});
      is["auto"] = {{"method", "cross-entropy"}, {"event", m.adapt->event}, {"name", m.adapt->name},
                    {"seconds", m.adapt->seconds}, {"pilots", pilots}};
    }
    j["importance_sampling"] = is;
  }
  j["started_utc"] = m.started_utc;
  j["finished_utc"] = m.finished_utc;
  j["wall_time_s"] = m.wall_time_s;
  j["flight_s"] = m.flight_s;
  j["threads"] = m.threads;
  j["machine"] = {{"cpu", m.machine.cpu}, {"cores", m.machine.cores}, {"host", m.machine.host}};
  return j.dump(2) + "\n";
}

void WriteRunManifest(const std::string& dir, const RunManifest& m) {
  const std::string text = RunManifestJson(m);
  WriteFileAtomically((fs::path(dir) / "manifest.json").string(), [&](std::ostream& os) { os << text; });
}

}  // namespace dtraj
