// The pieces of distributed and resumed runs (run/shards.hpp): a part file
// gives its batch back bit for bit and refuses every damage it can be given,
// the missing ranges of a set of parts, the case digest's sensitivity to the
// inputs, and the manifest's round trip.
#include <doctest/doctest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "run/run_scenario.hpp"
#include "run/shards.hpp"
#include "support/errors.hpp"
#include "support/temp_dir.hpp"

namespace dtraj {
namespace {

namespace fs = std::filesystem;
using test::ErrorOf;
using test::Has;

Case PadCase(std::uint64_t samples) {
  Case c = ReadCase(std::string(DTRAJ_SOURCE_DIR) + "/examples/pad/case.toml");
  c.monte_carlo.samples = samples;
  c.model.stations = {2.0, 5};  // envelope stations, so that the batch carries them
  return c;
}

// The batch of samples [begin, end) of the pad case, as a run hands it over.
SampleBatch Batch(const Case& c, std::size_t begin, std::size_t end) {
  struct Keep final : SampleSink {
    void Consume(const SampleBatch& b) override { batch = b; }
    SampleBatch batch;
  } keep;
  RunScenarioOptions ro;
  ro.begin = begin;
  ro.end = end;
  ro.batch_samples = end - begin;
  ro.sink = &keep;
  RunScenario(c, CaseSampleSource(c), ro);
  return keep.batch;
}

bool Bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string Bytes(const std::string& path) {
  std::ifstream is(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
}
void Put(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

TEST_CASE("part file: a batch comes back bit for bit, contacts and stations included") {
  const Case c = PadCase(60);
  const SampleBatch b = Batch(c, 20, 50);
  REQUIRE(b.contacts.size() > 10);
  const test::TempDir tmp("dtraj-parts");
  const std::string path = tmp / "part_20_50.bin";
  WritePartFile(path, b, 0x1234abcdULL);
  const PartFile p = ReadPartFile(path);
  CHECK(p.case_digest == 0x1234abcdULL);
  CHECK(p.batch.begin == 20);
  CHECK(p.batch.end == 50);
  CHECK(p.batch.station_count == 5);
  REQUIRE(p.batch.outcomes.size() == b.outcomes.size());
  for (std::size_t i = 0; i < b.outcomes.size(); ++i) {
    const SampleOutcome &x = b.outcomes[i], &y = p.batch.outcomes[i];
    CHECK(x.status == y.status);
    bool same = Bits(x.t_s, y.t_s) && Bits(x.steps, y.steps) && Bits(x.evals, y.evals) &&
                Bits(x.max_cross_range_m, y.max_cross_range_m) && Bits(x.min_step_steps, y.min_step_steps);
    for (int j = 0; j < BodyState<double>::kSize; ++j) same = same && Bits(x.x.s[j], y.x.s[j]);
    CHECK(same);
  }
  REQUIRE(p.batch.contacts.size() == b.contacts.size());
  for (std::size_t i = 0; i < b.contacts.size(); ++i) {
    const ContactEvent &x = b.contacts[i].event, &y = p.batch.contacts[i].event;
    CHECK(b.contacts[i].sample == p.batch.contacts[i].sample);
    CHECK((x.kind == y.kind && x.surface == y.surface && Bits(x.t_s, y.t_s) && Bits(x.p_W.y, y.p_W.y) &&
           Bits(x.n_W.z, y.n_W.z) && Bits(x.v_in_W.x, y.v_in_W.x) && Bits(x.v_out_W.z, y.v_out_W.z) &&
           Bits(x.incidence_deg, y.incidence_deg) && Bits(x.kinetic_energy_J, y.kinetic_energy_J)));
  }
  CHECK(std::memcmp(p.batch.stations.data(), b.stations.data(), b.stations.size() * sizeof(float)) == 0);
  // an unfinished sample cannot be written
  SampleBatch cut = b;
  cut.outcomes[3].status = LaneStatus::kRunning;
  CHECK_THROWS_AS(WritePartFile(tmp / "cut.bin", cut, 1), std::invalid_argument);
}

TEST_CASE("part file: every damage is refused, naming the file") {
  const Case c = PadCase(20);
  const test::TempDir tmp("dtraj-parts");
  const std::string good = tmp / "good.bin";
  WritePartFile(good, Batch(c, 0, 20), 7);
  const std::string bytes = Bytes(good);
  const std::string bad = tmp / "bad.bin";
  // a flipped byte anywhere: the checksum
  for (std::size_t at : {std::size_t{9}, std::size_t{40}, bytes.size() / 2, bytes.size() - 9, bytes.size() - 1}) {
    CAPTURE(at);
    std::string b = bytes;
    b[at] = static_cast<char>(b[at] ^ 0x10);
    Put(bad, b);
    CHECK(Has(ErrorOf([&] { ReadPartFile(bad); }), "bad.bin: damaged part file ("));
  }
  Put(bad, bytes.substr(0, bytes.size() - 100));  // cut short
  CHECK(Has(ErrorOf([&] { ReadPartFile(bad); }), "damaged part file"));
  Put(bad, "");
  CHECK(Has(ErrorOf([&] { ReadPartFile(bad); }), "not a dtraj part file"));
  Put(bad, "dtraj-aero 1\nshape plate\n");
  CHECK(Has(ErrorOf([&] { ReadPartFile(bad); }), "not a dtraj part file"));
}

TEST_CASE("parts: their ranges from their names, the ranges no part covers, overlaps refused") {
  const test::TempDir tmp("dtraj-parts");
  for (const char* name : {"part_0_100.bin", "part_100_250.bin", "part_400_500.bin", "notes.txt", "part_9_x.bin",
                           "part_30_20.bin"})
    tmp.Write(name, "");
  const std::vector<PartRange> parts = ListParts(tmp.path().string());
  REQUIRE(parts.size() == 3);
  CHECK((parts[1].begin == 100 && parts[1].end == 250));
  using Ranges = std::vector<std::pair<std::size_t, std::size_t>>;
  CHECK(MissingRanges(parts, 0, 600) == Ranges{{250, 400}, {500, 600}});
  CHECK(MissingRanges(parts, 0, 250).empty());
  CHECK(MissingRanges(parts, 50, 450) == Ranges{{250, 400}});
  CHECK(MissingRanges({}, 3, 9) == Ranges{{3, 9}});
  std::vector<PartRange> overlapping = parts;
  overlapping.push_back({200, 300, "other/part_200_300.bin"});
  CHECK(Has(ErrorOf([&] { MissingRanges(overlapping, 0, 600); }), "overlap"));
}

TEST_CASE("case digest: equal for the same case, changed by any input's byte, the seed or the size") {
  const test::TempDir tmp("dtraj-digest");
  const std::string pad = std::string(DTRAJ_SOURCE_DIR) + "/examples/pad/";
  for (const char* f : {"deck.obj", "tower.obj", "vehicle.obj", "flow.xyz", "flow.q", "foam_plate.aero", "releases.csv"})
    fs::copy_file(pad + f, tmp / f);
  fs::copy_file(std::string(DTRAJ_SOURCE_DIR) + "/examples/default/sphere.aero", tmp / "sphere.aero");
  std::string text = Bytes(pad + "case.toml");
  for (std::size_t at; (at = text.find("../default/sphere.aero")) != std::string::npos;) text.replace(at, 22, "sphere.aero");
  Put(tmp / "case.toml", text);
  Case c = ReadCase(tmp / "case.toml");
  CHECK(c.inputs.size() == 8);  // two tables, three meshes, grid and solution, releases: each once
  const std::uint64_t d = CaseDigest(c);
  CHECK(CaseDigest(ReadCase(tmp / "case.toml")) == d);
  c.monte_carlo.seed += 1;
  CHECK(CaseDigest(c) != d);
  c.monte_carlo.seed -= 1;
  c.monte_carlo.samples += 1;
  CHECK(CaseDigest(c) != d);
  std::string q = Bytes(tmp / "flow.q");
  q[q.size() / 2] = static_cast<char>(q[q.size() / 2] ^ 1);
  Put(tmp / "flow.q", q);
  CHECK(CaseDigest(ReadCase(tmp / "case.toml")) != d);
  CHECK(DigestHex(0xabcULL) == "0000000000000abc");
}

TEST_CASE("manifest: written and read back; damaged or missing ones are named") {
  const Case c = PadCase(300);
  const test::TempDir tmp("dtraj-manifest");
  const ShardManifest m = MakeManifest(c, 300, 100, 200);
  WriteManifest(tmp.path().string(), m);
  const ShardManifest r = ReadManifest(tmp.path().string());
  CHECK(r.digest == m.digest);
  CHECK(r.dtraj_version == CurrentVersion());
  CHECK((r.begin == 100 && r.end == 200 && r.samples == 300 && r.seed == c.monte_carlo.seed));
  CHECK(r.case_path == c.path);
  CHECK(r.inputs == c.inputs);
  tmp.Write("manifest.json", "{\"format\": \"dtraj-shard 1\"}");
  CHECK(Has(ErrorOf([&] { ReadManifest(tmp.path().string()); }), "manifest.json: damaged manifest"));
  fs::remove(tmp / "manifest.json");
  CHECK(Has(ErrorOf([&] { ReadManifest(tmp.path().string()); }), "no manifest here"));
}

}  // namespace
}  // namespace dtraj
