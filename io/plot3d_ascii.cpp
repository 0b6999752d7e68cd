// The Plot3D ASCII tokenizer (docs/field_formats.md §1.2): whitespace and commas
// separate, `r*v` repeats, D exponents, and strict literals: a token that
// does not parse completely is an error, never a guess.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include "io/plot3d_detect.hpp"

namespace dtraj::plot3d {
namespace {

bool IsSeparator(char ch) { return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n' || ch == ','; }

bool IsTokenChar(char ch) {
  return (ch >= '0' && ch <= '9') || ch == '+' || ch == '-' || ch == '.' || ch == 'e' || ch == 'E' || ch == 'd' ||
         ch == 'D' || ch == '*';
}

}  // namespace

bool LooksLikeText(const Bytes& bytes) {
  const std::size_t n = std::min<std::size_t>(bytes.size(), 4096);
  if (n == 0) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const char ch = static_cast<char>(bytes[i]);
    if (!IsTokenChar(ch) && !IsSeparator(ch)) return false;
  }
  return true;
}

bool ParseIntLiteral(std::string_view text, std::int64_t* value) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty() || text.front() == '+') return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end;
}

bool ParseRealLiteral(std::string_view text, double* value) {
  // map D exponents to E in a copy; from_chars rejects a leading '+'
  std::string s(text);
  for (char& ch : s) {
    if (ch == 'd' || ch == 'D') ch = 'E';
    if (!IsTokenChar(ch) || ch == '*') return false;
  }
  std::size_t start = 0;
  if (!s.empty() && s[0] == '+') start = 1;
  if (start >= s.size() || (start == 1 && (s[1] == '+' || s[1] == '-'))) return false;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data() + start, end, *value, std::chars_format::general);
  return ec == std::errc() && ptr == end && std::isfinite(*value);
}

std::vector<Token> Tokenize(std::string_view text, const std::string& path, std::int64_t max_values) {
  std::vector<Token> tokens;
  std::int64_t total = 0;
  int line = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    const char ch = text[i];
    if (ch == '\n') ++line;
    if (IsSeparator(ch)) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < text.size() && !IsSeparator(text[j])) {
      if (!IsTokenChar(text[j])) {
        throw InputError({path, line}, "character 0x" + [&] {
          static const char* kHex = "0123456789abcdef";
          const auto b = static_cast<unsigned char>(text[j]);
          return std::string{kHex[b >> 4], kHex[b & 15]};
        }() + " is not part of a Plot3D ASCII number");
      }
      ++j;
    }
    Token t{text.substr(i, j - i), 1, line};
    const std::size_t star = t.text.find('*');
    if (star != std::string_view::npos) {
      std::int64_t r = 0;
      const std::string_view count = t.text.substr(0, star);
      const std::string_view value = t.text.substr(star + 1);
      if (!ParseIntLiteral(count, &r) || r < 1 || count.front() == '-' || count.front() == '+') {
        throw InputError({path, line}, "repeat '" + std::string(t.text) + "': the count before '*' must be a positive integer");
      }
      if (value.empty()) {
        throw InputError({path, line}, "null value '" + std::string(t.text) + "' (r* without a value) is not supported");
      }
      if (value.find('*') != std::string_view::npos) {
        throw InputError({path, line}, "repeat '" + std::string(t.text) + "' has more than one '*'");
      }
      t.text = value;
      t.repeat = r;
    }
    total = AddSat(total, t.repeat);
    if (total > max_values) {
      throw InputError({path, line}, "more than " + std::to_string(max_values) +
                                         " values after expanding r*v repeats; refusing to allocate");
    }
    tokens.push_back(t);
    i = j;
  }
  return tokens;
}

std::int64_t CountValues(const std::vector<Token>& tokens) {
  std::int64_t n = 0;
  for (const Token& t : tokens) n = AddSat(n, t.repeat);
  return n;
}

const Token& TokenCursor::Next(const char* what) {
  if (tok_ >= tokens_.size()) {
    Fail(std::string("file ends early: expected ") + what + " after " + std::to_string(consumed_) + " values");
  }
  const Token& t = tokens_[tok_];
  ++consumed_;
  if (++used_ >= t.repeat) {
    ++tok_;
    used_ = 0;
  }
  return t;
}

std::int32_t TokenCursor::I32() {
  const Token& t = Next("an integer");
  std::int64_t v = 0;
  if (!ParseIntLiteral(t.text, &v) || v < std::numeric_limits<std::int32_t>::min() ||
      v > std::numeric_limits<std::int32_t>::max()) {
    throw InputError({path_, t.line}, "value " + std::to_string(consumed_) + " '" + std::string(t.text) +
                                          "' is not an int32 literal");
  }
  return static_cast<std::int32_t>(v);
}

double TokenCursor::Real(int /*real_bytes*/) {
  const Token& t = Next("a real");
  double v = 0;
  if (!ParseRealLiteral(t.text, &v)) {
    throw InputError({path_, t.line}, "value " + std::to_string(consumed_) + " '" + std::string(t.text) +
                                          "' is not a complete real literal (fused or malformed field?)");
  }
  return v;
}

int TokenCursor::Line() const {
  if (tokens_.empty()) return 0;
  return tok_ < tokens_.size() ? tokens_[tok_].line : tokens_.back().line;
}

void TokenCursor::Fail(const std::string& msg) const { throw InputError({path_, Line()}, msg); }

}  // namespace dtraj::plot3d
