// Reading an input file whole, safely: every text reader (case TOML, aero
// databases, CSV tables, STL/OBJ meshes, expand configs) and the Plot3D file
// reader take their bytes through here, so that a device, FIFO or folder
// given as an input (/dev/zero, /dev/stdin, which may never end) is refused
// at once, and no file is read beyond a size bound.
#pragma once

#include <cstdint>
#include <string>

namespace dtraj {

// Largest input file read whole (4 GiB): far above any case, table or mesh
// dtraj is given, low enough that a wrong file is refused before it is read.
inline constexpr std::uint64_t kMaxInputFileBytes = std::uint64_t{1} << 32;

// The size of `path` in bytes, after checking that it is a regular file (a
// symbolic link to one is fine) of at most `max_bytes`. Throws InputError
// {path, 0} naming what it is otherwise.
std::uint64_t CheckedInputFileSize(const std::string& path, std::uint64_t max_bytes = kMaxInputFileBytes);

// The whole content of the regular file `path`, of at most `max_bytes`
// (CheckedInputFileSize); reads no more than the size it had when opened.
// Throws InputError {path, 0} on any failure.
std::string ReadInputFile(const std::string& path, std::uint64_t max_bytes = kMaxInputFileBytes);

}  // namespace dtraj
