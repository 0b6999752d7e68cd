// Internals of the Plot3D reader (io/plot3d_reader.hpp), shared by its three
// sources: the byte and record layer and the grid layout detection of
// docs/field_formats.md §1.3 (plot3d_detect.cpp), the ASCII tokenizer (plot3d_ascii.cpp)
// and the readers (plot3d_reader.cpp). Not a public API.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "io/plot3d_reader.hpp"

namespace dtraj::plot3d {

using Bytes = std::vector<unsigned char>;

// The whole file, read in binary; throws InputError when it cannot be read.
Bytes ReadFileBytes(const std::string& path);

// Saturating 64-bit arithmetic for predicted sizes: never wraps, caps at kBig.
inline constexpr std::int64_t kBig = std::int64_t{1} << 62;
std::int64_t MulSat(std::int64_t a, std::int64_t b);
std::int64_t AddSat(std::int64_t a, std::int64_t b);

// "size 24 B, first 16 bytes: 01 00 00 00 ..."
std::string Evidence(const Bytes& bytes);
const char* OrderName(ByteOrder order);

// --- Fortran records -------------------------------------------------------

struct Segment {
  std::int64_t offset = 0, length = 0;  // data bytes in the file
};
// One logical record: one Fortran WRITE, possibly split into sub-records.
struct Record {
  std::int64_t lead_offset = 0;  // first leading marker
  std::int64_t end_offset = 0;   // one past the last trailing marker
  std::int64_t length = 0;       // logical length, sum of the segments
  std::vector<Segment> segs;
};

// Reads the record whose leading marker is at `offset`. m = 4 follows
// sub-record chains (negative leaders); m = 8 rejects negative leaders.
// Returns false with the reason in `why` when the bytes do not form a record.
bool ReadRecord(const Bytes& bytes, std::int64_t offset, ByteOrder order, int m, Record* rec, std::string* why);

struct Walk {
  std::vector<Record> records;
  bool closed = false;       // the chain ended exactly at the end of the file
  std::int64_t reached = 0;  // offset after the last good record
  std::string why;           // why the walk stopped, when not closed
};
// Walks the record chain from offset 0. Zero-length records stop the walk
// (Plot3D writes none), as does more than `max_records` records.
Walk WalkRecords(const Bytes& bytes, ByteOrder order, int m, std::size_t max_records);

// Reads int32 and reals in one byte order from a list of segments, gathering
// values that straddle segment (sub-record) boundaries.
class ByteCursor {
 public:
  ByteCursor(const Bytes& bytes, std::vector<Segment> segs, ByteOrder order, std::string path, std::string what);
  std::int32_t I32();
  std::int64_t I64();
  double Real(int real_bytes);
  std::int64_t remaining() const { return remaining_; }
  std::int64_t FileOffset() const;  // of the next byte to read
  [[noreturn]] void Fail(const std::string& msg) const;

 private:
  void Take(unsigned char* dst, int n);
  const Bytes& bytes_;
  std::vector<Segment> segs_;
  ByteOrder order_;
  std::string path_, what_;
  std::size_t seg_ = 0;
  std::int64_t in_seg_ = 0, remaining_ = 0;
};

std::int32_t DecodeI32(const unsigned char* p, ByteOrder order);
std::int64_t DecodeI64(const unsigned char* p, ByteOrder order);

// --- ASCII -----------------------------------------------------------------

// A token, or the value of an `r*v` repeat with its count.
struct Token {
  std::string_view text;
  std::int64_t repeat = 1;
  int line = 0;
};
// True if the first min(size, 4096) bytes are all Plot3D text characters.
bool LooksLikeText(const Bytes& bytes);
// Splits at whitespace and commas; `r*v` becomes one token with repeat r.
// Throws InputError (file and line) on a null value `r*`, a bad repeat count,
// a character outside the Plot3D set, or more than `max_values` values.
std::vector<Token> Tokenize(std::string_view text, const std::string& path, std::int64_t max_values);
std::int64_t CountValues(const std::vector<Token>& tokens);

// Strict parses of one token: the whole text must be the literal.
bool ParseIntLiteral(std::string_view text, std::int64_t* value);
bool ParseRealLiteral(std::string_view text, double* value);  // D/d exponents accepted

class TokenCursor {
 public:
  TokenCursor(const std::vector<Token>& tokens, std::string path)
      : tokens_(tokens), path_(std::move(path)), total_(CountValues(tokens)) {}
  std::int32_t I32();  // an integer literal in int32 range
  double Real(int real_bytes = 8);
  std::int64_t consumed() const { return consumed_; }
  std::int64_t left() const { return total_ - consumed_; }
  bool AtEnd() const { return tok_ >= tokens_.size(); }
  int Line() const;
  [[noreturn]] void Fail(const std::string& msg) const;

 private:
  const Token& Next(const char* what);
  const std::vector<Token>& tokens_;
  std::string path_;
  std::size_t tok_ = 0;
  std::int64_t used_ = 0;  // of the current token's repeat
  std::int64_t total_ = 0;
  std::int64_t consumed_ = 0;
};

// --- grids -----------------------------------------------------------------

struct Dims {
  int ni = 1, nj = 1, nk = 1;
  std::int64_t npts() const { return MulSat(MulSat(ni, nj), nk); }  // saturates: dims come from untrusted bytes
};

// Reads the grid (header and coordinates) in `layout` from a cursor that
// yields the values in file order (Fortran: the data of all records in
// order). Template over ByteCursor and TokenCursor.
template <class Cursor>
std::vector<StructuredBlock> ParseGrid(Cursor& c, const Plot3dLayout& layout);

struct DetectedGrid {
  Plot3dLayout layout;
  std::vector<StructuredBlock> blocks;
  std::vector<std::string> warnings;
};
// §1.3: the single layout that explains every byte, filtered by hints.
// Throws InputError with AMBIGUOUS / UNRECOGNISED and the evidence.
DetectedGrid DetectAndReadGrid(const std::string& path, const Bytes& bytes, const Plot3dHints& hints);

// The plausibility filter of §1.3 step 3; returns "" or the reason.
std::string Implausible(const std::vector<StructuredBlock>& blocks);

}  // namespace dtraj::plot3d
