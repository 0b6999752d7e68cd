#include "io/csv_table.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>

#include "io/input_file.hpp"

namespace dtraj {
namespace {

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsBlank(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsBlank(s.back())) s.remove_suffix(1);
  return s;
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

bool ParseFiniteNumber(std::string_view text, double* out) {
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  if (text.empty()) return false;
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

CsvTable CsvTable::Read(const std::string& path) {
  return Parse(ReadInputFile(path), path);
}

CsvTable CsvTable::Parse(std::string_view text, const std::string& name_for_messages) {
  CsvTable t;
  t.file_ = name_for_messages;
  // a UTF-8 byte order mark (spreadsheets write one) is not part of the first name
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  int number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    const std::string_view line = Trim(text.substr(pos, eol - pos));
    pos = eol + 1;
    ++number;
    if (line.empty() || line.front() == '#') continue;

    std::vector<std::string> fields;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      std::string_view f = Trim(line.substr(start, comma == std::string_view::npos ? line.size() - start
                                                                                    : comma - start));
      if (f.size() >= 2 && f.front() == '"' && f.back() == '"') f = Trim(f.substr(1, f.size() - 2));
      if (f.find('"') != std::string_view::npos) {
        t.Fail(number, "quoted fields may not contain commas or quotes: " + Quoted(f));
      }
      fields.emplace_back(f);
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }

    if (t.header_line_ == 0) {
      t.header_line_ = number;
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (fields[i].empty()) t.Fail(number, "header: column " + std::to_string(i + 1) + " has no name");
        for (std::size_t j = 0; j < i; ++j) {
          if (Lower(fields[j]) == Lower(fields[i])) {
            t.Fail(number, "header: column " + Quoted(fields[i]) + " appears twice (columns " + std::to_string(j + 1) +
                               " and " + std::to_string(i + 1) + ")");
          }
        }
      }
      t.columns_ = std::move(fields);
      continue;
    }
    if (fields.size() != t.columns_.size()) {
      t.Fail(number, "expected " + std::to_string(t.columns_.size()) + " fields (as in the header on line " +
                         std::to_string(t.header_line_) + "), got " + std::to_string(fields.size()));
    }
    t.rows_.push_back(Row{number, std::move(fields)});
  }
  if (t.header_line_ == 0) t.Fail(0, "empty file: expected a header row of column names");
  return t;
}

int CsvTable::Find(std::string_view name) const {
  const std::string want = Lower(name);
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (Lower(columns_[i]) == want) return static_cast<int>(i);
  }
  return -1;
}

void CsvTable::CheckColumns(const std::vector<std::string>& allowed) const {
  for (const std::string& c : columns_) {
    const std::string lc = Lower(c);
    const bool known = std::any_of(allowed.begin(), allowed.end(), [&](const std::string& a) { return Lower(a) == lc; });
    if (!known) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      Fail(header_line_, "unknown column " + Quoted(c) + "; expected columns among: " + list);
    }
  }
}

std::optional<double> CsvTable::Number(const Row& row, int col) const {
  if (col < 0) return std::nullopt;
  const std::string& f = row.fields[static_cast<std::size_t>(col)];
  if (f.empty()) return std::nullopt;
  double v = 0.0;
  if (!ParseFiniteNumber(f, &v)) {
    Fail(row.line, "column " + Quoted(columns_[static_cast<std::size_t>(col)]) + ": expected a finite number, got " +
                       Quoted(f));
  }
  return v;
}

void CsvTable::Fail(int line, const std::string& message) const { throw InputError(FileLoc{file_, line}, message); }

}  // namespace dtraj
