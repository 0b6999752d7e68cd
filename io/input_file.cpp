#include "io/input_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "io/input_error.hpp"

namespace dtraj {

std::uint64_t CheckedInputFileSize(const std::string& path, std::uint64_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    throw InputError(FileLoc{path, 0}, std::string("cannot open file: ") + std::strerror(err));
  }
  if (S_ISDIR(st.st_mode)) throw InputError(FileLoc{path, 0}, "is a folder, expected a file");
  if (!S_ISREG(st.st_mode)) {
    throw InputError(FileLoc{path, 0}, "is not a regular file (a device, FIFO or socket, which may never end); "
                                       "expected a file");
  }
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes) {
    throw InputError(FileLoc{path, 0}, "is " + std::to_string(size) + " bytes, more than the " +
                                           std::to_string(max_bytes) + " bytes an input file may have");
  }
  return size;
}

std::string ReadInputFile(const std::string& path, std::uint64_t max_bytes) {
  const std::uint64_t size = CheckedInputFileSize(path, max_bytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(FileLoc{path, 0}, std::string("cannot open the file for reading: ") + std::strerror(errno));
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (in.bad()) throw InputError(FileLoc{path, 0}, "read error");
  // a file that shrank while it was read ends where it ends
  text.resize(static_cast<std::size_t>(in.gcount()));
  return text;
}

}  // namespace dtraj
