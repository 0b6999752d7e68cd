// compare_with_cli EMBED.csv CLI_OUT: checks that every sample of embed's
// ensemble (examples/embed, written with --csv) equals the CLI's run of
// examples/embed/case.toml: the summary.csv columns embed writes, as text
// (both write the shortest text that reads back to the same double, so equal
// text is equal bits), and the number of events.csv rows of each sample.
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int Column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
};

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  return out;
}

bool Read(const std::string& path, Csv* csv) {
  std::ifstream is(path);
  std::string line;
  if (!std::getline(is, line)) return false;
  csv->header = Split(line);
  while (std::getline(is, line))
    if (!line.empty()) csv->rows.push_back(Split(line));
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: compare_with_cli EMBED.csv CLI_OUT_DIR\n");
    return 2;
  }
  Csv embed, summary, events;
  const std::string out = argv[2];
  if (!Read(argv[1], &embed) || !Read(out + "/summary.csv", &summary) || !Read(out + "/events.csv", &events)) {
    std::fprintf(stderr, "compare_with_cli: cannot read %s or %s/{summary,events}.csv\n", argv[1], argv[2]);
    return 2;
  }
  // CLI rows by sample number
  std::map<std::string, const std::vector<std::string>*> cli;
  const int s_sample = summary.Column("sample");
  for (const auto& r : summary.rows) cli[r.at(static_cast<std::size_t>(s_sample))] = &r;
  std::map<std::string, int> cli_contacts;
  const int e_sample = events.Column("sample");
  for (const auto& r : events.rows) ++cli_contacts[r.at(static_cast<std::size_t>(e_sample))];

  int bad = 0;
  if (embed.rows.size() != summary.rows.size()) {
    std::fprintf(stderr, "embed has %zu samples, the CLI %zu\n", embed.rows.size(), summary.rows.size());
    ++bad;
  }
  for (const auto& r : embed.rows) {
    const std::string& k = r.at(0);
    const auto it = cli.find(k);
    if (it == cli.end()) {
      std::fprintf(stderr, "sample %s: not in the CLI's summary\n", k.c_str());
      ++bad;
      continue;
    }
    for (std::size_t c = 1; c < embed.header.size(); ++c) {
      const std::string& name = embed.header[c];
      if (name != "contacts" && summary.Column(name) < 0) {
        std::fprintf(stderr, "column %s: not in the CLI's summary\n", name.c_str());
        return 1;
      }
      const std::string cli_value = name == "contacts" ? std::to_string(cli_contacts[k])
                                                       : it->second->at(static_cast<std::size_t>(summary.Column(name)));
      if (r.at(c) != cli_value) {
        if (++bad <= 10)
          std::fprintf(stderr, "sample %s, %s: embed %s, CLI %s\n", k.c_str(), name.c_str(), r.at(c).c_str(),
                       cli_value.c_str());
      }
    }
  }
  if (bad > 0) {
    std::fprintf(stderr, "compare_with_cli: %d differences\n", bad);
    return 1;
  }
  std::printf("compare_with_cli: %zu samples and %zu contacts equal to the CLI's\n", embed.rows.size(),
              events.rows.size());
  return 0;
}
