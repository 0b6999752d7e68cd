// The schema side of the case reader (io/case_reader.cpp and the
// io/case_*.cpp readers of its sections): a Section is one TOML table with
// the keys it may hold; its accessors check each value's type and range and
// name the dotted key, the line and the value as the file writes it.
// Internal to io/.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "io/input_error.hpp"
#include "model/checks.hpp"
#include "model/scenario.hpp"

namespace dtraj::case_io {

inline std::string Num(double x) { return ShortestNum(x); }

// A name in double quotes (messages about keys and names).
inline std::string Quoted(std::string_view s) {
  std::string q = "\"";  // appends only: GCC 12 at -O3 gives a false -Wrestrict on "..." + string&&
  q += s;
  q += '"';
  return q;
}


inline std::string JoinQuoted(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + Quoted(n);
  return s;
}

inline std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

inline int LineOf(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

// The case file's path and text, by line: messages quote values as written.
struct CaseSource {
  std::string path;
  std::vector<std::string> lines;
  CaseSource(std::string p, std::string_view text) : path(std::move(p)) {
    for (std::size_t at = 0; at <= text.size();) {
      const std::size_t end = std::min(text.find('\n', at), text.size());
      lines.emplace_back(text.substr(at, end - at));
      at = end + 1;
    }
  }
};

// Longest value quoted in a message; longer ones are cut to this with "...".
inline constexpr std::size_t kShownChars = 40;

inline std::string Shortened(std::string s) {
  if (s.size() > kShownChars) s = s.substr(0, kShownChars - 3) + "...";
  return s;
}

// A string as a message quotes it: in double quotes, control bytes escaped, long ones cut.
inline std::string QuotedValue(std::string_view v) {
  std::string out;
  for (char ch : v) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  std::string q = "\"";  // appends only (GCC 12's false -Wrestrict, as above)
  q += Shortened(out);
  q += '"';
  return q;
}

// What the file holds at `n`, for "expected X, got ...": a number, boolean or
// date as written (1e8 stays 1e8), a string quoted, an array as TOML prints
// it, shortened; a table by its kind.
inline std::string Got(const CaseSource& src, const toml::node& n) {
  if (n.is_table()) return "a table";
  if (const auto* str = n.as_string()) return QuotedValue(str->get());
  const toml::source_region& r = n.source();
  if (!n.is_array() && r.begin.line == r.end.line && r.begin.line >= 1 && r.begin.line <= src.lines.size() &&
      r.begin.column >= 1 && r.end.column > r.begin.column) {
    const std::string& line = src.lines[r.begin.line - 1];
    const std::size_t from = r.begin.column - 1, to = r.end.column - 1;
    if (to <= line.size()) return Shortened(line.substr(from, to - from));
  }
  std::ostringstream os;
  n.visit([&](const auto& v) { os << v; });
  return Shortened(os.str());
}

// A TOML number (integer or float) as a double, if it is one.
inline std::optional<double> AsDouble(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) return f->get();
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

// Products of inertia Ixy = int x y dm etc. enter the tensor negated.
inline void SetProducts(Mat3d* I, std::optional<double> ixy, std::optional<double> ixz, std::optional<double> iyz) {
  if (ixy) I->m[1] = I->m[3] = -*ixy;
  if (ixz) I->m[2] = I->m[6] = -*ixz;
  if (iyz) I->m[5] = I->m[7] = -*iyz;
}

// --- one TOML table ---------------------------------------------------------

// A table of the case with the keys it may hold. Construction rejects keys
// outside the list; the accessors check types and values.
class Section {
 public:
  Section(const CaseSource& src, const toml::table& t, std::string name, std::vector<std::string> allowed)
      : src_(src), file_(src.path), t_(t), name_(std::move(name)), allowed_(std::move(allowed)) {
    for (auto&& [k, v] : t_) {
      const std::string key(k.str());
      if (std::find(allowed_.begin(), allowed_.end(), key) == allowed_.end()) {
        const int line = k.source().begin.line > 0 ? static_cast<int>(k.source().begin.line) : LineOf(v);
        throw InputError(FileLoc{file_, line}, "unknown key " + Quoted(key) + " in " + Where() +
                                                   "; expected one of: " + Join(allowed_));
      }
    }
  }

  const std::string& name() const { return name_; }
  std::string Where() const { return name_.empty() ? std::string("the top level") : "[" + name_ + "]"; }
  std::string Key(std::string_view key) const {
    return name_.empty() ? std::string(key) : name_ + "." + std::string(key);
  }
  int TableLine() const { return LineOf(t_); }
  // Where `key` is (or the table, when absent) and its dotted name: for a
  // Scenario's origins, so that BuildModel's messages point here.
  Origin At(std::string_view key) const { return {FileLoc{file_, Line(key)}, Key(key)}; }
  Origin AtTable() const { return {FileLoc{file_, TableLine()}, Where()}; }
  bool Has(std::string_view key) const { return t_.get(key) != nullptr; }
  const toml::node* Get(std::string_view key) const { return t_.get(key); }

  int Line(std::string_view key) const {
    if (const toml::node* n = t_.get(key)) return LineOf(*n);
    return TableLine();
  }
  [[noreturn]] void Fail(std::string_view key, const std::string& message) const {
    throw InputError(FileLoc{file_, Line(key)}, Key(key) + ": " + message);
  }
  [[noreturn]] void FailTable(const std::string& message) const {
    // the top level is the file as a whole
    if (name_.empty()) throw InputError(FileLoc{file_, 0}, message);
    throw InputError(FileLoc{file_, TableLine()}, Where() + ": " + message);
  }
  void Forbid(std::string_view key, const std::string& why) const {
    if (Has(key)) Fail(key, why);
  }
  void Require(std::string_view key) const {
    if (!Has(key)) FailTable("missing required key " + Quoted(Key(key)));
  }

  std::optional<double> Number(std::string_view key) const {
    const toml::node* n = Get(key);
    if (!n) return std::nullopt;
    return NumberOf(*n, key, "a number");
  }
  double Number(std::string_view key, double def) const { return Number(key).value_or(def); }
  double Positive(std::string_view key, double def) const {
    const double v = Number(key, def);
    if (!(v > 0.0)) Fail(key, "expected a number > 0, got " + Num(v));
    return v;
  }
  double NonNegative(std::string_view key, double def) const {
    const double v = Number(key, def);
    if (!(v >= 0.0)) Fail(key, "expected a number >= 0, got " + Num(v));
    return v;
  }
  double RequiredPositive(std::string_view key) const {
    Require(key);
    return Positive(key, 0.0);
  }

  std::optional<long long> Integer(std::string_view key) const {
    const toml::node* n = Get(key);
    if (!n) return std::nullopt;
    if (const auto* i = n->as_integer()) return i->get();
    Fail(key, std::string("expected an integer, got ") + Shown(*n));
  }

  bool Bool(std::string_view key, bool def) const {
    const toml::node* n = Get(key);
    if (!n) return def;
    if (const auto* b = n->as_boolean()) return b->get();
    Fail(key, std::string("expected true or false, got ") + Shown(*n));
  }

  std::optional<std::string> String(std::string_view key) const {
    const toml::node* n = Get(key);
    if (!n) return std::nullopt;
    if (const auto* s = n->as_string()) return s->get();
    Fail(key, std::string("expected a string, got ") + Shown(*n));
  }

  // Index of the value among `choices`, or `def` when the key is absent.
  int Choice(std::string_view key, const std::vector<std::string>& choices, int def) const {
    const std::optional<std::string> s = String(key);
    if (!s) return def;
    for (std::size_t i = 0; i < choices.size(); ++i) {
      if (*s == choices[i]) return static_cast<int>(i);
    }
    Fail(key, "unknown value " + QuotedValue(*s) + "; expected one of " + JoinQuoted(choices));
  }

  std::optional<std::vector<double>> NumberArray(std::string_view key) const {
    const toml::node* n = Get(key);
    if (!n) return std::nullopt;
    const toml::array* a = n->as_array();
    if (!a) Fail(key, std::string("expected an array of numbers, got ") + Shown(*n));
    std::vector<double> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      out.push_back(NumberOf(*a->get(i), key, "a number", static_cast<int>(i) + 1));
    }
    return out;
  }

  std::optional<Vec3d> Vector3(std::string_view key, const char* what = "[x, y, z]") const {
    const std::optional<std::vector<double>> v = NumberArray(key);
    if (!v) return std::nullopt;
    if (v->size() != 3) {
      Fail(key, std::string("expected an array of 3 numbers ") + what + ", got " + std::to_string(v->size()) + ": " +
                    Shown(*Get(key)));
    }
    return Vec3d{(*v)[0], (*v)[1], (*v)[2]};
  }

  // `rows` arrays of 3 numbers, [[x, y, z], ...]; `expected` is the whole message of a wrong shape.
  std::optional<std::vector<Vec3d>> Vector3Rows(std::string_view key, std::size_t rows, const std::string& expected) const {
    const toml::node* n = Get(key);
    if (!n) return std::nullopt;
    const toml::array* a = n->as_array();
    if (!a || a->size() != rows) Fail(key, expected + ", got " + Shown(*n));
    std::vector<Vec3d> out;
    for (std::size_t i = 0; i < rows; ++i) {
      const toml::array* row = a->get(i)->as_array();
      if (!row || row->size() != 3) Fail(key, expected + ", got " + Shown(*n));
      double v[3];
      for (std::size_t j = 0; j < 3; ++j) v[j] = NumberOf(*row->get(j), key, "a number", static_cast<int>(3 * i + j + 1));
      out.push_back({v[0], v[1], v[2]});
    }
    return out;
  }

  const toml::table* Table(std::string_view key) const {
    const toml::node* n = Get(key);
    if (!n) return nullptr;
    if (const toml::table* t = n->as_table()) return t;
    Fail(key, std::string("expected a table, got ") + Shown(*n));
  }

  // A finite number at `n` (element `index` of the key's array when > 0).
  double NumberOf(const toml::node& n, std::string_view key, const char* what, int index = 0) const {
    const std::string elem = index > 0 ? " (element " + std::to_string(index) + ")" : "";
    const std::optional<double> v = AsDouble(n);
    if (!v) {
      throw InputError(FileLoc{file_, LineOf(n)},
                       Key(key) + elem + ": expected " + what + ", got " + Shown(n));
    }
    if (!std::isfinite(*v)) {
      throw InputError(FileLoc{file_, LineOf(n)},
                       Key(key) + elem + ": expected a finite number, got " + Num(*v));
    }
    return *v;
  }

  // the value at `n` as a message quotes it
  std::string Shown(const toml::node& n) const { return Got(src_, n); }

 private:
  const CaseSource& src_;
  const std::string& file_;
  const toml::table& t_;
  std::string name_;
  std::vector<std::string> allowed_;
};

}  // namespace dtraj::case_io
