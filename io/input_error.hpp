// The one exception type for bad input files in dtraj. Every reader throws it
// at load time (kernels never throw: they set per-lane status codes), so callers can catch one
// type and show the user where the file is wrong and what was expected.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace dtraj {

// A place in an input file. line 0 means the file as a whole (e.g. a
// required key that is missing, or a file that cannot be opened).
struct FileLoc {
  std::string file;
  int line = 0;
};

class InputError : public std::runtime_error {
 public:
  // what() reads "FILE:LINE: message", or "FILE: message" when line is 0,
  // the form editors and compilers use, so a click jumps to the line.
  InputError(const FileLoc& loc, const std::string& what_expected)
      : std::runtime_error(Format(loc, what_expected)), loc_(loc) {}

  const FileLoc& loc() const { return loc_; }

 private:
  static std::string Format(const FileLoc& loc, const std::string& message) {
    // Appends only: GCC 12 at -O3 gives a false -Wrestrict on "..." + string&&.
    std::string s = loc.file;
    if (loc.line > 0) {
      s += ':';
      s += std::to_string(loc.line);
    }
    s += ": ";
    s += message;
    return s;
  }

  FileLoc loc_;
};

// `text` with every control byte (below 0x20, and DEL) written as \xNN, so
// that bytes from a file or a path can neither break a one-line message nor
// drive the terminal it is shown on. Other bytes (UTF-8 text) stay as they are.
inline std::string Printable(std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s;
  s.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      s += "\\x";
      s += kHex[u >> 4];
      s += kHex[u & 15];
    } else {
      s += c;
    }
  }
  return s;
}

// How a message quotes a piece of a bad file: 'TEXT', Printable, and cut
// after `max_bytes` bytes of the file's text (at a character boundary of
// UTF-8, "..." marking the cut), so that a binary blob or a huge field makes
// a short message.
inline std::string Quoted(std::string_view text, std::size_t max_bytes = 40) {
  bool cut = false;
  if (text.size() > max_bytes) {
    std::size_t n = max_bytes;
    while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) --n;  // not inside a UTF-8 character
    text = text.substr(0, n);
    cut = true;
  }
  std::string s = "'";  // appends only (GCC 12's false -Wrestrict, as above)
  s += Printable(text);
  s += cut ? "'..." : "'";
  return s;
}

}  // namespace dtraj
