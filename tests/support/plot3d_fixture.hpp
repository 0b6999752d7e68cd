// A small Plot3D writer, written from docs/field_formats.md §1 rather than from the
// reader, for the variants no public sample covers: Fortran 4- and 8-byte
// markers, m = 4 sub-records, both byte orders, C binary, ASCII (commas, D
// exponents, r*v repeats), PLANES, iblank, OVERFLOW Q and function files.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "io/plot3d_reader.hpp"

namespace dtraj::test {

struct P3dFormat {
  Plot3dEncoding encoding = Plot3dEncoding::kFortran;
  ByteOrder order = ByteOrder::kLittle;
  int marker_bytes = 4;   // Fortran: 4 or 8
  int max_subrecord = 0;  // Fortran m = 4: split records into sub-records of at most this many data bytes
  bool multi = true;
  int ndim = 3;
  int real_bytes = 4;
  bool planes = false;    // Fortran: one coordinate / Q / function record per k-plane
  // ASCII only
  bool commas = false, d_exponents = false, repeats = false;
};

// Accumulates the values of one record at a time and emits them in the
// format's framing.
class P3dEmitter {
 public:
  explicit P3dEmitter(const P3dFormat& f) : f_(f) {}

  void Int(std::int32_t v) {
    if (f_.encoding == Plot3dEncoding::kAscii) {
      tokens_.push_back(std::to_string(v));
    } else {
      Put(&v, 4);
    }
  }
  void Real(double v, int real_bytes = 0) {
    const int p = real_bytes ? real_bytes : f_.real_bytes;
    if (f_.encoding == Plot3dEncoding::kAscii) {
      char buf[64];
      std::snprintf(buf, sizeof buf, f_.d_exponents ? "%.17E" : "%.17g", v);
      std::string s = buf;
      if (f_.d_exponents) std::replace(s.begin(), s.end(), 'E', 'D');
      tokens_.push_back(s);
    } else if (p == 4) {
      const auto x = static_cast<float>(v);
      Put(&x, 4);
    } else {
      Put(&v, 8);
    }
  }
  // Ends one Fortran record (no-op framing for C and ASCII).
  void EndRecord() {
    if (f_.encoding == Plot3dEncoding::kFortran) {
      const auto n = static_cast<std::int64_t>(rec_.size());
      if (f_.marker_bytes == 4 && f_.max_subrecord > 0 && n > f_.max_subrecord) {
        // sub-records: negative leader = more follow, negative trailer = one precedes
        std::int64_t at = 0;
        for (bool first = true; at < n; first = false) {
          const std::int64_t len = std::min<std::int64_t>(f_.max_subrecord, n - at);
          const bool last = at + len == n;
          Marker(last ? len : -len);
          out_.append(rec_, static_cast<std::size_t>(at), static_cast<std::size_t>(len));
          Marker(first ? len : -len);
          at += len;
        }
      } else {
        Marker(n);
        out_ += rec_;
        Marker(n);
      }
    } else {
      out_ += rec_;
    }
    rec_.clear();
  }
  std::string Finish() {
    if (f_.encoding != Plot3dEncoding::kAscii) return out_;
    std::string s;
    std::size_t col = 0;
    for (std::size_t i = 0; i < tokens_.size();) {
      std::size_t j = i + 1;
      if (f_.repeats) {
        while (j < tokens_.size() && tokens_[j] == tokens_[i]) ++j;
      }
      s += j - i > 1 ? std::to_string(j - i) + "*" + tokens_[i] : tokens_[i];
      s += ++col % 5 == 0 ? "\n" : (f_.commas ? ", " : " ");
      i = j;
    }
    return s + "\n";
  }

 private:
  void Put(const void* v, int n) {
    unsigned char b[8];
    std::memcpy(b, v, static_cast<std::size_t>(n));
    const bool little = f_.order == ByteOrder::kLittle;
    if (little != (std::endian::native == std::endian::little)) std::reverse(b, b + n);
    rec_.append(reinterpret_cast<const char*>(b), static_cast<std::size_t>(n));
  }
  void Marker(std::int64_t n) {
    std::string keep;
    keep.swap(rec_);
    if (f_.marker_bytes == 8) {
      Put(&n, 8);
    } else {
      const auto m = static_cast<std::int32_t>(n);
      Put(&m, 4);
    }
    out_ += rec_;
    rec_.swap(keep);
  }

  P3dFormat f_;
  std::string rec_, out_;
  std::vector<std::string> tokens_;
};

inline void P3dHeader(P3dEmitter& e, const P3dFormat& f, const std::vector<std::array<int, 3>>& dims,
                      const std::vector<int>& nvars = {}, const std::vector<int>& overflow_nq_nqc = {}) {
  if (f.multi) {
    e.Int(static_cast<std::int32_t>(dims.size()));
    e.EndRecord();
  }
  for (std::size_t g = 0; g < dims.size(); ++g) {
    e.Int(dims[g][0]);
    e.Int(dims[g][1]);
    if (f.ndim == 3) e.Int(dims[g][2]);
    if (!nvars.empty()) e.Int(nvars[g]);
  }
  for (int v : overflow_nq_nqc) e.Int(v);
  e.EndRecord();
}

// Variable-major values of one block, `plane` k (or all when not PLANES).
inline void P3dArrays(P3dEmitter& e, const std::vector<double>& values, int nvar, int ni, int nj, int nk, int k,
                      bool planes) {
  const std::size_t npts = static_cast<std::size_t>(ni) * nj * nk;
  const std::size_t plane = static_cast<std::size_t>(ni) * nj;
  const std::size_t begin = planes ? plane * k : 0, n = planes ? plane : npts;
  for (int v = 0; v < nvar; ++v) {
    for (std::size_t i = 0; i < n; ++i) e.Real(values[v * npts + begin + i]);
  }
}

inline std::string WriteP3dGrid(const std::vector<StructuredBlock>& blocks, const P3dFormat& f, bool iblank) {
  P3dEmitter e(f);
  std::vector<std::array<int, 3>> dims;
  for (const StructuredBlock& b : blocks) dims.push_back({b.ni, b.nj, b.nk});
  P3dHeader(e, f, dims);
  for (const StructuredBlock& b : blocks) {
    const std::size_t plane = static_cast<std::size_t>(b.ni) * b.nj;
    const int nrec = f.planes ? b.nk : 1;
    for (int k = 0; k < nrec; ++k) {
      const std::size_t begin = f.planes ? plane * k : 0, n = f.planes ? plane : b.num_nodes();
      for (std::size_t i = 0; i < n; ++i) e.Real(b.p_W[begin + i].x);
      for (std::size_t i = 0; i < n; ++i) e.Real(b.p_W[begin + i].y);
      if (f.ndim == 3) {
        for (std::size_t i = 0; i < n; ++i) e.Real(b.p_W[begin + i].z);
      }
      if (iblank) {
        for (std::size_t i = 0; i < n; ++i) e.Int(b.iblank[begin + i]);
      }
      e.EndRecord();
    }
  }
  return e.Finish();
}

// Standard Q, or OVERFLOW when `overflow` (Fortran only): the header of
// §1.2 with NQ = nvar, NQC = nqc.
inline std::string WriteP3dQ(const std::vector<Plot3dQBlock>& blocks, const P3dFormat& f, bool overflow = false,
                             int nqc = 0) {
  P3dEmitter e(f);
  std::vector<std::array<int, 3>> dims;
  for (const Plot3dQBlock& b : blocks) dims.push_back({b.ni, b.nj, b.nk});
  P3dHeader(e, f, dims, {}, overflow ? std::vector<int>{blocks.at(0).nvar, nqc} : std::vector<int>{});
  for (const Plot3dQBlock& b : blocks) {
    e.Real(b.fsmach);
    e.Real(b.alpha_deg);
    e.Real(b.re);
    e.Real(b.time);
    if (overflow) {
      e.Real(b.gaminf);
      e.Real(b.beta_deg);
      e.Real(b.tinf_R);
      e.Int(1);  // IGAM
      for (int i = 0; i < 3 + std::max(2, nqc); ++i) e.Real(0.5 + i);  // HTINF HT1 HT2 RGAS
      e.Real(b.overflow_fsmach);
      e.Real(0);
      e.Real(0);
    }
    e.EndRecord();
    const int nrec = f.planes ? b.nk : 1;
    for (int k = 0; k < nrec; ++k) {
      P3dArrays(e, b.q, b.nvar, b.ni, b.nj, b.nk, k, f.planes);
      e.EndRecord();
    }
  }
  return e.Finish();
}

inline std::string WriteP3dFunction(const std::vector<Plot3dFunctionBlock>& blocks, const P3dFormat& f) {
  P3dEmitter e(f);
  std::vector<std::array<int, 3>> dims;
  std::vector<int> nvars;
  for (const Plot3dFunctionBlock& b : blocks) {
    dims.push_back({b.ni, b.nj, b.nk});
    nvars.push_back(b.nvar);
  }
  P3dHeader(e, f, dims, nvars);
  for (const Plot3dFunctionBlock& b : blocks) {
    const int nrec = f.planes ? b.nk : 1;
    for (int k = 0; k < nrec; ++k) {
      P3dArrays(e, b.f, b.nvar, b.ni, b.nj, b.nk, k, f.planes);
      e.EndRecord();
    }
  }
  return e.Finish();
}

// Small blocks for round trips: one (3x4x2) or two (3x4x2, 2x3x3) blocks,
// 2D (nk = 1, planar) or 3D, with an iblank pattern 1, 0, -2, 2 when asked;
// a Q of ndim + 2 variables (or nvar) normalised as PLOT3D expects; a
// function file of 1, 3, ... variables per block.
inline std::vector<StructuredBlock> MakeBlocks(int ndim, bool iblank, bool multi) {
  const int dims[2][3] = {{3, 4, 2}, {2, 3, 3}};
  std::vector<StructuredBlock> blocks;
  const std::int32_t kIblank[4] = {1, 0, -2, 2};
  for (int g = 0; g < (multi ? 2 : 1); ++g) {
    StructuredBlock b;
    b.ni = dims[g][0];
    b.nj = dims[g][1];
    b.nk = ndim == 3 ? dims[g][2] : 1;
    b.planar = ndim == 2;
    for (int k = 0; k < b.nk; ++k) {
      for (int j = 0; j < b.nj; ++j) {
        for (int i = 0; i < b.ni; ++i) {
          b.p_W.push_back({0.125 + 0.25 * i + 4 * g, -0.375 + 0.5 * j, ndim == 3 ? 0.0625 + 0.75 * k : 0.0});
          if (iblank) b.iblank.push_back(kIblank[(b.p_W.size() - 1) % 4]);
        }
      }
    }
    blocks.push_back(std::move(b));
  }
  return blocks;
}

inline std::vector<Plot3dQBlock> MakeQ(const std::vector<StructuredBlock>& grid, int ndim, int nvar = 0) {
  std::vector<Plot3dQBlock> out;
  for (std::size_t g = 0; g < grid.size(); ++g) {
    Plot3dQBlock q;
    q.ni = grid[g].ni;
    q.nj = grid[g].nj;
    q.nk = grid[g].nk;
    q.fsmach = 0.5;
    q.alpha_deg = 2.5;
    q.re = 1e5;
    q.time = 0.25 + static_cast<double>(g);
    q.nvar = nvar ? nvar : ndim + 2;
    const std::size_t n = q.num_points();
    for (int v = 0; v < q.nvar; ++v) {
      for (std::size_t i = 0; i < n; ++i) {
        const double di = static_cast<double>(i);
        q.q.push_back(v == 0 ? 1.0 + 0.03125 * di : v == ndim + 1 ? 20 + 0.0625 * di : 0.5 * v + 0.0625 * di);
      }
    }
    out.push_back(std::move(q));
  }
  return out;
}

inline std::vector<Plot3dFunctionBlock> MakeF(const std::vector<StructuredBlock>& grid) {
  std::vector<Plot3dFunctionBlock> out;
  for (std::size_t g = 0; g < grid.size(); ++g) {
    Plot3dFunctionBlock f;
    f.ni = grid[g].ni;
    f.nj = grid[g].nj;
    f.nk = grid[g].nk;
    f.nvar = 1 + static_cast<int>(g) * 2;
    for (std::size_t i = 0; i < static_cast<std::size_t>(f.nvar) * f.ni * f.nj * f.nk; ++i) f.f.push_back(-2.5 + 0.125 * static_cast<double>(i));
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace dtraj::test
