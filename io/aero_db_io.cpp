// Aero coefficient database text format: reader, writer, report.
// The format is specified in docs/aero_format.md; keep the two in step.
#include "io/aero_db_io.hpp"

#include "io/atomic_file.hpp"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/input_error.hpp"
#include "io/input_file.hpp"

namespace dtraj {
namespace {

constexpr std::string_view kMagic = "dtraj-aero";
constexpr std::string_view kVersionText = "1";
constexpr double kFtToM = 0.3048;       // exact by definition
constexpr double kFt2ToM2 = 0.09290304; // 0.3048^2, exact decimal (the product would round)
constexpr double kInf = std::numeric_limits<double>::infinity();

// Sanity bound on one ordinate's count: far above any real table, low enough
// that a corrupt count cannot make the reader try to reserve terabytes.
constexpr long long kMaxOrdinateCount = 100000;

// Values per printed line in the writer; blocks wrap, which the reader allows.
constexpr std::size_t kValuesPerLine = 10;

constexpr std::size_t kNStatic = kNumStaticCoefs;
constexpr std::size_t kNDamping = kNumDampingCoefs;

// Shortest text that reads back to exactly x (std::to_chars guarantees it).
std::string Num(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

// Short human form for reports (not for round trips).
std::string Short(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsSpace(s.back())) s.remove_suffix(1);
  return s;
}

enum class NumStatus { kOk, kNotNumber, kNonFinite, kOutOfRange };

// Exact decimal -> double (std::from_chars rounds correctly). A leading '+'
// is accepted because people write it; from_chars alone refuses it.
NumStatus ParseNumber(std::string_view tok, double* out) {
  if (tok.size() > 1 && tok[0] == '+' && tok[1] != '+' && tok[1] != '-') tok.remove_prefix(1);
  const char* end = tok.data() + tok.size();
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(tok.data(), end, v);
  if (ptr != end || (ec != std::errc() && ec != std::errc::result_out_of_range)) {
    return NumStatus::kNotNumber;
  }
  if (ec == std::errc::result_out_of_range) return NumStatus::kOutOfRange;
  if (!std::isfinite(v)) return NumStatus::kNonFinite;
  *out = v;
  return NumStatus::kOk;
}

struct Line {
  int number = 0;                        // 1-based line number in the file
  std::string_view content;              // the line before any '#'
  std::vector<std::string_view> tokens;  // whitespace-separated words of content
};

// Lines that hold at least one token; blank and comment-only lines vanish.
std::vector<Line> SplitLines(std::string_view text, int* num_lines) {
  std::vector<Line> lines;
  int number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    ++number;
    std::string_view content = text.substr(pos, eol - pos);
    pos = eol + 1;
    if (const std::size_t hash = content.find('#'); hash != std::string_view::npos) {
      content = content.substr(0, hash);
    }
    Line line{number, content, {}};
    std::size_t i = 0;
    while (i < content.size()) {
      while (i < content.size() && IsSpace(content[i])) ++i;
      const std::size_t start = i;
      while (i < content.size() && !IsSpace(content[i])) ++i;
      if (i > start) line.tokens.push_back(content.substr(start, i - start));
    }
    if (!line.tokens.empty()) lines.push_back(std::move(line));
  }
  *num_lines = number;
  return lines;
}

// Keywords that may start a line. A list of values stops at a line whose
// first word is one of these; anything else there is taken as a value.
constexpr std::string_view kHeaderKeys[] = {"shape",      "provenance", "units",
                                            "ref_area",   "ref_length", "ref_point",
                                            "approximate", "rate_hat_max"};
constexpr std::string_view kOrdinateKeys[] = {"alpha_deg", "beta_deg", "mach"};

int StaticIndex(std::string_view word) {
  for (int i = 0; i < kNumStaticCoefs; ++i) {
    if (word == kStaticCoefNames[static_cast<std::size_t>(i)]) return i;
  }
  return -1;
}
int DampingIndex(std::string_view word) {
  for (int i = 0; i < kNumDampingCoefs; ++i) {
    if (word == kDampingCoefNames[static_cast<std::size_t>(i)]) return i;
  }
  return -1;
}

bool IsKeyword(std::string_view word) {
  for (std::string_view k : kHeaderKeys) {
    if (word == k) return true;
  }
  for (std::string_view k : kOrdinateKeys) {
    if (word == k) return true;
  }
  return StaticIndex(word) >= 0 || DampingIndex(word) >= 0;
}

// Pieces of the file are quoted by Quoted (io/input_error.hpp): control bytes
// as \xNN, so that a NUL or an escape sequence cannot cut or drive the message.

std::string JoinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

class Parser {
 public:
  Parser(std::string_view text, std::string name) : name_(std::move(name)) {
    lines_ = SplitLines(text, &num_lines_);
  }

  AeroDatabase Run() {
    ParseMagic();
    while (const Line* line = Cur()) {
      const std::string_view key = line->tokens[0];
      if (const int s = StaticIndex(key); s >= 0) {
        ParseCoefficient(*line, &db_.statics[static_cast<std::size_t>(s)]);
      } else if (const int d = DampingIndex(key); d >= 0) {
        ParseCoefficient(*line, &db_.damping[static_cast<std::size_t>(d)]);
      } else if (key == "alpha_deg") {
        ParseOrdinate(*line, -180.0, 180.0, &alpha_deg_);
      } else if (key == "beta_deg") {
        ParseOrdinate(*line, -90.0, 90.0, &beta_deg_);
      } else if (key == "mach") {
        ParseOrdinate(*line, 0.0, kInf, &db_.mach);
      } else if (IsKeyword(key)) {
        ParseHeaderKey(*line);
      } else {
        double v = 0.0;
        if (ParseNumber(key, &v) != NumStatus::kNotNumber) {
          Fail(line->number, "unexpected value " + Quoted(key) + ": expected a keyword");
        }
        Fail(line->number, "unknown keyword " + Quoted(key));
      }
    }
    return Finish();
  }

 private:
  // Outcome of reading a list of values that may wrap over lines.
  struct ListResult {
    enum End { kComplete, kBeforeKeyword, kEndOfFile, kOverflow } end = kComplete;
    std::size_t got = 0;      // values read into the list
    std::size_t on_line = 0;  // kOverflow: values on the line that would not fit
  };

  [[noreturn]] void Fail(int line, const std::string& message) const {
    throw InputError(FileLoc{name_, line}, message);
  }

  const Line* Cur() const { return li_ < lines_.size() ? &lines_[li_] : nullptr; }

  // Words on the lines from the current one to the end: the most values a list can still get.
  std::size_t WordsAhead() const {
    std::size_t n = 0;
    for (std::size_t i = li_; i < lines_.size(); ++i) n += lines_[i].tokens.size();
    return n;
  }

  // Remembers where a keyword was first given; a second one is an error.
  void MarkSeen(const Line& line, const std::string& what, std::string_view key) {
    const auto [it, inserted] = first_line_.emplace(std::string(key), line.number);
    if (!inserted) {
      Fail(line.number, "duplicate " + what + " (first given on line " +
                            std::to_string(it->second) + ")");
    }
  }
  bool Seen(std::string_view key) const { return first_line_.count(std::string(key)) != 0; }

  double Value(const Line& line, std::string_view tok, const std::string& what) const {
    double v = 0.0;
    switch (ParseNumber(tok, &v)) {
      case NumStatus::kOk:
        return v;
      case NumStatus::kNonFinite:
        Fail(line.number, what + ": non-finite value " + Quoted(tok) + " (nan/inf are not allowed)");
      case NumStatus::kOutOfRange:
        Fail(line.number, what + ": value " + Quoted(tok) + " is out of the range of a double");
      case NumStatus::kNotNumber:
        break;
    }
    Fail(line.number, what + ": expected a number, got " + Quoted(tok));
  }

  void ParseMagic() {
    const Line* line = Cur();
    const std::string expected = "expected '" + std::string(kMagic) + " " +
                                 std::string(kVersionText) + "' as the first line";
    if (line == nullptr) Fail(num_lines_, "empty file: " + expected);
    if (line->tokens[0] != kMagic) {
      Fail(line->number, expected + ", got " + Quoted(Trim(line->content)) +
                             " (not a dtraj aero database?)");
    }
    if (line->tokens.size() != 2 || line->tokens[1] != kVersionText) {
      const std::string got = line->tokens.size() < 2 ? std::string("no version")
                                                      : "version " + Quoted(line->tokens[1]);
      Fail(line->number, "unsupported format version: " + expected + ", got " + got);
    }
    ++li_;
  }

  // Values on the keyword's own line, exactly n of them.
  std::vector<double> LineValues(const Line& line, std::size_t n) const {
    const std::string key(line.tokens[0]);
    if (line.tokens.size() != n + 1) {
      Fail(line.number, key + ": expected " + std::to_string(n) + (n == 1 ? " value" : " values") +
                            " on the line, got " + std::to_string(line.tokens.size() - 1));
    }
    std::vector<double> v;
    for (std::size_t i = 1; i <= n; ++i) v.push_back(Value(line, line.tokens[i], key));
    return v;
  }

  // Free text after the keyword, to the end of the line (or a '#').
  static std::string RestOfLine(const Line& line) {
    const std::string_view key = line.tokens[0];
    const std::size_t after = static_cast<std::size_t>(key.data() - line.content.data()) + key.size();
    return std::string(Trim(line.content.substr(after)));
  }

  // Free text of shape and provenance: no control bytes (tab aside). A lone
  // '\r' or a NUL inside a line would be kept by RestOfLine, but the writer
  // cannot hold a '\r' and `aero info` would print the bytes raw.
  std::string FreeText(const Line& line, const std::string& key) const {
    std::string s = RestOfLine(line);
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto c = static_cast<unsigned char>(s[i]);
      if ((c < 0x20 && c != '\t') || c == 0x7f) {
        char hex[8];
        std::snprintf(hex, sizeof hex, "0x%02x", c);
        Fail(line.number, key + ": expected printable text, found the control byte " + hex + " at character " +
                              std::to_string(i + 1));
      }
    }
    return s;
  }

  void ParseHeaderKey(const Line& line) {
    const std::string key(line.tokens[0]);
    MarkSeen(line, Quoted(key), key);
    if (key == "shape") {
      db_.shape = FreeText(line, "shape");
      if (db_.shape.empty()) Fail(line.number, "shape: expected a shape name");
    } else if (key == "provenance") {
      db_.provenance = FreeText(line, "provenance");
    } else if (key == "units") {
      if (line.tokens.size() != 2 || (line.tokens[1] != "SI" && line.tokens[1] != "US")) {
        Fail(line.number, "units: expected 'SI' (m, m^2) or 'US' (ft, ft^2), got " +
                              Quoted(RestOfLine(line)));
      }
      units_us_ = line.tokens[1] == "US";
    } else if (key == "approximate") {
      if (line.tokens.size() != 1) {
        Fail(line.number, "approximate: a flag, expected no value, got " + Quoted(line.tokens[1]));
      }
      db_.approximate = true;
    } else if (key == "ref_point") {
      const std::vector<double> p = LineValues(line, 3);
      ref_point_ = {p[0], p[1], p[2]};
    } else {  // ref_area, ref_length, rate_hat_max: one positive number
      const double v = LineValues(line, 1)[0];
      if (!(v > 0.0)) Fail(line.number, key + ": expected a value > 0, got " + Num(v));
      if (key == "ref_area") ref_area_ = v;
      if (key == "ref_length") ref_length_ = v;
      if (key == "rate_hat_max") db_.rate_hat_max = v;
    }
    ++li_;
  }

  // Reads `count` values into *out, starting at token `first_tok` of the
  // current line and continuing over the following lines. A list ends at a
  // line end: a line holding more values than the list still needs is an
  // overflow, so that line structure (one block per line or per few lines)
  // tells a short list from a long one. Leaves li_ after the last line used.
  ListResult ReadList(std::size_t count, std::size_t first_tok, const std::string& what,
                      std::vector<double>* out) {
    ListResult r;
    bool first = true;
    while (r.got < count) {
      const Line* line = Cur();
      if (line == nullptr) {
        r.end = ListResult::kEndOfFile;
        return r;
      }
      if (!first && IsKeyword(line->tokens[0])) {
        r.end = ListResult::kBeforeKeyword;
        return r;
      }
      const std::size_t start = first ? first_tok : 0;
      const std::size_t on_line = line->tokens.size() - start;
      if (r.got + on_line > count) {
        r.end = ListResult::kOverflow;
        r.on_line = on_line;
        return r;
      }
      for (std::size_t i = start; i < line->tokens.size(); ++i) {
        out->push_back(Value(*line, line->tokens[i], what));
      }
      r.got += on_line;
      ++li_;
      first = false;
    }
    return r;
  }

  // Values on the run of lines from the current one up to the next keyword
  // line: how many values a list that ran long actually had.
  std::size_t CountValuesAhead(std::size_t skip_tokens) const {
    std::size_t n = 0;
    for (std::size_t i = li_; i < lines_.size(); ++i) {
      if (i > li_ && IsKeyword(lines_[i].tokens[0])) break;
      n += lines_[i].tokens.size() - (i == li_ ? skip_tokens : 0);
    }
    return n;
  }

  bool NextLineIsValues() const {
    const Line* line = Cur();
    return line != nullptr && !IsKeyword(line->tokens[0]);
  }

  void ParseOrdinate(const Line& line, double lo_deg, double hi_deg, std::vector<double>* values) {
    const std::string key(line.tokens[0]);
    MarkSeen(line, Quoted(key), key);
    long long n = 0;
    if (line.tokens.size() >= 2) {
      const std::string_view t = line.tokens[1];
      const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), n);
      if (ec != std::errc() || ptr != t.data() + t.size()) n = 0;
    }
    if (n < 1 || n > kMaxOrdinateCount) {
      Fail(line.number, key + ": expected a count N (1 to " + std::to_string(kMaxOrdinateCount) +
                            ") followed by N values, got " +
                            (line.tokens.size() < 2 ? std::string("nothing") : Quoted(line.tokens[1])));
    }
    const std::size_t count = static_cast<std::size_t>(n);
    const std::string expected = key + ": expected " + std::to_string(count) + " values, got ";
    const ListResult r = ReadList(count, 2, key, values);
    switch (r.end) {
      case ListResult::kComplete:
        if (NextLineIsValues()) {
          Fail(line.number, expected + std::to_string(count + CountValuesAhead(0)));
        }
        break;
      case ListResult::kBeforeKeyword:
        Fail(line.number, expected + std::to_string(r.got));
      case ListResult::kEndOfFile:
        Fail(line.number, expected + std::to_string(r.got) + " (unexpected end of file)");
      case ListResult::kOverflow:
        Fail(line.number, expected + std::to_string(r.got + CountValuesAhead(li_ == LineIndex(line) ? 2 : 0)));
    }
    const bool is_mach = key == "mach";
    for (std::size_t i = 0; i < count; ++i) {
      const double v = (*values)[i];
      if (v < lo_deg || v > hi_deg) {
        Fail(line.number, key + ": value " + Num(v) +
                              (is_mach ? std::string(" is negative: Mach numbers must be >= 0")
                                       : " is outside the allowed range: " + key + " values must lie within [" +
                                             Num(lo_deg) + ", " + Num(hi_deg) + "]"));
      }
      if (i > 0 && !(v > (*values)[i - 1])) {
        Fail(line.number, key + ": values must be strictly increasing, but value " +
                              std::to_string(i + 1) + " (" + Num(v) + ") follows " +
                              Num((*values)[i - 1]));
      }
      // Two distinct degree values can round to one radian value; the
      // lookup needs distinct radians.
      if (!is_mach && i > 0 && !(v * kDegToRad > (*values)[i - 1] * kDegToRad)) {
        Fail(line.number, key + ": values must be strictly increasing in radians, but " + Num(v) +
                              " and " + Num((*values)[i - 1]) + " deg convert to the same angle");
      }
    }
  }

  std::size_t LineIndex(const Line& line) const {
    return static_cast<std::size_t>(&line - lines_.data());
  }

  std::string BlockLabel(std::size_t block) const {
    const std::size_t ib = block % beta_deg_.size();
    const std::size_t im = block / beta_deg_.size();
    return "beta = " + Num(beta_deg_[ib]) + " deg, Mach = " + Num(db_.mach[im]);
  }

  void ParseCoefficient(const Line& line, CoefficientData* c) {
    const std::string name(line.tokens[0]);
    MarkSeen(line, "coefficient " + name, name);
    c->present = true;
    if (line.tokens.size() >= 2 && line.tokens[1] == "constant") {
      if (line.tokens.size() != 3) {
        Fail(line.number, name + " constant: expected one value on the line, got " +
                              std::to_string(line.tokens.size() - 2));
      }
      c->constant = true;
      c->value = Value(line, line.tokens[2], name);
      ++li_;
      return;
    }
    if (line.tokens.size() < 2 || line.tokens[1] != "table") {
      Fail(line.number, name + ": expected 'constant VALUE' or 'table', got " +
                            (line.tokens.size() < 2 ? std::string("nothing") : Quoted(line.tokens[1])));
    }
    if (line.tokens.size() != 2) {
      Fail(line.number, name + " table: expected the end of the line (blocks start on the next line), got " +
                            Quoted(line.tokens[2]));
    }
    std::vector<std::string> missing;
    for (std::string_view k : kOrdinateKeys) {
      if (!Seen(k)) missing.emplace_back(k);
    }
    if (!missing.empty()) {
      Fail(line.number, name + " table: the ordinates alpha_deg, beta_deg and mach must come "
                               "before the first table (missing: " + JoinNames(missing) + ")");
    }
    ++li_;
    c->constant = false;
    c->value = 0.0;
    const std::size_t n_alpha = alpha_deg_.size();
    const std::size_t n_blocks = beta_deg_.size() * db_.mach.size();
    const std::string layout = std::to_string(n_blocks) + " blocks (n_mach x n_beta = " +
                               std::to_string(db_.mach.size()) + " x " +
                               std::to_string(beta_deg_.size()) + ") of " + std::to_string(n_alpha) +
                               " values";
    // the declared ordinates fix the table's size, but a damaged file may
    // declare more than it holds (2000 x 1000 x 2000 ordinates are 32 GB):
    // reserve no more than the values the rest of the file can give, and let
    // a short table end in its located error below
    c->table.reserve(std::min(n_alpha * n_blocks, WordsAhead()));
    for (std::size_t k = 0; k < n_blocks; ++k) {
      const Line* start = Cur();
      if (start == nullptr) {
        Fail(num_lines_, name + ": unexpected end of file after " + std::to_string(k) + " of " + layout +
                             "; the next block is for " + BlockLabel(k));
      }
      if (IsKeyword(start->tokens[0])) {
        Fail(start->number, name + ": table ends after " + std::to_string(k) + " of " + layout +
                                ", before " + Quoted(start->tokens[0]) + "; the next block is for " +
                                BlockLabel(k));
      }
      const int block_line = start->number;
      const std::string expected = name + ": expected " + std::to_string(n_alpha) + " values for " +
                                   BlockLabel(k) + ", got ";
      const ListResult r = ReadList(n_alpha, 0, name, &c->table);
      switch (r.end) {
        case ListResult::kComplete:
          break;
        case ListResult::kBeforeKeyword:
          Fail(block_line, expected + std::to_string(r.got));
        case ListResult::kEndOfFile:
          Fail(block_line, expected + std::to_string(r.got) + " (unexpected end of file)");
        case ListResult::kOverflow:
          // Which story fits the lines: a short block followed by a full
          // next block, one line that is too long, or a wrapped block that
          // runs past its end.
          if (r.got == 0) Fail(block_line, expected + std::to_string(r.on_line));
          if (r.on_line >= n_alpha) Fail(block_line, expected + std::to_string(r.got));
          Fail(block_line, expected + std::to_string(r.got + r.on_line) +
                               " (a block may wrap over lines, but must end at a line end)");
      }
    }
    if (NextLineIsValues()) {
      Fail(Cur()->number, name + ": more values after the last of " + layout);
    }
  }

  AeroDatabase Finish() {
    std::vector<std::string> missing;
    for (std::string_view k : {"shape", "provenance", "units", "ref_area", "ref_length", "ref_point",
                               "alpha_deg", "beta_deg", "mach"}) {
      if (!Seen(k)) missing.push_back(Quoted(k));
    }
    if (!missing.empty()) {
      Fail(0, std::string(missing.size() == 1 ? "missing required key " : "missing required keys ") +
                  JoinNames(missing));
    }
    for (std::size_t i = 0; i < kNStatic; ++i) {
      if (!db_.statics[i].present) missing.emplace_back(kStaticCoefNames[i]);
    }
    if (!missing.empty()) {
      Fail(0, std::string(missing.size() == 1 ? "missing required coefficient "
                                              : "missing required coefficients ") +
                  JoinNames(missing) + " (all six statics CX CY CZ Cl Cm Cn are required)");
    }
    // Lengths convert at the I/O boundary; the engine is SI throughout.
    const double to_m = units_us_ ? kFtToM : 1.0;
    const double to_m2 = units_us_ ? kFt2ToM2 : 1.0;
    db_.ref_area_m2 = ref_area_ * to_m2;
    db_.ref_length_m = ref_length_ * to_m;
    db_.p_Ref_B_m = {ref_point_.x * to_m, ref_point_.y * to_m, ref_point_.z * to_m};
    for (double d : alpha_deg_) db_.alpha_rad.push_back(d * kDegToRad);
    for (double d : beta_deg_) db_.beta_rad.push_back(d * kDegToRad);
    db_.source = name_;
    return std::move(db_);
  }

  std::string name_;
  std::vector<Line> lines_;
  int num_lines_ = 0;
  std::size_t li_ = 0;  // current line (index into lines_)
  std::map<std::string, int> first_line_;

  AeroDatabase db_;
  std::vector<double> alpha_deg_, beta_deg_;  // as read; radians are made at the end
  bool units_us_ = false;
  double ref_area_ = 0.0, ref_length_ = 0.0;  // in the file's units
  Vec3d ref_point_{0, 0, 0};
};

// --- writer -------------------------------------------------------------------

[[noreturn]] void Refuse(const std::string& why) {
  throw std::invalid_argument("WriteAeroDatabase: " + why);
}

void CheckText(const std::string& key, const std::string& s, bool allow_empty) {
  if (!allow_empty && s.empty()) Refuse(key + " is empty");
  if (s.find_first_of("#\n\r") != std::string::npos) {
    Refuse(key + " contains '#' or a line break, which the text format cannot hold: " + s);
  }
  if (std::string(Trim(s)) != s) Refuse(key + " has leading or trailing white space: '" + s + "'");
}

void CheckOrdinate(const std::string& key, const std::vector<double>& v, double lo, double hi,
                   bool degrees) {
  if (v.empty()) Refuse(key + " has no values");
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) Refuse(key + " has a non-finite value");
    if (i > 0 && !(v[i] > v[i - 1])) Refuse(key + " is not strictly increasing");
    double shown = v[i];
    if (degrees) {
      const std::string text = FormatDegrees(v[i]);
      std::from_chars(text.data(), text.data() + text.size(), shown);
    }
    if (shown < lo || shown > hi) Refuse(key + " value " + Num(shown) + " is outside [" + Num(lo) + ", " + Num(hi) + "]");
  }
}

void CheckCoefficient(const std::string& name, const CoefficientData& c, std::size_t num_nodes) {
  if (c.constant) {
    if (!std::isfinite(c.value)) Refuse(name + " is not finite");
    return;
  }
  if (c.table.size() != num_nodes) {
    Refuse(name + " table has " + std::to_string(c.table.size()) + " values, the grid has " +
           std::to_string(num_nodes) + " nodes");
  }
  for (double v : c.table) {
    if (!std::isfinite(v)) Refuse(name + " table has a non-finite value");
  }
}

void AppendValues(std::string* out, const std::vector<std::string>& texts) {
  for (std::size_t i = 0; i < texts.size(); ++i) {
    *out += (i % kValuesPerLine == 0) ? "  " : " ";
    *out += texts[i];
    if (i % kValuesPerLine == kValuesPerLine - 1 || i + 1 == texts.size()) *out += '\n';
  }
}

void AppendCoefficient(std::string* out, const AeroDatabase& db, const std::string& name,
                       const CoefficientData& c) {
  if (c.constant) {
    *out += name + " constant " + Num(c.value) + "\n";
    return;
  }
  *out += name + " table\n";
  const std::size_t n_alpha = db.alpha_rad.size();
  std::vector<std::string> texts(n_alpha);
  for (std::size_t im = 0; im < db.mach.size(); ++im) {
    for (std::size_t ib = 0; ib < db.beta_rad.size(); ++ib) {
      *out += "  # beta = " + FormatDegrees(db.beta_rad[ib]) + " deg, Mach = " + Num(db.mach[im]) + "\n";
      const std::size_t base = db.NodeIndex(0, ib, im);
      for (std::size_t ia = 0; ia < n_alpha; ++ia) texts[ia] = Num(c.table[base + ia]);
      AppendValues(out, texts);
    }
  }
}

// --- report -------------------------------------------------------------------

struct Range {
  double min = kInf, max = -kInf;
};
Range TableRange(const std::vector<double>& t) {
  Range r;
  for (double v : t) {
    r.min = std::min(r.min, v);
    r.max = std::max(r.max, v);
  }
  return r;
}

std::string DescribeCoefficient(const std::string& name, const CoefficientData& c) {
  std::string s = "  " + name + std::string(name.size() < 4 ? 4 - name.size() : 0, ' ');
  if (c.constant) return s + "constant  " + Short(c.value) + "\n";
  const Range r = TableRange(c.table);
  return s + "table     min " + Short(r.min) + "  max " + Short(r.max) + "\n";
}

}  // namespace

std::string FormatDegrees(double angle_rad) {
  if (!std::isfinite(angle_rad)) return Num(angle_rad);
  // The reader computes rad = deg * kDegToRad. That map is monotonic, so walk
  // from the naive inverse toward a degree value it sends exactly to
  // angle_rad; the naive inverse alone misses for about 5% of 0.1-deg grids.
  double deg = angle_rad * kRadToDeg;
  bool found = false;
  for (int i = 0; i < 64 && !found; ++i) {
    const double rad = deg * kDegToRad;
    found = SameBits(rad, angle_rad);
    if (!found) deg = std::nextafter(deg, rad < angle_rad ? kInf : -kInf);
  }
  if (!found) return Num(angle_rad * kRadToDeg);  // not a deg * kDegToRad value
  // Several neighbouring doubles may map to angle_rad; print the shortest,
  // so that "10" is written back as "10", not "10.000000000000002".
  std::string best = Num(deg);
  for (double dir : {-kInf, kInf}) {
    double d = std::nextafter(deg, dir);
    for (int i = 0; i < 8 && SameBits(d * kDegToRad, angle_rad); ++i) {
      std::string s = Num(d);
      if (s.size() < best.size()) best = std::move(s);
      d = std::nextafter(d, dir);
    }
  }
  return best;
}

AeroDatabase ParseAeroDatabase(std::string_view text, const std::string& name_for_messages) {
  return Parser(text, name_for_messages).Run();
}

AeroDatabase ReadAeroDatabase(const std::string& path) {
  return ParseAeroDatabase(ReadInputFile(path), path);
}

void WriteAeroDatabase(const AeroDatabase& db, std::ostream& os) {
  // Refuse what the reader would refuse, so a written file always reads back.
  CheckText("shape", db.shape, false);
  CheckText("provenance", db.provenance, true);
  if (!(db.ref_area_m2 > 0.0) || !std::isfinite(db.ref_area_m2)) Refuse("ref_area_m2 must be > 0 and finite");
  if (!(db.ref_length_m > 0.0) || !std::isfinite(db.ref_length_m)) Refuse("ref_length_m must be > 0 and finite");
  if (!std::isfinite(db.p_Ref_B_m.x) || !std::isfinite(db.p_Ref_B_m.y) || !std::isfinite(db.p_Ref_B_m.z)) {
    Refuse("reference point is not finite");
  }
  if (!(db.rate_hat_max > 0.0)) Refuse("rate_hat_max must be > 0");
  CheckOrdinate("alpha", db.alpha_rad, -180.0, 180.0, true);
  CheckOrdinate("beta", db.beta_rad, -90.0, 90.0, true);
  CheckOrdinate("mach", db.mach, 0.0, kInf, false);
  const std::size_t num_nodes = db.NumNodes();
  for (std::size_t i = 0; i < kNStatic; ++i) {
    if (!db.statics[i].present) Refuse(std::string("static coefficient ") + kStaticCoefNames[i] + " is not present");
    CheckCoefficient(kStaticCoefNames[i], db.statics[i], num_nodes);
  }
  for (std::size_t i = 0; i < kNDamping; ++i) {
    if (db.damping[i].present) CheckCoefficient(kDampingCoefNames[i], db.damping[i], num_nodes);
  }

  std::string out;
  out += std::string(kMagic) + " " + std::string(kVersionText) + "\n";
  out += "# dtraj aero coefficient database (format: docs/aero_format.md)\n";
  out += "# Angles in degrees. Table blocks hold n_alpha values each, alpha fastest,\n";
  out += "# then beta, then Mach.\n";
  out += "shape " + db.shape + "\n";
  out += db.provenance.empty() ? std::string("provenance\n") : "provenance " + db.provenance + "\n";
  if (db.approximate) out += "approximate\n";
  out += "units SI\n";
  out += "ref_area " + Num(db.ref_area_m2) + "\n";
  out += "ref_length " + Num(db.ref_length_m) + "\n";
  out += "ref_point " + Num(db.p_Ref_B_m.x) + " " + Num(db.p_Ref_B_m.y) + " " + Num(db.p_Ref_B_m.z) + "\n";
  if (std::isfinite(db.rate_hat_max)) out += "rate_hat_max " + Num(db.rate_hat_max) + "\n";

  std::vector<std::string> texts;
  auto ordinate = [&](const char* key, const std::vector<double>& v, bool degrees) {
    texts.clear();
    for (double x : v) texts.push_back(degrees ? FormatDegrees(x) : Num(x));
    out += std::string(key) + " " + std::to_string(v.size()) + "\n";
    AppendValues(&out, texts);
  };
  ordinate("alpha_deg", db.alpha_rad, true);
  ordinate("beta_deg", db.beta_rad, true);
  ordinate("mach", db.mach, false);
  for (std::size_t i = 0; i < kNStatic; ++i) {
    AppendCoefficient(&out, db, kStaticCoefNames[i], db.statics[i]);
  }
  for (std::size_t i = 0; i < kNDamping; ++i) {
    if (db.damping[i].present) AppendCoefficient(&out, db, kDampingCoefNames[i], db.damping[i]);
  }
  os << out;
}

void WriteAeroDatabaseFile(const AeroDatabase& db, const std::string& path) {
  std::ostringstream text;
  WriteAeroDatabase(db, text);  // before touching the disk: a refusal leaves no file
  WriteFileAtomically(path, [&](std::ostream& os) { os << text.str(); });
}

std::string DescribeAeroDatabase(const AeroDatabase& db) {
  std::string s;
  s += "shape         " + db.shape + "\n";
  s += "provenance    " + (db.provenance.empty() ? std::string("(none given)") : db.provenance) + "\n";
  s += std::string("approximate   ") + (db.approximate ? "yes (engineering estimate)" : "no") + "\n";
  s += "source        " + (db.source.empty() ? std::string("(built in memory)") : db.source) + "\n";
  s += "ref_area      " + Short(db.ref_area_m2) + " m^2\n";
  s += "ref_length    " + Short(db.ref_length_m) + " m\n";
  s += "ref_point     (" + Short(db.p_Ref_B_m.x) + ", " + Short(db.p_Ref_B_m.y) + ", " +
       Short(db.p_Ref_B_m.z) + ") m\n";
  s += "rate_hat_max  " + (std::isfinite(db.rate_hat_max) ? Short(db.rate_hat_max) : std::string("unlimited")) + "\n";
  auto ordinate = [&](const char* label, const std::vector<double>& v, bool degrees) {
    s += label;
    s += std::to_string(v.size()) + (v.size() == 1 ? " value" : " values");
    if (!v.empty()) {
      s += ", " + (degrees ? FormatDegrees(v.front()) : Num(v.front())) + " .. " +
           (degrees ? FormatDegrees(v.back()) : Num(v.back())) + (degrees ? " deg" : "");
    }
    s += "\n";
  };
  ordinate("alpha         ", db.alpha_rad, true);
  ordinate("beta          ", db.beta_rad, true);
  ordinate("mach          ", db.mach, false);
  s += "nodes         " + std::to_string(db.NumNodes()) + "\n";
  s += "static coefficients\n";
  for (std::size_t i = 0; i < kNStatic; ++i) {
    if (db.statics[i].present) {
      s += DescribeCoefficient(kStaticCoefNames[i], db.statics[i]);
    } else {
      s += std::string("  ") + kStaticCoefNames[i] + "  MISSING\n";
    }
  }
  s += "damping\n";
  bool any_damping = false;
  for (std::size_t i = 0; i < kNDamping; ++i) {
    if (db.damping[i].present) {
      s += DescribeCoefficient(kDampingCoefNames[i], db.damping[i]);
      any_damping = true;
    }
  }
  if (!any_damping) s += "  (none: damping terms are zero)\n";

  s += "checks\n";
  // Ordinate ends within a millionth of a degree of the limits count as the
  // limits: the kernel maps alpha into (-180, 180] and beta into [-90, 90].
  constexpr double kTolDeg = 1e-6;
  if (!db.alpha_rad.empty()) {
    const double lo = db.alpha_rad.front() * kRadToDeg, hi = db.alpha_rad.back() * kRadToDeg;
    const std::string range = FormatDegrees(db.alpha_rad.front()) + " .. " + FormatDegrees(db.alpha_rad.back());
    if (lo <= -180.0 + kTolDeg && hi >= 180.0 - kTolDeg) {
      s += "  PASS alpha covers the full circle (-180 .. 180 deg)\n";
    } else {
      s += "  WARN alpha covers " + range + " deg only, not the full circle (-180 .. 180 deg): "
           "lookups outside are out-of-table\n";
    }
  }
  if (!db.beta_rad.empty()) {
    const double lo = db.beta_rad.front() * kRadToDeg, hi = db.beta_rad.back() * kRadToDeg;
    const std::string range = FormatDegrees(db.beta_rad.front()) + " .. " + FormatDegrees(db.beta_rad.back());
    if (lo <= -90.0 + kTolDeg && hi >= 90.0 - kTolDeg) {
      s += "  PASS beta covers -90 .. 90 deg\n";
    } else {
      s += "  WARN beta covers " + range + " deg only, not -90 .. 90 deg: lookups outside are out-of-table\n";
    }
  }
  // At |beta| = 90 deg alpha is undefined (docs/conventions.md §6), so a table row
  // there must not vary with alpha. Largest spread over alpha, any Mach.
  constexpr double kAlphaIndependenceTol = 1e-9;
  bool any_pole = false;
  for (std::size_t ib = 0; ib < db.beta_rad.size(); ++ib) {
    if (std::fabs(std::fabs(db.beta_rad[ib] * kRadToDeg) - 90.0) > kTolDeg) continue;
    any_pole = true;
    double worst = 0.0;
    std::string detail;
    auto check = [&](const char* name, const CoefficientData& c) {
      if (!c.present || c.constant || c.table.size() != db.NumNodes()) return;
      double dev = 0.0;
      for (std::size_t im = 0; im < db.mach.size(); ++im) {
        const std::size_t base = db.NodeIndex(0, ib, im);
        const auto [lo, hi] = std::minmax_element(c.table.begin() + static_cast<std::ptrdiff_t>(base),
                                                  c.table.begin() + static_cast<std::ptrdiff_t>(base + db.alpha_rad.size()));
        dev = std::max(dev, *hi - *lo);
      }
      detail += std::string(detail.empty() ? "" : ", ") + name + " " + Short(dev);
      worst = std::max(worst, dev);
    };
    for (std::size_t i = 0; i < kNStatic; ++i) check(kStaticCoefNames[i], db.statics[i]);
    for (std::size_t i = 0; i < kNDamping; ++i) check(kDampingCoefNames[i], db.damping[i]);
    if (detail.empty()) detail = "all coefficients constant";
    s += std::string(worst <= kAlphaIndependenceTol ? "  PASS" : "  WARN") + " alpha-independence at beta = " +
         FormatDegrees(db.beta_rad[ib]) + " deg (max deviation across alpha: " + detail + ")" +
         (worst <= kAlphaIndependenceTol ? "" : "; docs/conventions.md §6 requires alpha-independent values there") +
         "\n";
  }
  if (!any_pole) s += "  SKIP alpha-independence: no beta = +-90 deg ordinate\n";
  // Clp, Cmq, Cnr damp (docs/physics.md §2.3); a positive value feeds rotation.
  for (int i : {kClp, kCmq, kCnr}) {
    const CoefficientData& c = db.damping[static_cast<std::size_t>(i)];
    if (!c.present) continue;
    const double max_value = c.constant ? c.value : TableRange(c.table).max;
    const std::string name = kDampingCoefNames[static_cast<std::size_t>(i)];
    if (max_value <= 0.0) {
      s += "  PASS " + name + " <= 0 (damping)\n";
    } else {
      s += "  WARN " + name + " > 0 somewhere (max " + Short(max_value) +
           "): damping derivatives should be negative\n";
    }
  }
  return s;
}

}  // namespace dtraj
