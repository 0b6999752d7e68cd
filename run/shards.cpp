#include "run/shards.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <system_error>
#include <type_traits>

#include "dtraj/version.hpp"
#include "io/atomic_file.hpp"
#include "io/input_error.hpp"
#include "io/input_file.hpp"

namespace dtraj {
namespace fs = std::filesystem;

namespace {

constexpr char kPartMagic[8] = {'d', 't', 'r', 'j', 'p', 'a', 'r', 't'};
// 2: contacts carry the surface frame's point and tangential speed; 3: the
// shadow flag, and the shadow run's outcomes and contacts after the stations
constexpr std::uint32_t kPartVersion = 3;
constexpr std::uint64_t kFnvOffset = 14695981039346656037ull, kFnvPrime = 1099511628211ull;

struct Fnv {
  std::uint64_t h = kFnvOffset;
  void Add(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * kFnvPrime;
  }
  void Add(std::uint64_t v) { Add(&v, sizeof v); }
};

void HashFile(const fs::path& path, Fnv* fnv) {
  std::ifstream is(path, std::ios::binary);
  if (!is) throw InputError(FileLoc{path.string(), 0}, "cannot read this input of the case (to hash it)");
  std::vector<char> buf(1 << 20);
  while (is) {
    is.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    fnv->Add(buf.data(), static_cast<std::size_t>(is.gcount()));
  }
  if (is.bad()) throw InputError(FileLoc{path.string(), 0}, "read error while hashing this input of the case");
}

// --- binary encoding of a batch (native byte order: parts are read by the build that wrote them)

class Writer {
 public:
  template <class T>
  void Put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes_.append(p, sizeof v);
  }
  void PutVec(const Vec3d& v) {
    Put(v.x);
    Put(v.y);
    Put(v.z);
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class Reader {
 public:
  Reader(const std::string& bytes, const std::string& path) : bytes_(bytes), path_(path) {}
  template <class T>
  T Get(const char* what) {
    if (bytes_.size() - pos_ < sizeof(T)) Fail(std::string("truncated at ") + what);
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  Vec3d GetVec(const char* what) {
    const double x = Get<double>(what), y = Get<double>(what), z = Get<double>(what);
    return {x, y, z};
  }
  std::size_t left() const { return bytes_.size() - pos_; }
  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(FileLoc{path_, 0}, "damaged part file (" + what + ")");
  }

 private:
  const std::string& bytes_;
  const std::string& path_;
  std::size_t pos_ = 0;
};

constexpr std::size_t kOutcomeDoubles = 1 + BodyState<double>::kSize + 8;
constexpr std::size_t kOutcomeBytes = sizeof(std::int32_t) + kOutcomeDoubles * sizeof(double);
constexpr std::size_t kContactBytes = sizeof(std::int64_t) + 2 * sizeof(std::int32_t) + (1 + 12 + 3 + 1 + 3) * sizeof(double);

bool ParseSize(std::string_view s, std::size_t* v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && !s.empty();
}

}  // namespace

std::uint64_t PartChecksum(std::string_view bytes_before) {
  Fnv fnv;
  fnv.Add(bytes_before.data(), bytes_before.size());
  return fnv.h;
}

std::string PartName(std::size_t begin, std::size_t end) {
  return "part_" + std::to_string(begin) + "_" + std::to_string(end) + ".bin";
}

std::uint64_t CaseDigest(const Case& c) {
  Fnv fnv;
  fnv.Add(c.text.data(), c.text.size());
  for (const std::string& input : c.inputs) {
    std::error_code ec;
    if (fs::is_directory(input, ec)) {
      std::vector<fs::path> files;
      for (const auto& e : fs::recursive_directory_iterator(input, ec))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const fs::path& f : files) {
        const std::string rel = fs::relative(f, input, ec).generic_string();
        fnv.Add(rel.data(), rel.size());
        HashFile(f, &fnv);
      }
    } else {
      HashFile(input, &fnv);
    }
  }
  fnv.Add(c.monte_carlo.enabled ? c.monte_carlo.samples : 0);
  fnv.Add(c.monte_carlo.seed);
  return fnv.h;
}

std::string DigestHex(std::uint64_t digest) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(digest));
  return buf;
}

namespace {

void PutOutcomes(const std::vector<SampleOutcome>& outcomes, Writer* w) {
  for (const SampleOutcome& o : outcomes) {
    if (o.status == LaneStatus::kRunning) throw std::invalid_argument("WritePartFile: a sample of the batch did not finish");
    w->Put(static_cast<std::int32_t>(o.status));
    w->Put(o.t_s);
    for (double s : o.x.s) w->Put(s);
    for (double v : {o.steps, o.rejected, o.evals, o.out_of_table_steps, o.rate_clamp_steps, o.atmosphere_clamp_steps,
                     o.min_step_steps, o.max_cross_range_m})
      w->Put(v);
  }
}

void PutContacts(const std::vector<SampleContact>& contacts, Writer* w) {
  for (const SampleContact& sc : contacts) {
    const ContactEvent& e = sc.event;
    w->Put(sc.sample);
    w->Put(e.surface);
    w->Put(static_cast<std::int32_t>(e.kind));
    w->Put(e.t_s);
    w->PutVec(e.p_W);
    w->PutVec(e.n_W);
    w->PutVec(e.v_in_W);
    w->PutVec(e.v_out_W);
    w->Put(e.normal_speed_mps);
    w->Put(e.incidence_deg);
    w->Put(e.kinetic_energy_J);
    w->Put(e.tangential_speed_mps);
    w->PutVec(e.p_S);
  }
}

void GetOutcomes(Reader* r, std::vector<SampleOutcome>* outcomes) {
  for (SampleOutcome& o : *outcomes) {
    const auto status = r->Get<std::int32_t>("an outcome");
    if (status <= static_cast<std::int32_t>(LaneStatus::kRunning) || status >= kNumLaneStatus)
      r->Fail("end status " + std::to_string(status) + " of a sample");
    o.status = static_cast<LaneStatus>(status);
    o.t_s = r->Get<double>("an outcome");
    for (double& s : o.x.s) s = r->Get<double>("an outcome");
    for (double* v : {&o.steps, &o.rejected, &o.evals, &o.out_of_table_steps, &o.rate_clamp_steps,
                      &o.atmosphere_clamp_steps, &o.min_step_steps, &o.max_cross_range_m})
      *v = r->Get<double>("an outcome");
  }
}

void GetContacts(Reader* r, std::uint64_t begin, std::uint64_t end, std::vector<SampleContact>* contacts) {
  std::int64_t last = static_cast<std::int64_t>(begin);
  for (SampleContact& sc : *contacts) {
    ContactEvent& e = sc.event;
    sc.sample = r->Get<std::int64_t>("a contact");
    if (sc.sample < last || sc.sample >= static_cast<std::int64_t>(end)) r->Fail("a contact of sample " + std::to_string(sc.sample));
    last = sc.sample;
    e.surface = r->Get<std::int32_t>("a contact");
    const auto kind = r->Get<std::int32_t>("a contact");
    if (kind < 0 || kind > static_cast<std::int32_t>(ContactKind::kAtRest)) r->Fail("contact kind " + std::to_string(kind));
    e.kind = static_cast<ContactKind>(kind);
    e.t_s = r->Get<double>("a contact");
    e.p_W = r->GetVec("a contact");
    e.n_W = r->GetVec("a contact");
    e.v_in_W = r->GetVec("a contact");
    e.v_out_W = r->GetVec("a contact");
    e.normal_speed_mps = r->Get<double>("a contact");
    e.incidence_deg = r->Get<double>("a contact");
    e.kinetic_energy_J = r->Get<double>("a contact");
    e.tangential_speed_mps = r->Get<double>("a contact");
    e.p_S = r->GetVec("a contact");
  }
}

}  // namespace

std::string EncodePart(const SampleBatch& b, std::uint64_t case_digest) {
  Writer w;
  w.bytes().append(kPartMagic, sizeof kPartMagic);
  w.Put(kPartVersion);
  w.Put(case_digest);
  w.Put(static_cast<std::uint64_t>(b.begin));
  w.Put(static_cast<std::uint64_t>(b.end));
  w.Put(static_cast<std::int32_t>(b.station_count));
  w.Put(static_cast<std::uint64_t>(b.contacts.size()));
  w.Put(static_cast<std::int32_t>(b.shadow ? 1 : 0));
  w.Put(static_cast<std::uint64_t>(b.shadow ? b.shadow_contacts.size() : 0));
  PutOutcomes(b.outcomes, &w);
  PutContacts(b.contacts, &w);
  for (float s : b.stations) w.Put(s);
  if (b.shadow) {
    PutOutcomes(b.shadow_outcomes, &w);
    PutContacts(b.shadow_contacts, &w);
  }
  w.Put(PartChecksum(w.bytes()));
  return std::move(w.bytes());
}

void WritePartBytes(const std::string& path, const std::string& bytes) {
  WriteFileAtomically(path, [&](std::ostream& os) { os.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
}

void WritePartFile(const std::string& path, const SampleBatch& b, std::uint64_t case_digest) {
  WritePartBytes(path, EncodePart(b, case_digest));
}

PartFile ReadPartFile(const std::string& path) { return DecodePart(ReadInputFile(path), path); }

PartFile DecodePart(const std::string& bytes, const std::string& path) {
  Reader r(bytes, path);
  if (bytes.size() < sizeof kPartMagic + sizeof(std::uint64_t) || std::memcmp(bytes.data(), kPartMagic, sizeof kPartMagic) != 0)
    r.Fail("not a dtraj part file: no 'dtrjpart' at its start");
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - sizeof stored, sizeof stored);
  if (stored != PartChecksum(std::string_view(bytes).substr(0, bytes.size() - sizeof stored)))
    r.Fail("its checksum does not match its contents");
  for (std::size_t i = 0; i < sizeof kPartMagic; ++i) r.Get<char>("the magic");
  const auto version = r.Get<std::uint32_t>("the version");
  if (version != kPartVersion)
    r.Fail("format version " + std::to_string(version) + ", this build reads " + std::to_string(kPartVersion) +
           (version < kPartVersion ? ": written by an older dtraj; fly its samples again with this build" : ""));
  PartFile p;
  p.case_digest = r.Get<std::uint64_t>("the digest");
  const auto begin = r.Get<std::uint64_t>("the range"), end = r.Get<std::uint64_t>("the range");
  const auto stations = r.Get<std::int32_t>("the station count");
  const auto contacts = r.Get<std::uint64_t>("the contact count");
  const auto shadow = r.Get<std::int32_t>("the shadow flag");
  const auto shadow_contacts = r.Get<std::uint64_t>("the shadow's contact count");
  if (end < begin || stations < 0) r.Fail("range " + std::to_string(begin) + ".." + std::to_string(end));
  if (stations > 100000) r.Fail(std::to_string(stations) + " envelope stations per sample (at most 100000)");
  if (shadow != 0 && shadow != 1) r.Fail("shadow flag " + std::to_string(shadow));
  if (shadow == 0 && shadow_contacts != 0) r.Fail("shadow contacts without a shadow");
  const std::uint64_t n = end - begin;
  const std::uint64_t need = n * kOutcomeBytes + contacts * kContactBytes +
                             n * static_cast<std::uint64_t>(stations) * sizeof(float) +
                             (shadow ? n * kOutcomeBytes + shadow_contacts * kContactBytes : 0) + sizeof(std::uint64_t);
  if (n > bytes.size() || contacts > bytes.size() || shadow_contacts > bytes.size() || need != r.left())
    r.Fail("its length does not match its " + std::to_string(n) + " samples and " + std::to_string(contacts) + " contacts");
  SampleBatch& b = p.batch;
  b.begin = static_cast<std::size_t>(begin);
  b.end = static_cast<std::size_t>(end);
  b.station_count = stations;
  b.outcomes.resize(static_cast<std::size_t>(n));
  GetOutcomes(&r, &b.outcomes);
  b.contacts.resize(static_cast<std::size_t>(contacts));
  GetContacts(&r, begin, end, &b.contacts);
  b.stations.resize(static_cast<std::size_t>(n * static_cast<std::uint64_t>(stations)));
  for (float& s : b.stations) s = r.Get<float>("the stations");
  if (shadow) {
    b.shadow = true;
    b.shadow_outcomes.resize(static_cast<std::size_t>(n));
    GetOutcomes(&r, &b.shadow_outcomes);
    b.shadow_contacts.resize(static_cast<std::size_t>(shadow_contacts));
    GetContacts(&r, begin, end, &b.shadow_contacts);
  }
  return p;
}

std::vector<PartRange> ListParts(const std::string& dir) {
  std::vector<PartRange> parts;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("part_", 0) != 0 || name.size() < 9 || name.substr(name.size() - 4) != ".bin") continue;
    const std::string_view mid = std::string_view(name).substr(5, name.size() - 9);
    const std::size_t us = mid.find('_');
    PartRange p;
    if (us == std::string_view::npos || !ParseSize(mid.substr(0, us), &p.begin) || !ParseSize(mid.substr(us + 1), &p.end) ||
        p.end <= p.begin)
      continue;
    p.path = e.path().string();
    parts.push_back(std::move(p));
  }
  std::sort(parts.begin(), parts.end(), [](const PartRange& a, const PartRange& b) { return a.begin < b.begin; });
  return parts;
}

std::vector<std::pair<std::size_t, std::size_t>> MissingRanges(std::vector<PartRange> parts, std::size_t begin,
                                                               std::size_t end) {
  std::sort(parts.begin(), parts.end(), [](const PartRange& a, const PartRange& b) { return a.begin < b.begin; });
  std::vector<std::pair<std::size_t, std::size_t>> missing;
  std::size_t at = begin;
  const PartRange* prev = nullptr;
  for (const PartRange& p : parts) {
    if (p.end <= begin || p.begin >= end) continue;
    if (prev && p.begin < prev->end)
      throw InputError(FileLoc{p.path, 0}, "its samples " + std::to_string(p.begin) + ".." + std::to_string(p.end - 1) +
                                               " overlap those of " + prev->path + " (the same samples given twice)");
    if (p.begin > at) missing.emplace_back(at, p.begin);
    at = std::max(at, p.end);
    prev = &p;
  }
  if (at < end) missing.emplace_back(at, end);
  return missing;
}

std::string CurrentVersion() {
  std::string v = kVersionString;
  if (*kGitDescribe) v += std::string(" (") + kGitDescribe + ")";
  return v;
}

ShardManifest MakeManifest(const Case& c, std::size_t samples, std::size_t begin, std::size_t end) {
  ShardManifest m;
  m.dtraj_version = CurrentVersion();
  m.case_path = c.path;
  m.case_name = c.name;
  m.digest = CaseDigest(c);
  m.samples = samples;
  m.seed = c.monte_carlo.seed;
  m.begin = begin;
  m.end = end;
  m.inputs = c.inputs;
  return m;
}

void WriteManifest(const std::string& dir, const ShardManifest& m) {
  nlohmann::json j;
  j["format"] = "dtraj-shard 1";
  j["dtraj_version"] = m.dtraj_version;
  j["case"] = m.case_path;
  j["case_name"] = m.case_name;
  j["digest"] = DigestHex(m.digest);
  j["samples"] = m.samples;
  j["seed"] = m.seed;
  j["range"] = {m.begin, m.end};
  j["inputs"] = m.inputs;
  WriteFileAtomically((fs::path(dir) / "manifest.json").string(), [&](std::ostream& os) { os << j.dump(2) << "\n"; });
}

ShardManifest ReadManifest(const std::string& dir) {
  const std::string path = (fs::path(dir) / "manifest.json").string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw InputError(FileLoc{path, 0}, "no manifest here: not a shard or checkpoint folder of `dtraj run`");
  ShardManifest m;
  try {
    const nlohmann::json j = nlohmann::json::parse(ReadInputFile(path));
    if (j.at("format").get<std::string>() != "dtraj-shard 1")
      throw InputError(FileLoc{path, 0}, "format " + j.at("format").dump() + ", expected \"dtraj-shard 1\"");
    m.dtraj_version = j.at("dtraj_version").get<std::string>();
    m.case_path = j.at("case").get<std::string>();
    m.case_name = j.at("case_name").get<std::string>();
    const std::string digest = j.at("digest").get<std::string>();
    const auto r = std::from_chars(digest.data(), digest.data() + digest.size(), m.digest, 16);
    if (r.ec != std::errc() || r.ptr != digest.data() + digest.size() || digest.size() != 16)
      throw InputError(FileLoc{path, 0}, "digest: expected 16 hex digits, got " + j.at("digest").dump());
    m.samples = j.at("samples").get<std::uint64_t>();
    m.seed = j.at("seed").get<std::uint64_t>();
    m.begin = j.at("range").at(0).get<std::size_t>();
    m.end = j.at("range").at(1).get<std::size_t>();
    m.inputs = j.at("inputs").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(FileLoc{path, 0}, std::string("damaged manifest: ") + e.what());
  }
  if (m.begin > m.end || m.end > m.samples)
    throw InputError(FileLoc{path, 0}, "range: expected 0 <= begin <= end <= samples (" + std::to_string(m.samples) + ")");
  return m;
}

ShardManifest CheckedManifest(const std::string& dir, Case* c) {
  const ShardManifest m = ReadManifest(dir);
  const std::string where = (fs::path(dir) / "manifest.json").string();
  if (m.dtraj_version != CurrentVersion())
    throw InputError(FileLoc{where, 0}, "written by dtraj " + m.dtraj_version + ", this is dtraj " + CurrentVersion() +
                                            " (parts are read by the build that wrote them)");
  if (c->monte_carlo.enabled) c->monte_carlo.samples = m.samples;
  const std::uint64_t digest = CaseDigest(*c);
  if (digest != m.digest)
    throw InputError(FileLoc{where, 0}, "of case " + Quoted(m.case_path) + " with digest " + DigestHex(m.digest) +
                                            "; " + Quoted(c->path) + " and its inputs now give " + DigestHex(digest) +
                                            " (the case or a file it reads has changed)");
  return m;
}

void PartWriter::Consume(const SampleBatch& batch) {
  for (const SampleOutcome& o : batch.outcomes)
    if (o.status == LaneStatus::kRunning) return;  // cancelled inside: flown again on resume
  if (batch.size() == 0) return;
  WritePartFile((fs::path(dir_) / PartName(batch.begin, batch.end)).string(), batch, digest_);
  ++written_;
}

}  // namespace dtraj
