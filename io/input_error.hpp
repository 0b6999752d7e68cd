// The one exception type for bad input files in dtraj. Every reader throws it
// at load time (kernels never throw: they set per-lane status codes), so callers can catch one
// type and show the user where the file is wrong and what was expected.
#pragma once

#include <stdexcept>
#include <string>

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

}  // namespace dtraj
