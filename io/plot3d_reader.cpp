// Plot3D grid, Q (standard and OVERFLOW) and function files
// (docs/field_formats.md §1.2), the conversion of nondimensional Q to a dimensional gas state
// with its free-stream sanity check (§1.5), the ParaView meta file and the
// text of `dtraj field info`. Layout detection lives in plot3d_detect.cpp.
#include "io/plot3d_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "io/plot3d_detect.hpp"

namespace dtraj {

using plot3d::ByteCursor;
using plot3d::Bytes;
using plot3d::Record;
using plot3d::Segment;
using plot3d::TokenCursor;

std::string Plot3dLayout::Describe() const {
  std::string s;
  switch (encoding) {
    case Plot3dEncoding::kFortran:
      s = "Fortran unformatted, " + std::to_string(marker_bytes) + "-byte markers, " + plot3d::OrderName(byte_order);
      break;
    case Plot3dEncoding::kC:
      s = std::string("C binary, ") + plot3d::OrderName(byte_order);
      break;
    case Plot3dEncoding::kAscii:
      s = "ASCII";
      break;
  }
  s += multi ? ", multi-grid" : ", single-grid";
  s += ndim == 2 ? ", 2D" : ", 3D";
  if (encoding != Plot3dEncoding::kAscii) s += real_bytes == 8 ? ", float64" : ", float32";
  if (iblank) s += ", iblank";
  if (planes) s += ", PLANES";
  if (subrecords) s += ", sub-records";
  return s;
}

namespace {

constexpr double kFreeStreamRelTol = 0.05;   // q1 and p* medians on the outer faces or in the user's box
constexpr double kFreeStreamSpeedTol = 0.10;  // |V*| median: boundary layers and wakes touch the faces
constexpr double kMachMismatchTol = 0.01;     // user M vs header M (§1.5)

std::string Fmt(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

// The span of some values (non-finite ones skipped), as [lo, hi] in messages.
struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  std::string Text() const {
    if (!(lo <= hi)) return "(no valid points)";
    std::ostringstream s;
    s << std::setprecision(6) << '[' << lo << ", " << hi << ']';
    return s.str();
  }
};

std::string DimsText(int ni, int nj, int nk) {
  return std::to_string(ni) + " x " + std::to_string(nj) + " x " + std::to_string(nk);
}

std::int64_t Npts(const StructuredBlock& b) { return std::int64_t{b.ni} * b.nj * b.nk; }

// --- shared record helpers ---------------------------------------------------

class RecordWalker {
 public:
  RecordWalker(const std::string& path, const Bytes& bytes, const Plot3dLayout& l)
      : path_(path), bytes_(bytes), order_(l.byte_order), m_(l.marker_bytes) {}

  Record Next(const std::string& what) {
    Record rec;
    std::string why;
    if (!plot3d::ReadRecord(bytes_, at_, order_, m_, &rec, &why)) {
      throw InputError({path_, 0}, "record " + std::to_string(count_) + " (" + what + ") at byte " + std::to_string(at_) +
                                       ": " + why + (at_ >= static_cast<std::int64_t>(bytes_.size()) ? " (file truncated?)" : ""));
    }
    at_ = rec.end_offset;
    ++count_;
    return rec;
  }
  ByteCursor Cursor(const Record& rec, const std::string& what) const {
    return ByteCursor(bytes_, rec.segs, order_, path_, "record " + std::to_string(count_ - 1) + " (" + what + ")");
  }
  [[noreturn]] void Fail(const Record& rec, const std::string& what, const std::string& msg) const {
    throw InputError({path_, 0}, "record " + std::to_string(count_ - 1) + " (" + what + ") at byte " +
                                     std::to_string(rec.lead_offset) + ", length " + std::to_string(rec.length) + ": " + msg);
  }
  std::int64_t at() const { return at_; }

 private:
  const std::string& path_;
  const Bytes& bytes_;
  ByteOrder order_;
  int m_;
  std::int64_t at_ = 0;
  int count_ = 0;
};

void TrailingWarning(const Bytes& bytes, std::int64_t used, std::vector<std::string>* warnings) {
  const auto size = static_cast<std::int64_t>(bytes.size());
  if (used >= size) return;
  const bool zeros = std::all_of(bytes.begin() + used, bytes.end(), [](unsigned char b) { return b == 0; });
  warnings->push_back(std::to_string(size - used) + " trailing " + (zeros ? "zero " : "") + "bytes after the last block (from byte " +
                      std::to_string(used) + ") ignored as padding");
}

// ngrid and dims read from a cursor must be the grid's; `extra` = per-block
// ints after the dims (function files: nvar)
template <class Cursor>
std::vector<int> CheckHeader(Cursor& c, const Plot3dGrid& grid, const std::string& path, bool extra_nvar) {
  const int ndim = grid.layout.ndim;
  if (grid.layout.multi) {
    const std::int32_t ngrid = c.I32();
    if (ngrid != static_cast<std::int32_t>(grid.blocks.size())) {
      throw InputError({path, 0}, "ngrid " + std::to_string(ngrid) + " does not match the grid's " +
                                      std::to_string(grid.blocks.size()) + " blocks (" + grid.path + ")");
    }
  }
  std::vector<int> nvars;
  for (std::size_t g = 0; g < grid.blocks.size(); ++g) {
    const StructuredBlock& b = grid.blocks[g];
    const int ni = c.I32(), nj = c.I32(), nk = ndim == 3 ? c.I32() : 1;
    if (ni != b.ni || nj != b.nj || nk != b.nk) {
      throw InputError({path, 0}, "block " + std::to_string(g) + ": dimensions " + DimsText(ni, nj, nk) +
                                      " do not match the grid's " + DimsText(b.ni, b.nj, b.nk) + " (" + grid.path + ")");
    }
    if (extra_nvar) {
      const int nvar = c.I32();
      if (nvar < 1) throw InputError({path, 0}, "block " + std::to_string(g) + ": nvar " + std::to_string(nvar) + " < 1");
      nvars.push_back(nvar);
    }
  }
  return nvars;
}

template <class Cursor>
void ReadValues(Cursor& c, int real_bytes, std::vector<double>* out, std::size_t begin, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) (*out)[begin + i] = c.Real(real_bytes);
}

template <class Cursor>
void ReadStandardHeader(Cursor& c, int real_bytes, Plot3dQBlock* q) {
  q->fsmach = c.Real(real_bytes);
  q->alpha_deg = c.Real(real_bytes);
  q->re = c.Real(real_bytes);
  q->time = c.Real(real_bytes);
}

void ReadOverflowHeader(ByteCursor& c, int real_bytes, int nqc, Plot3dQBlock* q) {
  ReadStandardHeader(c, real_bytes, q);  // REFMACH ALPHA REY TIME
  q->gaminf = c.Real(real_bytes);
  q->beta_deg = c.Real(real_bytes);
  q->tinf_R = c.Real(real_bytes);
  (void)c.I32();  // IGAM
  for (int i = 0; i < 3 + std::max(2, nqc); ++i) (void)c.Real(real_bytes);  // HTINF HT1 HT2 RGAS(:)
  q->overflow_fsmach = c.Real(real_bytes);
  (void)c.Real(real_bytes);  // TVREF
  (void)c.Real(real_bytes);  // DTVREF
}

// Fortran data records of one block: WHOLE = one record, PLANES = one per
// k-plane; returns the real width and sets nvar from the first record.
int ReadFortranData(RecordWalker& w, const StructuredBlock& b, bool planes, int real_bytes_or_0, int nvar_or_0,
                    int min_nvar, int* nvar_out, std::vector<double>* values, const std::string& what) {
  const std::int64_t npts = Npts(b);
  const std::int64_t per_rec = planes ? std::int64_t{b.ni} * b.nj : npts;
  const int nrec = planes ? b.nk : 1;
  int p = real_bytes_or_0, nvar = nvar_or_0;
  for (int k = 0; k < nrec; ++k) {
    const Record rec = w.Next(what);
    if (k == 0) {
      if (nvar == 0) {
        // nvar from the record, P known
        if (rec.length % (per_rec * p) != 0) w.Fail(rec, what, "length is not a multiple of npts x " + std::to_string(p) + " B");
        const std::int64_t nv = rec.length / (per_rec * p);
        if (nv < min_nvar || nv > 1000) w.Fail(rec, what, std::to_string(nv) + " variables (need >= " + std::to_string(min_nvar) + ")");
        nvar = static_cast<int>(nv);
      } else if (p == 0) {
        // P from the record, nvar known
        const std::int64_t denom = per_rec * nvar;
        if (rec.length % denom != 0 || (rec.length / denom != 4 && rec.length / denom != 8)) {
          w.Fail(rec, what, "length is not " + std::to_string(nvar) + " x npts x 4 or 8 B");
        }
        p = static_cast<int>(rec.length / denom);
      }
      values->assign(static_cast<std::size_t>(npts) * static_cast<std::size_t>(nvar), 0.0);
    }
    if (rec.length != per_rec * nvar * p) {
      w.Fail(rec, what, "expected " + std::to_string(per_rec * nvar * p) + " B (" + std::to_string(nvar) + " variables)");
    }
    ByteCursor c = w.Cursor(rec, what);
    for (int v = 0; v < nvar; ++v) {
      ReadValues(c, p, values, static_cast<std::size_t>(v * npts + k * per_rec), static_cast<std::size_t>(per_rec));
    }
  }
  *nvar_out = nvar;
  return p;
}

// --- Q files -------------------------------------------------------------

void ReadFortranQ(const std::string& path, const Bytes& bytes, const Plot3dGrid& grid, Plot3dSolution* sol) {
  RecordWalker w(path, bytes, grid.layout);
  const int ndim = grid.layout.ndim;
  const auto ng = static_cast<std::int64_t>(grid.blocks.size());
  if (grid.layout.multi) {
    const Record r = w.Next("ngrid");
    if (r.length != 4) w.Fail(r, "ngrid", "expected 4 B");
    ByteCursor c = w.Cursor(r, "ngrid");
    const std::int32_t n = c.I32();
    if (n != ng) w.Fail(r, "ngrid", "ngrid " + std::to_string(n) + " does not match the grid's " + std::to_string(ng) + " blocks");
  }
  const Record dims = w.Next("dimensions");
  if (dims.length == 4 * ndim * ng) {
    sol->overflow = false;
  } else if (dims.length == 4 * (ndim * ng + 2)) {
    sol->overflow = true;
  } else {
    w.Fail(dims, "dimensions", "expected " + std::to_string(4 * ndim * ng) + " B (standard) or " +
                                   std::to_string(4 * (ndim * ng + 2)) + " B (OVERFLOW) for " + std::to_string(ng) + " blocks");
  }
  {
    ByteCursor c = w.Cursor(dims, "dimensions");
    for (std::size_t g = 0; g < grid.blocks.size(); ++g) {
      const StructuredBlock& b = grid.blocks[g];
      const int ni = c.I32(), nj = c.I32(), nk = ndim == 3 ? c.I32() : 1;
      if (ni != b.ni || nj != b.nj || nk != b.nk) {
        w.Fail(dims, "dimensions", "block " + std::to_string(g) + ": " + DimsText(ni, nj, nk) + " does not match the grid's " +
                                       DimsText(b.ni, b.nj, b.nk));
      }
    }
    if (sol->overflow) {
      sol->nq = c.I32();
      sol->nqc = c.I32();
      if (sol->nq < ndim + 2 || sol->nqc < 0) w.Fail(dims, "dimensions", "OVERFLOW NQ " + std::to_string(sol->nq) + ", NQC " + std::to_string(sol->nqc));
    }
  }
  int first_p = 0;
  for (std::size_t g = 0; g < grid.blocks.size(); ++g) {
    const StructuredBlock& b = grid.blocks[g];
    Plot3dQBlock& q = sol->blocks[g];
    const std::string hw = "block " + std::to_string(g) + " header";
    const Record h = w.Next(hw);
    int p = 0;
    if (!sol->overflow) {
      if (h.length != 16 && h.length != 32) w.Fail(h, hw, "expected 16 B (float32) or 32 B (float64)");
      p = static_cast<int>(h.length / 4);
    } else {
      const int nreal = 13 + std::max(2, sol->nqc);
      if ((h.length - 4) % nreal != 0 || ((h.length - 4) / nreal != 4 && (h.length - 4) / nreal != 8)) {
        w.Fail(h, hw, "OVERFLOW header must be " + std::to_string(nreal) + " reals of 4 or 8 B plus 4 B");
      }
      p = static_cast<int>((h.length - 4) / nreal);
    }
    if (first_p != 0 && p != first_p) w.Fail(h, hw, "real width " + std::to_string(p) + " differs from block 0's " + std::to_string(first_p));
    first_p = p;
    ByteCursor hc = w.Cursor(h, hw);
    if (sol->overflow) {
      ReadOverflowHeader(hc, p, sol->nqc, &q);
    } else {
      ReadStandardHeader(hc, p, &q);
    }
    ReadFortranData(w, b, grid.layout.planes, p, 0, ndim + 2, &q.nvar, &q.q, "block " + std::to_string(g) + " q");
    if (!sol->overflow && q.nvar != ndim + 2) {
      sol->warnings.push_back("block " + std::to_string(g) + ": " + std::to_string(q.nvar) + " Q variables, expected " +
                              std::to_string(ndim + 2));
    }
  }
  sol->layout.real_bytes = first_p;
  TrailingWarning(bytes, w.at(), &sol->warnings);
}

bool PlausibleHeader(const Plot3dQBlock& q) {
  return std::isfinite(q.fsmach) && std::isfinite(q.alpha_deg) && std::isfinite(q.re) && std::isfinite(q.time) &&
         q.fsmach >= 0 && q.fsmach < 100 && std::abs(q.alpha_deg) <= 360 && q.re >= 0;
}

template <class Cursor>
void ReadQBlocks(Cursor& c, const Plot3dGrid& grid, int p, Plot3dSolution* sol) {
  const int nvar = grid.layout.ndim + 2;
  for (std::size_t g = 0; g < grid.blocks.size(); ++g) {
    Plot3dQBlock& q = sol->blocks[g];
    ReadStandardHeader(c, p, &q);
    q.nvar = nvar;
    const std::size_t n = q.num_points();
    q.q.assign(n * static_cast<std::size_t>(nvar), 0.0);
    ReadValues(c, p, &q.q, 0, q.q.size());
  }
}

void ReadCQ(const std::string& path, const Bytes& bytes, const Plot3dGrid& grid, Plot3dSolution* sol) {
  const int ndim = grid.layout.ndim;
  const auto size = static_cast<std::int64_t>(bytes.size());
  const std::int64_t hdr = (grid.layout.multi ? 4 : 0) + 4 * ndim * static_cast<std::int64_t>(grid.blocks.size());
  if (size < hdr) throw InputError({path, 0}, "file of " + std::to_string(size) + " B is shorter than its " + std::to_string(hdr) + "-byte header (truncated?)");
  {
    ByteCursor c(bytes, {{0, hdr}}, grid.layout.byte_order, path, "header");
    CheckHeader(c, grid, path, false);
  }
  const int nvar = ndim + 2;
  auto predict = [&](int p) {
    std::int64_t s = hdr;
    for (const StructuredBlock& b : grid.blocks) s = plot3d::AddSat(s, plot3d::AddSat(4 * p, plot3d::MulSat(Npts(b), nvar * p)));
    return s;
  };
  std::vector<int> exact, padded;
  for (int p : {4, 8}) {
    const std::int64_t s = predict(p);
    if (s == size) {
      exact.push_back(p);
    } else if (s < size) {
      // a plausible header and q1 > 0 in block 0, the excess being padding
      try {
        ByteCursor c(bytes, {{hdr, s - hdr}}, grid.layout.byte_order, path, "");
        Plot3dQBlock q;
        ReadStandardHeader(c, p, &q);
        bool ok = PlausibleHeader(q);
        for (std::int64_t i = 0; i < Npts(grid.blocks[0]) && ok; ++i) {
          const double q1 = c.Real(p);
          ok = std::isfinite(q1) && q1 > 0;
        }
        if (ok) padded.push_back(p);
      } catch (const InputError&) {
      }
    }
  }
  int p = 0;
  if (exact.size() == 1) {
    p = exact[0];
  } else if (exact.empty() && padded.size() == 1) {
    p = padded[0];
  } else {
    throw InputError({path, 0}, "size " + std::to_string(size) + " B fits " +
                                    (exact.size() > 1 ? std::string("both") : padded.size() > 1 ? "both padded" : "neither") +
                                    " C Q layout for this grid: float32 predicts " + std::to_string(predict(4)) +
                                    " B, float64 " + std::to_string(predict(8)) + " B" +
                                    (exact.empty() && padded.empty() && size < std::max(predict(4), predict(8)) ? " (truncated?)" : ""));
  }
  ByteCursor c(bytes, {{hdr, predict(p) - hdr}}, grid.layout.byte_order, path, "");
  ReadQBlocks(c, grid, p, sol);
  sol->layout.real_bytes = p;
  TrailingWarning(bytes, predict(p), &sol->warnings);
}

std::vector<plot3d::Token> Tokens(const std::string& path, const Bytes& bytes) {
  if (!plot3d::LooksLikeText(bytes)) {
    throw InputError({path, 0}, "the grid is ASCII but this file is not Plot3D text (" + plot3d::Evidence(bytes) + ")");
  }
  const std::string_view view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  return plot3d::Tokenize(view, path, plot3d::AddSat(plot3d::MulSat(16, static_cast<std::int64_t>(bytes.size())), 1000000));
}

void ReadAsciiQ(const std::string& path, const Bytes& bytes, const Plot3dGrid& grid, Plot3dSolution* sol) {
  const std::vector<plot3d::Token> tokens = Tokens(path, bytes);
  TokenCursor c(tokens, path);
  CheckHeader(c, grid, path, false);
  std::int64_t need = 0;
  for (const StructuredBlock& b : grid.blocks) need = plot3d::AddSat(need, 4 + Npts(b) * (grid.layout.ndim + 2));
  if (c.left() < need) c.Fail("file ends early: " + std::to_string(c.left()) + " values after the header, " + std::to_string(need) + " needed");
  ReadQBlocks(c, grid, 8, sol);
  if (c.left() > 0) sol->warnings.push_back(std::to_string(c.left()) + " extra values after the last block ignored");
  sol->layout.real_bytes = 8;
}

// Non-finite values of block `g` (variable-major, `nvar` variables over the
// grid block's points): at a point the grid blanks (iblank 0, never served)
// they are counted and the count returned; anywhere else they are an error
// naming the file, the block, the count of each variable (q1 or f1 ...) and
// the first point, rather than a NaN that ends every lane meeting it or that
// the conversion takes for a normalisation fault.
std::int64_t CheckFinite(const std::string& path, std::size_t g, const StructuredBlock& grid_block,
                         const std::vector<double>& values, int nvar, char name) {
  const std::size_t n = grid_block.p_W.size();
  std::int64_t blanked = 0, total = 0;
  std::size_t first = 0;
  std::string counts;
  for (int v = 0; v < nvar; ++v) {
    std::int64_t nan = 0, inf = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = values[static_cast<std::size_t>(v) * n + i];
      if (std::isfinite(x)) continue;
      if (!grid_block.iblank.empty() && grid_block.iblank[i] == 0) {
        ++blanked;
        continue;
      }
      if (total++ == 0 || i < first) first = i;
      ++(std::isnan(x) ? nan : inf);
    }
    if (nan + inf == 0) continue;
    counts += (counts.empty() ? "" : "; ") + std::string(1, name) + std::to_string(v + 1) + ":";
    if (nan > 0) counts += " " + std::to_string(nan) + " NaN";
    if (inf > 0) counts += std::string(nan > 0 ? "," : "") + " " + std::to_string(inf) + " infinite";
  }
  if (total > 0) {
    const auto ii = static_cast<std::int64_t>(first);
    const std::int64_t ni = grid_block.ni, nj = grid_block.nj;
    throw InputError({path, 0}, "block " + std::to_string(g) + ": " + std::to_string(total) +
                                    " non-finite values at points the grid does not blank (" + counts +
                                    "), the first at point " + std::to_string(first) + " (i, j, k = " +
                                    std::to_string(ii % ni) + ", " + std::to_string(ii / ni % nj) + ", " +
                                    std::to_string(ii / ni / nj) + "): expected finite solution values");
  }
  return blanked;
}

}  // namespace

// --- grid ---------------------------------------------------------------------

Plot3dGrid ReadPlot3dGrid(const std::string& path, const Plot3dHints& hints) {
  const Bytes bytes = plot3d::ReadFileBytes(path);
  plot3d::DetectedGrid d = plot3d::DetectAndReadGrid(path, bytes, hints);
  Plot3dGrid grid{path, d.layout, std::move(d.blocks), std::move(d.warnings)};
  for (std::size_t g = 0; g < grid.blocks.size(); ++g) {
    const StructuredBlock& b = grid.blocks[g];
    for (std::size_t i = 0; i < b.p_W.size(); ++i) {
      const Vec3d& p = b.p_W[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        const auto ii = static_cast<std::int64_t>(i);
        throw InputError({path, 0}, "block " + std::to_string(g) + " point " + std::to_string(i) + " (i, j, k = " +
                                        std::to_string(ii % b.ni) + ", " + std::to_string(ii / b.ni % b.nj) + ", " +
                                        std::to_string(ii / b.ni / b.nj) + "): non-finite coordinate (" + Fmt(p.x) + ", " +
                                        Fmt(p.y) + ", " + Fmt(p.z) + ")");
      }
    }
    std::int64_t other = 0;
    std::int32_t first = 0;
    for (std::int32_t v : b.iblank) {
      if (v > 2) {
        if (other++ == 0) first = v;
      }
    }
    if (other > 0) {
      grid.warnings.push_back("block " + std::to_string(g) + ": " + std::to_string(other) +
                              " iblank values outside {1, 0, -n, 2} (first " + std::to_string(first) + "), treated as valid");
    }
  }
  return grid;
}

// --- solution -------------------------------------------------------------------

Plot3dSolution ReadPlot3dSolution(const std::string& path, const Plot3dGrid& grid) {
  const Bytes bytes = plot3d::ReadFileBytes(path);
  if (bytes.empty()) throw InputError({path, 0}, "the Q file is empty");
  Plot3dSolution sol;
  sol.path = path;
  sol.layout = grid.layout;
  sol.layout.iblank = false;
  sol.layout.subrecords = false;
  sol.ndim = grid.layout.ndim;
  sol.blocks.resize(grid.blocks.size());
  for (std::size_t g = 0; g < grid.blocks.size(); ++g) {
    sol.blocks[g].ni = grid.blocks[g].ni;
    sol.blocks[g].nj = grid.blocks[g].nj;
    sol.blocks[g].nk = grid.blocks[g].nk;
  }
  switch (grid.layout.encoding) {
    case Plot3dEncoding::kFortran:
      ReadFortranQ(path, bytes, grid, &sol);
      break;
    case Plot3dEncoding::kC:
      ReadCQ(path, bytes, grid, &sol);
      break;
    case Plot3dEncoding::kAscii:
      ReadAsciiQ(path, bytes, grid, &sol);
      break;
  }
  for (std::size_t g = 0; g < grid.blocks.size(); ++g) {
    Plot3dQBlock& b = sol.blocks[g];
    b.iblank = grid.blocks[g].iblank;
    b.nonfinite_blanked = CheckFinite(path, g, grid.blocks[g], b.q, b.nvar, 'q');
  }
  return sol;
}

// --- function files ---------------------------------------------------------

Plot3dFunction ReadPlot3dFunction(const std::string& path, const Plot3dGrid& grid) {
  const Bytes bytes = plot3d::ReadFileBytes(path);
  if (bytes.empty()) throw InputError({path, 0}, "the function file is empty");
  Plot3dFunction fun;
  fun.path = path;
  fun.layout = grid.layout;
  fun.layout.iblank = false;
  fun.layout.subrecords = false;
  fun.blocks.resize(grid.blocks.size());
  for (std::size_t g = 0; g < grid.blocks.size(); ++g) {
    fun.blocks[g].ni = grid.blocks[g].ni;
    fun.blocks[g].nj = grid.blocks[g].nj;
    fun.blocks[g].nk = grid.blocks[g].nk;
  }
  const int ndim = grid.layout.ndim;
  const auto ng = static_cast<std::int64_t>(grid.blocks.size());
  const std::int64_t dims_len = 4 * (ndim + 1) * ng;
  switch (grid.layout.encoding) {
    case Plot3dEncoding::kFortran: {
      RecordWalker w(path, bytes, grid.layout);
      std::vector<Segment> hdr;
      if (grid.layout.multi) {
        const Record r = w.Next("ngrid");
        if (r.length != 4) w.Fail(r, "ngrid", "expected 4 B");
        hdr.insert(hdr.end(), r.segs.begin(), r.segs.end());
      }
      const Record d = w.Next("dimensions");
      if (d.length != dims_len) w.Fail(d, "dimensions", "expected " + std::to_string(dims_len) + " B (ni, nj, nk, nvar per block)");
      hdr.insert(hdr.end(), d.segs.begin(), d.segs.end());
      ByteCursor hc(bytes, hdr, grid.layout.byte_order, path, "header");
      const std::vector<int> nvars = CheckHeader(hc, grid, path, true);
      int first_p = 0;
      for (std::size_t g = 0; g < grid.blocks.size(); ++g) {
        Plot3dFunctionBlock& f = fun.blocks[g];
        const int p = ReadFortranData(w, grid.blocks[g], grid.layout.planes, 0, nvars[g], 1, &f.nvar, &f.f,
                                      "block " + std::to_string(g) + " functions");
        if (first_p != 0 && p != first_p) throw InputError({path, 0}, "block " + std::to_string(g) + ": real width differs from block 0's");
        first_p = p;
      }
      fun.layout.real_bytes = first_p;
      TrailingWarning(bytes, w.at(), &fun.warnings);
      break;
    }
    case Plot3dEncoding::kC: {
      const auto size = static_cast<std::int64_t>(bytes.size());
      const std::int64_t hdr = (grid.layout.multi ? 4 : 0) + dims_len;
      if (size < hdr) throw InputError({path, 0}, "file of " + std::to_string(size) + " B is shorter than its header (truncated?)");
      ByteCursor hc(bytes, {{0, hdr}}, grid.layout.byte_order, path, "header");
      const std::vector<int> nvars = CheckHeader(hc, grid, path, true);
      auto predict = [&](int p) {
        std::int64_t s = hdr;
        for (std::size_t g = 0; g < grid.blocks.size(); ++g) s = plot3d::AddSat(s, plot3d::MulSat(Npts(grid.blocks[g]) * nvars[g], p));
        return s;
      };
      int p = predict(4) == size ? 4 : predict(8) == size ? 8 : 0;
      if (p == 0) {
        // padding: the one width whose values fit and are finite
        for (int cand : {8, 4}) {
          if (p == 0 && predict(cand) < size) {
            ByteCursor c(bytes, {{hdr, predict(cand) - hdr}}, grid.layout.byte_order, path, "");
            bool finite = true;
            while (c.remaining() > 0 && finite) finite = std::isfinite(c.Real(cand));
            if (finite) p = cand;
          }
        }
      }
      if (p == 0) {
        throw InputError({path, 0}, "size " + std::to_string(size) + " B fits no C function layout for this grid: float32 predicts " +
                                        std::to_string(predict(4)) + " B, float64 " + std::to_string(predict(8)) + " B");
      }
      ByteCursor c(bytes, {{hdr, predict(p) - hdr}}, grid.layout.byte_order, path, "");
      for (std::size_t g = 0; g < grid.blocks.size(); ++g) {
        Plot3dFunctionBlock& f = fun.blocks[g];
        f.nvar = nvars[g];
        f.f.assign(static_cast<std::size_t>(Npts(grid.blocks[g]) * f.nvar), 0.0);
        ReadValues(c, p, &f.f, 0, f.f.size());
      }
      fun.layout.real_bytes = p;
      TrailingWarning(bytes, predict(p), &fun.warnings);
      break;
    }
    case Plot3dEncoding::kAscii: {
      const std::vector<plot3d::Token> tokens = Tokens(path, bytes);
      TokenCursor c(tokens, path);
      const std::vector<int> nvars = CheckHeader(c, grid, path, true);
      std::int64_t need = 0;
      for (std::size_t g = 0; g < grid.blocks.size(); ++g) need = plot3d::AddSat(need, Npts(grid.blocks[g]) * nvars[g]);
      if (c.left() < need) c.Fail("file ends early: " + std::to_string(c.left()) + " values after the header, " + std::to_string(need) + " needed");
      for (std::size_t g = 0; g < grid.blocks.size(); ++g) {
        Plot3dFunctionBlock& f = fun.blocks[g];
        f.nvar = nvars[g];
        f.f.assign(static_cast<std::size_t>(Npts(grid.blocks[g]) * f.nvar), 0.0);
        ReadValues(c, 8, &f.f, 0, f.f.size());
      }
      if (c.left() > 0) fun.warnings.push_back(std::to_string(c.left()) + " extra values after the last block ignored");
      fun.layout.real_bytes = 8;
      break;
    }
  }
  for (std::size_t g = 0; g < grid.blocks.size(); ++g) {
    Plot3dFunctionBlock& b = fun.blocks[g];
    b.nonfinite_blanked = CheckFinite(path, g, grid.blocks[g], b.f, b.nvar, 'f');
  }
  return fun;
}

// --- conversion -----------------------------------------------------------------

double HeaderMach(const Plot3dQBlock& b) {
  if (std::isfinite(b.overflow_fsmach) && b.overflow_fsmach != 0) return b.overflow_fsmach;
  return b.fsmach;
}

namespace {

struct PointQ {
  double q1, vx, vy, vz, pstar, gamma;
};

// nondimensional state at one point (§1.5); 2D files have q = (ρ, ρu, ρv, e0)
PointQ PointAt(const Plot3dSolution& s, const Plot3dQBlock& b, std::size_t i, double gamma) {
  const std::size_t n = b.num_points();
  const bool two_d = s.ndim == 2;
  const double q1 = b.q[i];
  const double m1 = b.q[n + i], m2 = b.q[2 * n + i], m3 = two_d ? 0.0 : b.q[3 * n + i];
  const double e0 = b.q[(two_d ? 3 : 4) * n + i];
  const std::size_t gvar = two_d ? 4 : 5;
  const double g = s.overflow && b.nvar > static_cast<int>(gvar) ? b.q[gvar * n + i] : gamma;
  PointQ p{q1, m1 / q1, m2 / q1, m3 / q1, 0, g};
  p.pstar = (g - 1) * (e0 - 0.5 * q1 * (p.vx * p.vx + p.vy * p.vy + p.vz * p.vz));
  return p;
}

bool Valid(const Plot3dQBlock& b, std::size_t i) { return b.iblank.empty() || b.iblank[i] != 0; }

double Median(std::vector<double> v) {
  if (v.empty()) return kUnset;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

bool OnOuterFace(const Plot3dQBlock& b, bool planar, std::size_t idx) {
  const auto i = static_cast<int>(idx % static_cast<std::size_t>(b.ni));
  const auto j = static_cast<int>(idx / static_cast<std::size_t>(b.ni) % static_cast<std::size_t>(b.nj));
  const auto k = static_cast<int>(idx / (static_cast<std::size_t>(b.ni) * static_cast<std::size_t>(b.nj)));
  return i == 0 || i == b.ni - 1 || j == 0 || j == b.nj - 1 || (!planar && (k == 0 || k == b.nk - 1));
}

double UserOrHeaderMach(const Plot3dQBlock& b, const ReferenceState& ref) {
  if (std::isfinite(ref.mach_inf)) return ref.mach_inf;
  const double m = HeaderMach(b);
  return std::isfinite(m) && m > 0 ? m : kUnset;
}

double GammaInf(const Plot3dSolution& s, const Plot3dQBlock& b, const ReferenceState& ref) {
  return s.overflow && std::isfinite(b.gaminf) && b.gaminf > 1 ? b.gaminf : ref.gamma;
}

// §1.5: q1 <= 0 or p* <= 0 at valid points means the file is not PLOT3D-normalised.
struct Normalisation {
  std::int64_t bad = 0, valid = 0;
};

Normalisation CountUnnormalised(const Plot3dSolution& s, const Plot3dQBlock& b, double gamma) {
  Normalisation n;
  for (std::size_t i = 0; i < b.num_points(); ++i) {
    if (!Valid(b, i)) continue;
    ++n.valid;
    const PointQ p = PointAt(s, b, i, gamma);
    if (!(p.q1 > 0) || !(p.pstar > 0)) ++n.bad;
  }
  return n;
}

// The free stream of one block (§1.5): p* and |V*| there; NaN where unknown
// (U-infinity scaling, or the speed, without M-infinity).
struct FreeStreamValues {
  double pstar, speed;
};

FreeStreamValues FreeStreamOf(const Plot3dSolution& s, const Plot3dQBlock& b, const ReferenceState& ref) {
  const double gamma = GammaInf(s, b, ref), mach = UserOrHeaderMach(b, ref);
  if (ref.scaling == QScaling::kFreeStreamVelocity) return {std::isfinite(mach) ? 1 / (gamma * mach * mach) : kUnset, 1.0};
  return {1 / gamma, mach};
}

// The medians of one region (outer faces, or the user's box) against the free
// stream. p* and |V*| are kept as ratios to the free stream of their block,
// since the blocks a box pools may differ in gamma (OVERFLOW GAMINF) or header
// Mach; the messages quote the free stream of the first block sampled.
class FreeStreamMedians {
 public:
  FreeStreamMedians(std::string where, bool u_inf) : where_(std::move(where)), u_inf_(u_inf) {}

  void Add(const PointQ& p, const FreeStreamValues& fs) {
    q1_.push_back(p.q1);
    if (std::isfinite(fs.pstar)) {
      if (pstar_ratio_.empty()) quoted_.pstar = fs.pstar;
      pstar_ratio_.push_back(p.pstar / fs.pstar);
    }
    if (std::isfinite(fs.speed)) {
      if (speed_ratio_.empty()) quoted_.speed = fs.speed;
      speed_ratio_.push_back(std::sqrt(p.vx * p.vx + p.vy * p.vy + p.vz * p.vz) / fs.speed);
    }
  }
  std::size_t size() const { return q1_.size(); }

  // `region` names the samples in the messages, e.g. "outer-face".
  void Check(const std::string& region, std::vector<std::string>* out) const {
    if (q1_.empty()) return;
    const std::string head = where_ + region + " median ";
    auto check = [&](const std::vector<double>& ratios, double quoted, double tol, const char* what, const char* note) {
      if (ratios.empty()) return;
      const double ratio = Median(ratios);
      if (!(std::abs(ratio - 1) <= tol)) {
        out->push_back(head + what + " = " + Fmt(ratio * quoted) + ", expected about " + Fmt(quoted) + note);
      }
    };
    check(q1_, 1.0, kFreeStreamRelTol, "q1", " in free stream");
    check(pstar_ratio_, quoted_.pstar, kFreeStreamRelTol, "p*",
          u_inf_ ? " (1/(gamma M^2), U-infinity scaling)" : " (1/gamma, a-infinity scaling)");
    check(speed_ratio_, quoted_.speed, kFreeStreamSpeedTol, "|V*|", u_inf_ ? " (U-infinity scaling)" : " (M-infinity)");
  }

 private:
  std::string where_;
  bool u_inf_;
  std::vector<double> q1_, pstar_ratio_, speed_ratio_;
  FreeStreamValues quoted_{kUnset, kUnset};
};

void CheckNormalised(const Plot3dSolution& s, int g, const ReferenceState& ref, std::vector<std::string>* out) {
  const Plot3dQBlock& b = s.blocks[static_cast<std::size_t>(g)];
  const Normalisation n = CountUnnormalised(s, b, GammaInf(s, b, ref));
  if (n.bad > 0) {
    out->push_back(s.path + ": block " + std::to_string(g) + ": " + std::to_string(n.bad) +
                   " valid points have q1 <= 0 or p* <= 0: not PLOT3D-normalised");
  }
}

void CheckOuterFaces(const Plot3dSolution& s, int g, const ReferenceState& ref, std::vector<std::string>* out) {
  const Plot3dQBlock& b = s.blocks[static_cast<std::size_t>(g)];
  const double gamma = GammaInf(s, b, ref);
  const FreeStreamValues fs = FreeStreamOf(s, b, ref);
  FreeStreamMedians medians(s.path + ": block " + std::to_string(g) + ": ", ref.scaling == QScaling::kFreeStreamVelocity);
  for (std::size_t i = 0; i < b.num_points(); ++i) {
    if (Valid(b, i) && OnOuterFace(b, s.ndim == 2, i)) medians.Add(PointAt(s, b, i, gamma), fs);
  }
  medians.Check("outer-face", out);
}

// A 2D grid serves every z, so its points are inside whatever the box's z range.
bool InsideBox(const FreeStreamBox& box, const Vec3d& p_grid, bool planar) {
  return box.lo_grid.x <= p_grid.x && p_grid.x <= box.hi_grid.x && box.lo_grid.y <= p_grid.y && p_grid.y <= box.hi_grid.y &&
         (planar || (box.lo_grid.z <= p_grid.z && p_grid.z <= box.hi_grid.z));
}

// The span of some points on each axis, as "x [lo, hi] y [..] z [..]" in messages.
struct Span3 {
  Range x, y, z;
  void Add(const Vec3d& p) {
    x.Add(p.x);
    y.Add(p.y);
    z.Add(p.z);
  }
  std::string Text() const { return "x " + x.Text() + " y " + y.Text() + " z " + z.Text(); }
};

// a∞, ρ∞, p∞, T∞ from any two of the four (§1.5)
struct Reference {
  double p, T, rho, a;
};

Reference SolveReference(const std::string& path, const ReferenceState& ref, double gamma) {
  const double R = ref.R_JpkgK;
  double p = ref.p_inf_Pa, T = ref.T_inf_K, rho = ref.rho_inf_kgpm3, a = ref.a_inf_mps;
  const int given = std::isfinite(p) + std::isfinite(T) + std::isfinite(rho) + std::isfinite(a);
  if (!(R > 0) || !(gamma > 1)) throw InputError({path, 0}, "reference state: R and gamma must be > 0 and > 1");
  if (given < 2) {
    throw InputError({path, 0}, "reference state incomplete: give two of p_inf, T_inf, rho_inf, a_inf (normally p and T)");
  }
  if (!std::isfinite(T)) {
    if (std::isfinite(a)) {
      T = a * a / (gamma * R);
    } else {
      T = p / (rho * R);
    }
  }
  if (!std::isfinite(p) && !std::isfinite(rho)) {
    throw InputError({path, 0}, "reference state: T_inf and a_inf alone do not fix the density; give p_inf or rho_inf");
  }
  if (!std::isfinite(p)) p = rho * R * T;
  if (!std::isfinite(rho)) rho = p / (R * T);
  const double a_from_T = std::sqrt(gamma * R * T);
  if (!std::isfinite(a)) a = a_from_T;
  if (!(p > 0) || !(T > 0) || !(rho > 0) || std::abs(a / a_from_T - 1) > 1e-3 || std::abs(p / (rho * R * T) - 1) > 1e-3) {
    throw InputError({path, 0}, "reference state inconsistent or non-positive: p = " + Fmt(p) + " Pa, T = " + Fmt(T) +
                                    " K, rho = " + Fmt(rho) + " kg/m^3, a = " + Fmt(a) + " m/s");
  }
  return {p, T, rho, a};
}

}  // namespace

NodalGas ConvertQ(const Plot3dSolution& s, int block, const ReferenceState& ref, std::vector<std::string>* warnings) {
  if (block < 0 || block >= static_cast<int>(s.blocks.size())) {
    throw InputError({s.path, 0}, "block " + std::to_string(block) + " does not exist (" + std::to_string(s.blocks.size()) + " blocks)");
  }
  const Plot3dQBlock& b = s.blocks[static_cast<std::size_t>(block)];
  const std::string where = "block " + std::to_string(block) + ": ";
  if (b.nvar < s.ndim + 2) throw InputError({s.path, 0}, where + std::to_string(b.nvar) + " Q variables, need " + std::to_string(s.ndim + 2));
  if (s.overflow && s.nqc > 0) {
    throw InputError({s.path, 0}, where + "OVERFLOW NQC = " + std::to_string(s.nqc) +
                                      " > 0 (mixture gas constant varies): temperature is out of scope");
  }
  const double gamma_inf = GammaInf(s, b, ref);
  const Reference r = SolveReference(s.path, ref, gamma_inf);
  const bool u_inf = ref.scaling == QScaling::kFreeStreamVelocity;
  double speed_ref = r.a;
  if (u_inf) {
    const double mach = UserOrHeaderMach(b, ref);
    if (!std::isfinite(mach)) {
      throw InputError({s.path, 0}, where + "U-infinity scaling needs M-infinity (not given and the header Mach is 0)");
    }
    speed_ref = mach * r.a;
  }
  const double pressure_ref = r.rho * speed_ref * speed_ref;  // ρ∞a∞² = γp∞ (a scaling)

  // refuse files that are not PLOT3D-normalised
  const std::size_t n = b.num_points();
  const Normalisation norm = CountUnnormalised(s, b, gamma_inf);
  if (norm.bad > 0) {
    const std::string msg = where + std::to_string(norm.bad) + " of " + std::to_string(norm.valid) +
                            " valid points have q1 <= 0 or p* <= 0: the file is not PLOT3D-normalised (e.g. header 0, e0 = 0)";
    if (!ref.allow_unnormalised) throw InputError({s.path, 0}, msg + "; the raw q stays readable, or allow_unnormalised to convert anyway");
    if (warnings) warnings->push_back(s.path + ": " + msg + "; converted anyway (T and a are NaN there)");
  }

  NodalGas gas;
  gas.Resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const PointQ p = PointAt(s, b, i, gamma_inf);
    const bool ok = p.q1 > 0 && p.pstar > 0;
    gas.rho_kgpm3[i] = p.q1 * r.rho;
    gas.vx_mps[i] = p.vx * speed_ref;
    gas.vy_mps[i] = p.vy * speed_ref;
    gas.vz_mps[i] = p.vz * speed_ref;
    gas.p_Pa[i] = p.pstar * pressure_ref;
    if (!ok) {
      gas.T_K[i] = kUnset;
      gas.a_mps[i] = kUnset;
    } else if (u_inf) {
      gas.T_K[i] = gas.p_Pa[i] / (gas.rho_kgpm3[i] * ref.R_JpkgK);
      gas.a_mps[i] = std::sqrt(p.gamma * ref.R_JpkgK * gas.T_K[i]);
    } else {
      gas.T_K[i] = gamma_inf * r.T * p.pstar / p.q1;
      gas.a_mps[i] = r.a * std::sqrt(p.gamma * p.pstar / p.q1);
    }
  }
  // the box pools every block's grid points: CheckFreeStreamBox, not one block's conversion
  if (warnings && !ref.freestream_box) CheckOuterFaces(s, block, ref, warnings);
  return gas;
}

std::vector<std::string> CheckFreeStreamBox(const Plot3dGrid& grid, const Plot3dSolution& s, const ReferenceState& ref) {
  if (!ref.freestream_box) throw std::invalid_argument("CheckFreeStreamBox: the reference state has no free-stream box");
  const FreeStreamBox& box = *ref.freestream_box;
  if (grid.blocks.size() != s.blocks.size()) {
    throw InputError({s.path, 0}, std::to_string(s.blocks.size()) + " blocks, but the grid " + grid.path + " has " +
                                      std::to_string(grid.blocks.size()));
  }
  FreeStreamMedians medians(s.path + ": ", ref.scaling == QScaling::kFreeStreamVelocity);
  Span3 valid_span;  // of the grid's valid points, for the message of an empty box
  for (std::size_t g = 0; g < s.blocks.size(); ++g) {
    const Plot3dQBlock& b = s.blocks[g];
    const StructuredBlock& gb = grid.blocks[g];
    if (gb.p_W.size() != b.num_points()) {
      throw InputError({s.path, 0}, "block " + std::to_string(g) + ": " + std::to_string(b.num_points()) +
                                        " points, but the grid's block has " + std::to_string(gb.p_W.size()));
    }
    const double gamma = GammaInf(s, b, ref);
    const FreeStreamValues fs = FreeStreamOf(s, b, ref);
    for (std::size_t i = 0; i < b.num_points(); ++i) {
      if (!Valid(b, i)) continue;
      valid_span.Add(gb.p_W[i]);
      if (InsideBox(box, gb.p_W[i], gb.planar)) medians.Add(PointAt(s, b, i, gamma), fs);
    }
  }
  if (medians.size() == 0) {
    Span3 box_span;
    box_span.Add(box.lo_grid);
    box_span.Add(box.hi_grid);
    // an API caller may not say where the box came from: the Q file then
    throw InputError(box.where.file.empty() ? FileLoc{s.path, 0} : box.where, box.name + ": no valid grid point of " + s.path + " inside the box " + box_span.Text() +
                                    " (grid coordinates and units, before length_unit and origin); the valid points span " +
                                    valid_span.Text());
  }
  std::vector<std::string> out;
  medians.Check(box.name + " (" + std::to_string(medians.size()) + " valid points)", &out);
  return out;
}

std::vector<std::string> CheckFreeStream(const Plot3dGrid& grid, const Plot3dSolution& s, const ReferenceState& ref) {
  std::vector<std::string> out;
  for (const Plot3dQBlock& b : s.blocks) {
    const double header = HeaderMach(b);
    if (std::isfinite(ref.mach_inf) && std::isfinite(header) && header > 0) {
      if (std::abs(ref.mach_inf / header - 1) > kMachMismatchTol) {
        out.push_back(s.path + ": user M-infinity " + Fmt(ref.mach_inf) + " differs from the header's " + Fmt(header) + " by more than 1 %");
      }
      break;
    }
  }
  for (int g = 0; g < static_cast<int>(s.blocks.size()); ++g) {
    CheckNormalised(s, g, ref, &out);
    if (!ref.freestream_box) CheckOuterFaces(s, g, ref, &out);
  }
  if (ref.freestream_box) {
    const std::vector<std::string> in_box = CheckFreeStreamBox(grid, s, ref);
    out.insert(out.end(), in_box.begin(), in_box.end());
  }
  return out;
}

// --- meta file --------------------------------------------------------------------

bool IsPlot3dMetaFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char c = 0;
  return in.get(c) && c == '{';
}

Plot3dMeta ReadPlot3dMeta(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0}, "cannot open the file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError({path, 0}, std::string("not a valid JSON meta file: ") + e.what());
  }
  if (!j.is_object()) throw InputError({path, 0}, "the meta file must be a JSON object");
  Plot3dMeta meta;
  auto get_bool = [&](const char* key) -> std::optional<bool> {
    if (!j.contains(key)) return std::nullopt;
    if (!j[key].is_boolean()) throw InputError({path, 0}, std::string("key '") + key + "' must be true or false");
    return j[key].get<bool>();
  };
  auto get_string = [&](const char* key) -> std::optional<std::string> {
    if (!j.contains(key)) return std::nullopt;
    if (!j[key].is_string()) throw InputError({path, 0}, std::string("key '") + key + "' must be a string");
    return j[key].get<std::string>();
  };
  auto get_number = [&](const char* key) -> std::optional<double> {
    if (!j.contains(key)) return std::nullopt;
    if (!j[key].is_number()) throw InputError({path, 0}, std::string("key '") + key + "' must be a number");
    return j[key].get<double>();
  };
  const bool autodetect = get_bool("auto-detect-format").value_or(false);
  const auto order = get_string("byte-order");
  const auto precision = get_number("precision");
  const auto multi = get_bool("multi-grid");
  const auto format = get_string("format");
  const auto language = get_string("language");
  const auto blanking = get_bool("blanking");
  const auto two_d = get_bool("2D");
  meta.R = get_number("R");
  meta.gamma = get_number("gamma");
  if (!autodetect) {
    // ParaView ignores the layout keys under auto-detect-format
    Plot3dHints& h = meta.hints;
    if (order) {
      if (*order == "little") h.byte_order = ByteOrder::kLittle;
      else if (*order == "big") h.byte_order = ByteOrder::kBig;
      else throw InputError({path, 0}, "byte-order '" + *order + "' must be little or big");
    }
    if (precision) {
      if (*precision == 32) h.real_bytes = 4;
      else if (*precision == 64) h.real_bytes = 8;
      else throw InputError({path, 0}, "precision " + Fmt(*precision) + " must be 32 or 64");
    }
    h.multi = multi;
    h.iblank = blanking;
    if (two_d) h.ndim = *two_d ? 2 : 3;
    if (format && *format != "binary" && *format != "ascii") throw InputError({path, 0}, "format '" + *format + "' must be binary or ascii");
    if (language && *language != "C" && *language != "Fortran") throw InputError({path, 0}, "language '" + *language + "' must be C or Fortran");
    if (format && *format == "ascii") {
      h.encoding = Plot3dEncoding::kAscii;
    } else if (language) {
      h.encoding = *language == "C" ? Plot3dEncoding::kC : Plot3dEncoding::kFortran;
    }
  }
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  auto resolve = [&](const nlohmann::json& e, const char* key) -> std::string {
    if (!e.contains(key)) return "";
    if (!e[key].is_string()) throw InputError({path, 0}, std::string("filenames: '") + key + "' must be a string");
    const std::filesystem::path p = e[key].get<std::string>();
    return p.is_absolute() ? p.string() : (dir / p).string();
  };
  if (j.contains("filenames")) {
    const nlohmann::json& files = j["filenames"];
    if (!files.is_array()) throw InputError({path, 0}, "'filenames' must be an array of {time, xyz, q, function}");
    for (std::size_t i = 0; i < files.size(); ++i) {
      const nlohmann::json& e = files[i];
      if (!e.is_object()) throw InputError({path, 0}, "filenames[" + std::to_string(i) + "] must be an object");
      Plot3dSeriesEntry s;
      if (e.contains("time")) {
        if (!e["time"].is_number()) throw InputError({path, 0}, "filenames[" + std::to_string(i) + "].time must be a number");
        s.time = e["time"].get<double>();
      }
      s.xyz = resolve(e, "xyz");
      s.q = resolve(e, "q");
      s.function = resolve(e, "function");
      if (s.xyz.empty()) throw InputError({path, 0}, "filenames[" + std::to_string(i) + "] has no 'xyz' grid file");
      meta.files.push_back(std::move(s));
    }
  }
  return meta;
}

// --- describe ----------------------------------------------------------------------

namespace {

bool GridValid(const StructuredBlock& b, std::size_t i) { return b.iblank.empty() || b.iblank[i] != 0; }

// The reader refuses non-finite values elsewhere, so these are all at blanked points.
std::string NonFiniteText(std::int64_t blanked) {
  return blanked == 0 ? "none" : std::to_string(blanked) + ", all at blanked points (never served)";
}

}  // namespace

std::string DescribePlot3d(const Plot3dGrid& grid, const std::vector<Plot3dSolution>& solutions,
                           const std::vector<Plot3dFunction>& functions) {
  std::ostringstream o;
  o << "grid " << grid.path << "\n  layout: " << grid.layout.Describe() << "\n  blocks: " << grid.blocks.size() << "\n";
  for (std::size_t g = 0; g < grid.blocks.size(); ++g) {
    const StructuredBlock& b = grid.blocks[g];
    Span3 span;
    std::int64_t field = 0, hole = 0, fringe = 0, wall = 0, other = 0;
    for (std::size_t i = 0; i < b.p_W.size(); ++i) {
      if (!b.iblank.empty()) {
        const std::int32_t v = b.iblank[i];
        if (v == 1) ++field;
        else if (v == 0) ++hole;
        else if (v < 0) ++fringe;
        else if (v == 2) ++wall;
        else ++other;
      }
      if (!GridValid(b, i)) continue;
      span.Add(b.p_W[i]);
    }
    o << "  block " << g << ": " << DimsText(b.ni, b.nj, b.nk) << (b.planar ? " (2D)" : "") << ", " << b.num_nodes()
      << " nodes; " << span.Text() << "\n";
    if (!b.iblank.empty()) {
      o << "    iblank: field " << field << ", hole " << hole << ", fringe " << fringe << ", wall " << wall;
      if (other > 0) o << ", other " << other;
      o << "\n";
    }
  }
  for (const std::string& w : grid.warnings) o << "  warning: " << w << "\n";

  for (const Plot3dSolution& s : solutions) {
    o << "solution " << s.path << "\n  layout: " << s.layout.Describe() << (s.overflow ? ", OVERFLOW" : ", standard Q") << "\n";
    if (s.overflow) o << "  NQ " << s.nq << ", NQC " << s.nqc << "\n";
    for (std::size_t g = 0; g < s.blocks.size(); ++g) {
      const Plot3dQBlock& b = s.blocks[g];
      o << "  block " << g << ": header fsmach " << Fmt(b.fsmach) << ", alpha " << Fmt(b.alpha_deg) << " deg, re " << Fmt(b.re)
        << ", time " << Fmt(b.time);
      if (s.overflow) {
        o << ", gaminf " << Fmt(b.gaminf) << ", beta " << Fmt(b.beta_deg) << " deg, tinf " << Fmt(b.tinf_R) << " R, fsmach "
          << Fmt(b.overflow_fsmach);
      }
      o << "\n";
      const std::size_t n = b.num_points();
      std::vector<Range> ranges(static_cast<std::size_t>(b.nvar));
      Range pstar, mach;
      for (std::size_t i = 0; i < n; ++i) {
        if (!Valid(b, i)) continue;
        for (std::size_t v = 0; v < ranges.size(); ++v) ranges[v].Add(b.q[v * n + i]);
        if (b.nvar >= s.ndim + 2) {
          const PointQ p = PointAt(s, b, i, 1.4);
          pstar.Add(p.pstar);
          if (p.q1 > 0 && p.pstar > 0) mach.Add(std::sqrt((p.vx * p.vx + p.vy * p.vy + p.vz * p.vz) / (p.gamma * p.pstar / p.q1)));
        }
      }
      for (std::size_t v = 0; v < ranges.size(); ++v) o << "    q" << v + 1 << " " << ranges[v].Text() << "\n";
      o << "    p* (gamma 1.4) " << pstar.Text() << ", Mach " << mach.Text() << "\n";
      o << "    non-finite values: " << NonFiniteText(b.nonfinite_blanked) << "\n";
    }
    for (const std::string& w : s.warnings) o << "  warning: " << w << "\n";
  }

  for (const Plot3dFunction& f : functions) {
    o << "function " << f.path << "\n  layout: " << f.layout.Describe() << "\n";
    for (std::size_t g = 0; g < f.blocks.size(); ++g) {
      const Plot3dFunctionBlock& b = f.blocks[g];
      const std::size_t n = static_cast<std::size_t>(b.ni) * b.nj * b.nk;
      const StructuredBlock* gb = g < grid.blocks.size() ? &grid.blocks[g] : nullptr;
      o << "  block " << g << ": " << b.nvar << " functions\n";
      for (int v = 0; v < b.nvar; ++v) {
        Range r;
        for (std::size_t i = 0; i < n; ++i) {
          if (gb == nullptr || GridValid(*gb, i)) r.Add(b.f[static_cast<std::size_t>(v) * n + i]);
        }
        o << "    f" << v + 1 << " " << r.Text() << "\n";
      }
      o << "    non-finite values: " << NonFiniteText(b.nonfinite_blanked) << "\n";
    }
    for (const std::string& w : f.warnings) o << "  warning: " << w << "\n";
  }
  return o.str();
}

}  // namespace dtraj
