// The byte and record layer of the Plot3D reader and the grid layout
// detection of docs/field_formats.md §1.3: enumerate every Fortran, C and ASCII layout,
// keep those that explain every byte, filter by the user's hints, and accept
// only a single survivor. Anything else is reported with the evidence.
#include "io/plot3d_detect.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <new>
#include <sstream>
#include <utility>

#include "io/input_file.hpp"

namespace dtraj::plot3d {
namespace {

constexpr std::int64_t kMaxGrids = 100000;            // §1.3 step 3
constexpr std::size_t kMaxRecords = std::size_t{1} << 22;  // far above any real PLANES file
constexpr double kMaxAbsCoordinate = 1e30;
constexpr std::int32_t kMaxAbsIblank = 1000000;

bool NativeIs(ByteOrder order) {
  return (order == ByteOrder::kLittle) == (std::endian::native == std::endian::little);
}

template <class T>
T Decode(const unsigned char* p, ByteOrder order) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (!NativeIs(order)) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

std::string Hex(const unsigned char* p, std::size_t n) {
  static const char* kHex = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && i % 4 == 0) s += ' ';
    s += kHex[p[i] >> 4];
    s += kHex[p[i] & 15];
  }
  return s;
}

}  // namespace

std::int64_t MulSat(std::int64_t a, std::int64_t b) {
  if (a <= 0 || b <= 0) return 0;  // sizes are never negative
  if (a > kBig / b) return kBig;
  return std::min(a * b, kBig);
}

std::int64_t AddSat(std::int64_t a, std::int64_t b) {
  if (a >= kBig - b) return kBig;
  return a + b;
}

const char* OrderName(ByteOrder order) { return order == ByteOrder::kLittle ? "little-endian" : "big-endian"; }

std::string Evidence(const Bytes& bytes) {
  const std::size_t n = std::min<std::size_t>(bytes.size(), 16);
  return "size " + std::to_string(bytes.size()) + " B, first " + std::to_string(n) +
         " bytes: " + (n > 0 ? Hex(bytes.data(), n) : std::string("(none)"));
}

Bytes ReadFileBytes(const std::string& path) {
  CheckedInputFileSize(path, std::numeric_limits<std::uint64_t>::max());  // a regular file (the grid may be large)
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0}, "cannot open the file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw InputError({path, 0}, "cannot determine the file size");
  in.seekg(0, std::ios::beg);
  Bytes bytes;
  try {
    bytes.resize(static_cast<std::size_t>(size));
  } catch (const std::bad_alloc&) {
    throw InputError({path, 0}, "file of " + std::to_string(size) + " B does not fit in memory");
  }
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size))) {
    throw InputError({path, 0}, "read error after " + std::to_string(in.gcount()) + " of " + std::to_string(size) + " B");
  }
  return bytes;
}

std::int32_t DecodeI32(const unsigned char* p, ByteOrder order) { return Decode<std::int32_t>(p, order); }
std::int64_t DecodeI64(const unsigned char* p, ByteOrder order) { return Decode<std::int64_t>(p, order); }

// --- Fortran records -------------------------------------------------------

bool ReadRecord(const Bytes& bytes, std::int64_t offset, ByteOrder order, int m, Record* rec, std::string* why) {
  const auto size = static_cast<std::int64_t>(bytes.size());
  *rec = Record{};
  rec->lead_offset = offset;
  std::int64_t at = offset;
  for (int sub = 0;; ++sub) {
    if (at + m > size) {
      *why = "leading marker at byte " + std::to_string(at) + " runs past the end";
      return false;
    }
    std::int64_t lead = m == 4 ? DecodeI32(bytes.data() + at, order) : DecodeI64(bytes.data() + at, order);
    bool more = false;
    if (lead < 0) {
      if (m == 8 || lead == std::numeric_limits<std::int32_t>::min()) {
        *why = "negative record length " + std::to_string(lead) + " at byte " + std::to_string(at);
        return false;
      }
      more = true;  // a sub-record chain continues after this one
      lead = -lead;
    }
    if (lead > size - at - 2 * m) {
      *why = "record length " + std::to_string(lead) + " at byte " + std::to_string(at) + " runs past the end (" +
             std::to_string(size) + " B)";
      return false;
    }
    const std::int64_t trail_at = at + m + lead;
    std::int64_t trail = m == 4 ? DecodeI32(bytes.data() + trail_at, order) : DecodeI64(bytes.data() + trail_at, order);
    if (m == 4 && trail < 0 && trail != std::numeric_limits<std::int32_t>::min()) trail = -trail;
    if (trail != lead) {
      *why = "trailing marker " + std::to_string(trail) + " at byte " + std::to_string(trail_at) +
             " does not match the leading " + std::to_string(lead) + " at byte " + std::to_string(at) +
             (sub > 0 ? " (sub-record " + std::to_string(sub) + ")" : std::string());
      return false;
    }
    rec->segs.push_back({at + m, lead});
    rec->length += lead;
    at = trail_at + m;
    if (!more) break;
  }
  rec->end_offset = at;
  return true;
}

Walk WalkRecords(const Bytes& bytes, ByteOrder order, int m, std::size_t max_records) {
  Walk w;
  const auto size = static_cast<std::int64_t>(bytes.size());
  std::int64_t at = 0;
  while (at < size) {
    Record rec;
    if (!ReadRecord(bytes, at, order, m, &rec, &w.why)) {
      w.why = "record " + std::to_string(w.records.size()) + ": " + w.why;
      return w;
    }
    if (rec.length == 0) {
      w.why = "record " + std::to_string(w.records.size()) + " at byte " + std::to_string(at) + " is empty";
      return w;
    }
    if (w.records.size() >= max_records) {
      w.why = "more than " + std::to_string(max_records) + " records";
      return w;
    }
    at = rec.end_offset;
    w.reached = at;
    w.records.push_back(std::move(rec));
  }
  w.closed = size > 0;
  return w;
}

ByteCursor::ByteCursor(const Bytes& bytes, std::vector<Segment> segs, ByteOrder order, std::string path,
                       std::string what)
    : bytes_(bytes), segs_(std::move(segs)), order_(order), path_(std::move(path)), what_(std::move(what)) {
  for (const Segment& s : segs_) remaining_ += s.length;
}

std::int64_t ByteCursor::FileOffset() const {
  std::size_t s = seg_;
  std::int64_t in = in_seg_;
  while (s < segs_.size() && in >= segs_[s].length) {
    ++s;
    in = 0;
  }
  if (s >= segs_.size()) return segs_.empty() ? 0 : segs_.back().offset + segs_.back().length;
  return segs_[s].offset + in;
}

void ByteCursor::Fail(const std::string& msg) const {
  throw InputError({path_, 0}, what_ + (what_.empty() ? "" : " ") + "at byte " + std::to_string(FileOffset()) + ": " + msg);
}

void ByteCursor::Take(unsigned char* dst, int n) {
  if (remaining_ < n) Fail("data ends early: " + std::to_string(n) + " more bytes needed, " + std::to_string(remaining_) + " left");
  for (int got = 0; got < n;) {
    while (in_seg_ >= segs_[seg_].length) {
      ++seg_;
      in_seg_ = 0;
    }
    const Segment& s = segs_[seg_];
    const auto chunk = static_cast<int>(std::min<std::int64_t>(n - got, s.length - in_seg_));
    std::memcpy(dst + got, bytes_.data() + s.offset + in_seg_, static_cast<std::size_t>(chunk));
    got += chunk;
    in_seg_ += chunk;
  }
  remaining_ -= n;
}

std::int32_t ByteCursor::I32() {
  unsigned char b[4];
  Take(b, 4);
  return Decode<std::int32_t>(b, order_);
}

std::int64_t ByteCursor::I64() {
  unsigned char b[8];
  Take(b, 8);
  return Decode<std::int64_t>(b, order_);
}

double ByteCursor::Real(int real_bytes) {
  unsigned char b[8];
  if (real_bytes == 4) {
    Take(b, 4);
    return static_cast<double>(Decode<float>(b, order_));
  }
  Take(b, 8);
  return Decode<double>(b, order_);
}

// --- grids -----------------------------------------------------------------

namespace {

std::int64_t ValuesLeft(const ByteCursor& c, int bytes_each) { return c.remaining() / bytes_each; }
std::int64_t ValuesLeft(const TokenCursor& c, int /*bytes_each*/) { return c.left(); }

template <class Cursor>
void ReadPlane(Cursor& c, int real_bytes, std::vector<double>* out, std::int64_t begin, std::int64_t n) {
  for (std::int64_t i = 0; i < n; ++i) (*out)[static_cast<std::size_t>(begin + i)] = c.Real(real_bytes);
}

}  // namespace

template <class Cursor>
std::vector<StructuredBlock> ParseGrid(Cursor& c, const Plot3dLayout& layout) {
  std::int64_t ngrid = 1;
  if (layout.multi) {
    ngrid = c.I32();
    if (ngrid < 1 || ngrid > kMaxGrids) c.Fail("ngrid " + std::to_string(ngrid) + " is not in [1, 100000]");
  }
  if (ValuesLeft(c, 4) < ngrid * layout.ndim) c.Fail("the dimensions record is short");
  std::vector<Dims> dims(static_cast<std::size_t>(ngrid));
  for (Dims& d : dims) {
    d.ni = c.I32();
    d.nj = c.I32();
    d.nk = layout.ndim == 3 ? c.I32() : 1;
    if (d.ni < 1 || d.nj < 1 || d.nk < 1) {
      c.Fail("grid dimensions " + std::to_string(d.ni) + " x " + std::to_string(d.nj) + " x " + std::to_string(d.nk) +
             " are not all >= 1");
    }
  }
  const int per_point_bytes = layout.ndim * layout.real_bytes + (layout.iblank ? 4 : 0);
  std::vector<StructuredBlock> blocks(dims.size());
  for (std::size_t g = 0; g < dims.size(); ++g) {
    const Dims& d = dims[g];
    const std::int64_t npts = d.npts();
    if (ValuesLeft(c, per_point_bytes) < npts) {
      c.Fail("block " + std::to_string(g) + " (" + std::to_string(d.ni) + " x " + std::to_string(d.nj) + " x " +
             std::to_string(d.nk) + ") needs more data than the file holds");
    }
    StructuredBlock& b = blocks[g];
    b.ni = d.ni;
    b.nj = d.nj;
    b.nk = d.nk;
    b.planar = layout.ndim == 2;
    const auto n = static_cast<std::size_t>(npts);
    std::vector<double> x(n), y(n), z(n, 0.0);
    if (layout.iblank) b.iblank.resize(n);
    const std::int64_t plane = layout.planes ? std::int64_t{d.ni} * d.nj : npts;
    for (std::int64_t begin = 0; begin < npts; begin += plane) {
      ReadPlane(c, layout.real_bytes, &x, begin, plane);
      ReadPlane(c, layout.real_bytes, &y, begin, plane);
      if (layout.ndim == 3) ReadPlane(c, layout.real_bytes, &z, begin, plane);
      if (layout.iblank) {
        for (std::int64_t i = 0; i < plane; ++i) b.iblank[static_cast<std::size_t>(begin + i)] = c.I32();
      }
    }
    b.p_W.resize(n);
    for (std::size_t i = 0; i < n; ++i) b.p_W[i] = {x[i], y[i], z[i]};
  }
  return blocks;
}

template std::vector<StructuredBlock> ParseGrid<ByteCursor>(ByteCursor&, const Plot3dLayout&);
template std::vector<StructuredBlock> ParseGrid<TokenCursor>(TokenCursor&, const Plot3dLayout&);

std::string Implausible(const std::vector<StructuredBlock>& blocks) {
  for (std::size_t g = 0; g < blocks.size(); ++g) {
    const StructuredBlock& b = blocks[g];
    for (std::size_t i = 0; i < b.p_W.size(); ++i) {
      const Vec3d& p = b.p_W[i];
      for (double v : {p.x, p.y, p.z}) {
        if (!std::isfinite(v) || std::abs(v) > kMaxAbsCoordinate) {
          std::ostringstream s;
          s << "block " << g << " point " << i << " has coordinate " << v;
          return s.str();
        }
      }
    }
    for (std::size_t i = 0; i < b.iblank.size(); ++i) {
      if (b.iblank[i] > kMaxAbsIblank || b.iblank[i] < -kMaxAbsIblank) {
        return "block " + std::to_string(g) + " point " + std::to_string(i) + " has iblank " + std::to_string(b.iblank[i]);
      }
    }
  }
  return "";
}

// --- detection -------------------------------------------------------------

namespace {

struct Candidate {
  Plot3dLayout layout;
  std::vector<Segment> data;  // Fortran: data segments of all records, in order
  std::vector<StructuredBlock> blocks;
  std::string implausible;
};

bool Matches(const Plot3dLayout& l, const Plot3dHints& h) {
  if (h.encoding && *h.encoding != l.encoding) return false;
  if (l.encoding != Plot3dEncoding::kAscii) {
    if (h.byte_order && *h.byte_order != l.byte_order) return false;
    if (h.real_bytes && *h.real_bytes != l.real_bytes) return false;
  }
  if (l.encoding == Plot3dEncoding::kFortran && h.marker_bytes && *h.marker_bytes != l.marker_bytes) return false;
  if (h.multi && *h.multi != l.multi) return false;
  if (h.ndim && *h.ndim != l.ndim) return false;
  if (h.iblank && *h.iblank != l.iblank) return false;
  if (h.planes && *h.planes != l.planes) return false;
  return true;
}

std::string HintsText(const Plot3dHints& h) {
  std::string s;
  auto add = [&](const std::string& t) { s += (s.empty() ? "" : ", ") + t; };
  if (h.encoding) add(*h.encoding == Plot3dEncoding::kFortran ? "Fortran" : *h.encoding == Plot3dEncoding::kC ? "C" : "ASCII");
  if (h.byte_order) add(OrderName(*h.byte_order));
  if (h.marker_bytes) add(std::to_string(*h.marker_bytes) + "-byte markers");
  if (h.multi) add(*h.multi ? "multi-grid" : "single-grid");
  if (h.ndim) add(std::to_string(*h.ndim) + "D");
  if (h.real_bytes) add(*h.real_bytes == 4 ? "float32" : "float64");
  if (h.iblank) add(*h.iblank ? "iblank" : "no iblank");
  if (h.planes) add(*h.planes ? "PLANES" : "WHOLE");
  return s;
}

std::string List(const std::vector<Candidate>& cands) {
  std::string s;
  for (const Candidate& c : cands) s += " [" + c.layout.Describe() + "]";
  return s;
}

std::vector<std::int32_t> RecordInts(const Bytes& bytes, const Record& rec, ByteOrder order, std::size_t max_ints) {
  ByteCursor c(bytes, rec.segs, order, "", "");
  std::vector<std::int32_t> v;
  while (c.remaining() >= 4 && v.size() < max_ints) v.push_back(c.I32());
  return v;
}

// per-point widths of WHOLE/PLANES records -> (real bytes, iblank)
bool WidthToLayout(std::int64_t b, int ndim, Plot3dLayout* l) {
  for (int p : {4, 8}) {
    for (int ib : {0, 1}) {
      if (b == ndim * p + 4 * ib) {
        l->real_bytes = p;
        l->iblank = ib == 1;
        return true;
      }
    }
  }
  return false;
}

// the Fortran layouts a closed record chain admits (§1.3 step 2)
void ClassifyChain(const Bytes& bytes, const Walk& w, ByteOrder order, int m, std::vector<Candidate>* out) {
  const std::vector<Record>& r = w.records;
  for (bool multi : {true, false}) {
    for (int ndim : {3, 2}) {
      std::size_t hdr = 0;
      std::vector<Dims> dims;
      if (multi) {
        if (r.size() < 2 || r[0].length != 4) continue;
        const std::int64_t ngrid = RecordInts(bytes, r[0], order, 1)[0];
        if (ngrid < 1 || ngrid > kMaxGrids || r[1].length != 4 * ndim * ngrid) continue;
        const auto ints = RecordInts(bytes, r[1], order, static_cast<std::size_t>(ndim * ngrid));
        for (std::int64_t g = 0; g < ngrid; ++g) {
          const auto at = static_cast<std::size_t>(g * ndim);
          dims.push_back({ints[at], ints[at + 1], ndim == 3 ? ints[at + 2] : 1});
        }
        hdr = 2;
      } else {
        if (r.empty() || r[0].length != 4 * ndim) continue;
        const auto ints = RecordInts(bytes, r[0], order, static_cast<std::size_t>(ndim));
        dims.push_back({ints[0], ints[1], ndim == 3 ? ints[2] : 1});
        hdr = 1;
      }
      bool ok = true;
      bool any_nk = false;
      std::int64_t planes = 0;
      for (const Dims& d : dims) {
        ok = ok && d.ni >= 1 && d.nj >= 1 && d.nk >= 1;
        any_nk = any_nk || d.nk > 1;
        planes = AddSat(planes, d.nk);
      }
      if (!ok) continue;
      const auto rest = static_cast<std::int64_t>(r.size() - hdr);
      for (bool pl : {false, true}) {
        if (pl && !any_nk) continue;  // with nk = 1 everywhere PLANES is WHOLE
        if (rest != (pl ? planes : static_cast<std::int64_t>(dims.size()))) continue;
        std::int64_t b = -1;
        std::size_t at = hdr;
        bool fits = true;
        for (const Dims& d : dims) {
          const std::int64_t n = pl ? std::int64_t{d.ni} * d.nj : d.npts();
          const int count = pl ? d.nk : 1;
          for (int k = 0; k < count && fits; ++k, ++at) {
            const std::int64_t len = r[at].length;
            if (b < 0) {
              if (len % n != 0) fits = false;
              b = len / n;
            }
            fits = fits && MulSat(n, b) == len;
          }
          if (!fits) break;
        }
        Candidate c;
        c.layout.encoding = Plot3dEncoding::kFortran;
        c.layout.byte_order = order;
        c.layout.marker_bytes = m;
        c.layout.multi = multi;
        c.layout.ndim = ndim;
        c.layout.planes = pl;
        if (!fits || !WidthToLayout(b, ndim, &c.layout)) continue;
        for (const Record& rec : r) {
          c.layout.subrecords = c.layout.subrecords || rec.segs.size() > 1;
          c.data.insert(c.data.end(), rec.segs.begin(), rec.segs.end());
        }
        out->push_back(std::move(c));
      }
    }
  }
}

std::string LengthsText(const Walk& w) {
  std::string s;
  for (std::size_t i = 0; i < w.records.size() && i < 6; ++i) s += (i ? ", " : "") + std::to_string(w.records[i].length);
  if (w.records.size() > 6) s += ", ... (" + std::to_string(w.records.size()) + " records)";
  return s;
}

// §1.3 step 3: C candidates whose predicted size equals the file size
void CCandidates(const std::string& path, const Bytes& bytes, std::vector<Candidate>* out) {
  const auto size = static_cast<std::int64_t>(bytes.size());
  for (ByteOrder order : {ByteOrder::kLittle, ByteOrder::kBig}) {
    for (bool multi : {true, false}) {
      for (int ndim : {3, 2}) {
        std::int64_t at = 0;
        std::int64_t ngrid = 1;
        if (multi) {
          if (size < 4) continue;
          ngrid = DecodeI32(bytes.data(), order);
          at = 4;
          if (ngrid < 1 || ngrid > kMaxGrids) continue;
        }
        if (at + 4 * ndim * ngrid > size) continue;
        std::vector<Dims> dims;
        bool ok = true;
        for (std::int64_t g = 0; g < ngrid && ok; ++g, at += 4 * ndim) {
          const unsigned char* p = bytes.data() + at;
          Dims d{DecodeI32(p, order), DecodeI32(p + 4, order), ndim == 3 ? DecodeI32(p + 8, order) : 1};
          ok = d.ni >= 1 && d.nj >= 1 && d.nk >= 1;
          dims.push_back(d);
        }
        if (!ok) continue;
        for (int p : {4, 8}) {
          for (bool ib : {false, true}) {
            std::int64_t predicted = at;
            for (const Dims& d : dims) {
              predicted = AddSat(predicted, MulSat(d.npts(), ndim * p + (ib ? 4 : 0)));
              if (predicted > size) break;
            }
            if (predicted != size) continue;
            Candidate c;
            c.layout.encoding = Plot3dEncoding::kC;
            c.layout.byte_order = order;
            c.layout.marker_bytes = 0;
            c.layout.multi = multi;
            c.layout.ndim = ndim;
            c.layout.real_bytes = p;
            c.layout.iblank = ib;
            c.data = {{0, size}};
            (void)path;
            out->push_back(std::move(c));
          }
        }
      }
    }
  }
}

// §1.3 step 1: ASCII candidates whose predicted token count is the actual one
void TextCandidates(const std::string& path, const std::vector<Token>& tokens, std::vector<Candidate>* out,
                    std::string* first_error) {
  const std::int64_t total = CountValues(tokens);
  for (bool multi : {true, false}) {
    for (int ndim : {3, 2}) {
      for (bool ib : {false, true}) {
        Plot3dLayout l;
        l.encoding = Plot3dEncoding::kAscii;
        l.marker_bytes = 0;
        l.multi = multi;
        l.ndim = ndim;
        l.real_bytes = 8;
        l.iblank = ib;
        // header: positive integer literals
        TokenCursor c(tokens, path);
        std::int64_t ngrid = 1;
        std::int64_t predicted = 0;
        try {
          if (multi) {
            ngrid = c.I32();
            if (ngrid < 1 || ngrid > kMaxGrids) continue;
          }
          if (total < ngrid * ndim) continue;
          predicted = (multi ? 1 : 0) + ngrid * ndim;
          bool ok = true;
          for (std::int64_t g = 0; g < ngrid && ok; ++g) {
            Dims d{c.I32(), c.I32(), ndim == 3 ? c.I32() : 1};
            ok = d.ni >= 1 && d.nj >= 1 && d.nk >= 1;
            predicted = AddSat(predicted, MulSat(d.npts(), ndim + (ib ? 1 : 0)));
          }
          if (!ok || predicted != total) continue;
        } catch (const InputError&) {
          continue;  // a header token that is not an integer literal
        }
        Candidate cand;
        cand.layout = l;
        try {
          TokenCursor body(tokens, path);
          cand.blocks = ParseGrid(body, l);
        } catch (const InputError& e) {
          if (first_error->empty()) *first_error = e.what();
          continue;
        }
        out->push_back(std::move(cand));
      }
    }
  }
}

[[noreturn]] void Unrecognised(const std::string& path, const Bytes& bytes, const std::string& detail) {
  throw InputError({path, 0}, "UNRECOGNISED Plot3D grid layout (" + Evidence(bytes) + "): " + detail);
}

}  // namespace

DetectedGrid DetectAndReadGrid(const std::string& path, const Bytes& bytes, const Plot3dHints& hints) {
  if (bytes.empty()) Unrecognised(path, bytes, "the file is empty");
  if (bytes[0] == '{') {
    throw InputError({path, 0}, "this is a Plot3D meta file (JSON, starts with '{'), not a grid; read it as a meta file");
  }
  const auto size = static_cast<std::int64_t>(bytes.size());
  std::vector<Candidate> all;
  std::string notes;

  const bool text = LooksLikeText(bytes);
  std::vector<Token> tokens;
  std::string text_error;
  if (text) {
    const std::string_view view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    tokens = Tokenize(view, path, AddSat(MulSat(16, size), 1000000));
    TextCandidates(path, tokens, &all, &text_error);
    notes = std::to_string(CountValues(tokens)) + " ASCII values fit no multi/single x 3D/2D x iblank layout";
  } else {
    std::int64_t best_reached = -1;
    for (ByteOrder order : {ByteOrder::kLittle, ByteOrder::kBig}) {
      for (int m : {4, 8}) {
        const Walk w = WalkRecords(bytes, order, m, kMaxRecords);
        const std::string name = std::string(OrderName(order)) + " " + std::to_string(m) + "-byte-marker";
        if (!w.closed) {
          if (w.reached > best_reached) {
            best_reached = w.reached;
            notes = "the best Fortran walk (" + name + ") got to byte " + std::to_string(w.reached) + " of " +
                    std::to_string(size) + " (" + w.why + ")";
          }
          continue;
        }
        const std::size_t before = all.size();
        ClassifyChain(bytes, w, order, m, &all);
        if (all.size() == before) {
          // 64-bit integer files: an 8-byte ngrid record with a plausible value
          const auto& r = w.records;
          if (r[0].length == 8) {
            ByteCursor c(bytes, r[0].segs, order, path, "");
            const std::int64_t ngrid = c.I64();
            if (ngrid >= 1 && ngrid <= kMaxGrids && r.size() >= 2 &&
                (r[1].length == 24 * ngrid || r[1].length == 16 * ngrid)) {
              throw InputError({path, 0}, "Plot3D files with 64-bit integers (-i8 builds) are unsupported: the " + name +
                                              " chain starts with an 8-byte ngrid record (ngrid = " + std::to_string(ngrid) +
                                              ")");
            }
          }
          best_reached = size;
          notes = "the " + name + " record chain closes (lengths " + LengthsText(w) + ") but fits no grid layout";
        }
      }
    }
    CCandidates(path, bytes, &all);
    notes += "; no C layout predicts " + std::to_string(size) + " B";
  }

  // filter by hints
  std::vector<Candidate> cands;
  for (Candidate& c : all) {
    if (Matches(c.layout, hints)) cands.push_back(std::move(c));
  }
  if (cands.empty()) {
    if (!text_error.empty()) notes += "; " + text_error;
    if (!all.empty()) {
      std::vector<Candidate> dropped(all.size());
      for (std::size_t i = 0; i < all.size(); ++i) dropped[i].layout = all[i].layout;
      Unrecognised(path, bytes, "no layout matches the hints (" + HintsText(hints) + "); layouts that fit:" + List(dropped));
    }
    Unrecognised(path, bytes, notes);
  }

  // a closed Fortran chain is structural proof
  std::vector<Candidate> fortran;
  for (Candidate& c : cands) {
    if (c.layout.encoding == Plot3dEncoding::kFortran) fortran.push_back(std::move(c));
  }
  if (!fortran.empty()) cands = std::move(fortran);
  const bool is_fortran = cands.front().layout.encoding == Plot3dEncoding::kFortran;
  if (is_fortran && cands.size() > 1) {
    throw InputError({path, 0}, "AMBIGUOUS Plot3D grid layout (" + Evidence(bytes) + "): " + std::to_string(cands.size()) +
                                    " Fortran layouts explain every byte:" + List(cands) + "; give hints to choose");
  }

  // parse the binary candidates (text ones are parsed already)
  for (Candidate& c : cands) {
    if (c.layout.encoding == Plot3dEncoding::kAscii) continue;
    ByteCursor cur(bytes, c.data, c.layout.byte_order, path, "");
    c.blocks = ParseGrid(cur, c.layout);
    if (cur.remaining() != 0) cur.Fail("unexplained trailing bytes");
  }
  DetectedGrid out;
  if (cands.size() > 1) {
    std::vector<Candidate> plausible;
    std::string dropped;
    for (Candidate& c : cands) {
      c.implausible = Implausible(c.blocks);
      if (c.implausible.empty()) {
        plausible.push_back(std::move(c));
      } else {
        dropped += " [" + c.layout.Describe() + ": " + c.implausible + "]";
      }
    }
    if (plausible.size() != 1) {
      std::vector<Candidate> listed;
      for (const Candidate& c : plausible) listed.push_back({c.layout, {}, {}, {}});
      throw InputError({path, 0}, "AMBIGUOUS Plot3D grid layout (" + Evidence(bytes) + "): " +
                                      std::to_string(plausible.size()) + " plausible layouts explain every byte:" +
                                      List(listed) + (dropped.empty() ? "" : "; dropped as implausible:" + dropped) +
                                      "; give hints (multi-grid, 2D, precision, iblank, byte order) to choose");
    }
    out.warnings.push_back("layout " + plausible.front().layout.Describe() + " chosen; dropped as implausible:" + dropped);
    cands = std::move(plausible);
  }
  out.layout = cands.front().layout;
  out.blocks = std::move(cands.front().blocks);
  return out;
}

}  // namespace dtraj::plot3d
