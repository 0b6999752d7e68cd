// Plot3D reader (io/plot3d_reader.hpp, docs/field_formats.md §1): the facts of §3 for
// every public sample, the worked conversion example, the ambiguous C file
// of §1.3, exact round trips of every variant written by the fixture writer
// (tests/support/plot3d_fixture.hpp), and the errors: truncation, trailing
// bytes, dimension mismatches, non-finite coordinates and random garbage.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "io/plot3d_detect.hpp"
#include "io/plot3d_reader.hpp"
#include "support/errors.hpp"
#include "support/freestream_pad.hpp"
#include "support/plot3d_fixture.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

const std::string kData = std::string(DTRAJ_TEST_DATA_DIR) + "/plot3d/";

// §3: ranges are rounded to 6 significant digits
bool Near(double a, double b) { return std::abs(a - b) <= std::max(1e-5 * std::abs(b), 1e-6); }
#define CHECK_NEAR(a, b)                      \
  do {                                        \
    INFO(#a " = " << (a) << ", expected " << (b)); \
    CHECK(Near((a), (b)));                    \
  } while (0)

struct Box {
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
};
Box Bounds(const StructuredBlock& b) {
  Box r;
  for (const Vec3d& p : b.p_W) {
    const double v[3] = {p.x, p.y, p.z};
    for (int c = 0; c < 3; ++c) {
      r.lo[c] = std::min(r.lo[c], v[c]);
      r.hi[c] = std::max(r.hi[c], v[c]);
    }
  }
  return r;
}
void CheckBox(const StructuredBlock& b, double x0, double x1, double y0, double y1, double z0, double z1) {
  const Box r = Bounds(b);
  CHECK_NEAR(r.lo[0], x0);
  CHECK_NEAR(r.hi[0], x1);
  CHECK_NEAR(r.lo[1], y0);
  CHECK_NEAR(r.hi[1], y1);
  CHECK_NEAR(r.lo[2], z0);
  CHECK_NEAR(r.hi[2], z1);
}

struct Span {
  double lo = 1e300, hi = -1e300;
};
Span VarRange(const Plot3dQBlock& b, int v) {
  Span s;
  const std::size_t n = b.num_points();
  for (std::size_t i = 0; i < n; ++i) {
    s.lo = std::min(s.lo, b.q[v * n + i]);
    s.hi = std::max(s.hi, b.q[v * n + i]);
  }
  return s;
}
void CheckVar(const Plot3dQBlock& b, int v, double lo, double hi) {
  INFO("q" << v + 1);
  const Span s = VarRange(b, v);
  CHECK_NEAR(s.lo, lo);
  CHECK_NEAR(s.hi, hi);
}
// p* range and max Mach with gamma 1.4 (§1.5)
void CheckPstarMach(const Plot3dQBlock& b, int ndim, double plo, double phi, double mmax) {
  const std::size_t n = b.num_points();
  Span p, m;
  for (std::size_t i = 0; i < n; ++i) {
    const double q1 = b.q[i], u = b.q[n + i] / q1, v = b.q[2 * n + i] / q1, w = ndim == 3 ? b.q[3 * n + i] / q1 : 0;
    const double e0 = b.q[(ndim == 3 ? 4 : 3) * n + i];
    const double ps = 0.4 * (e0 - 0.5 * q1 * (u * u + v * v + w * w));
    p.lo = std::min(p.lo, ps);
    p.hi = std::max(p.hi, ps);
    m.hi = std::max(m.hi, std::sqrt((u * u + v * v + w * w) / (1.4 * ps / q1)));
  }
  CHECK_NEAR(p.lo, plo);
  CHECK_NEAR(p.hi, phi);
  if (mmax > 0) CHECK_NEAR(m.hi, mmax);
}
void CheckHeader(const Plot3dQBlock& b, double m, double a, double re, double t) {
  CHECK_NEAR(b.fsmach, m);
  CHECK_NEAR(b.alpha_deg, a);
  CHECK_NEAR(b.re, re);
  CHECK_NEAR(b.time, t);
}

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

// --- the public samples (§3) ------------------------------------------------------

TEST_CASE("plot3d: mayavi_tiny.xyz and .q") {
  const Plot3dGrid g = ReadPlot3dGrid(kData + "mayavi_tiny.xyz");
  CHECK(g.layout.encoding == Plot3dEncoding::kFortran);
  CHECK(g.layout.byte_order == ByteOrder::kLittle);
  CHECK(g.layout.marker_bytes == 4);
  CHECK(g.layout.multi);
  CHECK(g.layout.ndim == 3);
  CHECK(g.layout.real_bytes == 4);
  CHECK_FALSE(g.layout.iblank);
  CHECK_FALSE(g.layout.planes);
  CHECK(g.layout.Describe() == "Fortran unformatted, 4-byte markers, little-endian, multi-grid, 3D, float32");
  REQUIRE(g.blocks.size() == 5);
  for (int b = 0; b < 5; ++b) {
    const StructuredBlock& blk = g.blocks[static_cast<std::size_t>(b)];
    CHECK(blk.ni == 2);
    CHECK(blk.nj == 2);
    CHECK(blk.nk == 2);
    CHECK_FALSE(blk.planar);
    CheckBox(blk, 1 + b, 2 + b, 1, 2, 1, 2);
    // x = i + b, y = j, z = k (1-based)
    CHECK(blk.p_W[blk.Index(1, 0, 1)].x == 2 + b);
    CHECK(blk.p_W[blk.Index(1, 0, 1)].z == 2);
  }
  const Plot3dSolution q = ReadPlot3dSolution(kData + "mayavi_tiny.q", g);
  CHECK_FALSE(q.overflow);
  CHECK(q.layout.real_bytes == 4);
  CHECK(q.warnings.empty());
  REQUIRE(q.blocks.size() == 5);
  for (const Plot3dQBlock& b : q.blocks) {
    CheckHeader(b, 0.5, 0, 1e5, 0);
    REQUIRE(b.nvar == 5);
    CheckVar(b, 0, 0.9, 0.9);
    CheckVar(b, 1, 1.17, 1.17);
    CheckVar(b, 2, 1.08, 1.08);
    CheckVar(b, 3, 0.99, 0.99);
    CheckVar(b, 4, 7.703, 7.703);
    CheckPstarMach(b, 3, 2.3, 2.3, 1.10138);
  }
}

TEST_CASE("plot3d: mayavi_tiny.q worked conversion example (§1.5)") {
  const Plot3dGrid g = ReadPlot3dGrid(kData + "mayavi_tiny.xyz");
  const Plot3dSolution q = ReadPlot3dSolution(kData + "mayavi_tiny.q", g);
  ReferenceState ref;
  ref.T_inf_K = 288.15;
  ref.p_inf_Pa = 101325;
  std::vector<std::string> warnings;
  const NodalGas gas = ConvertQ(q, 2, ref, &warnings);
  REQUIRE(gas.size() == 8);
  auto rel = [](double a, double b) { return std::abs(a / b - 1) <= 1e-5; };
  for (std::size_t i = 0; i < gas.size(); ++i) {
    CHECK(rel(gas.rho_kgpm3[i], 1.102511));
    CHECK(rel(gas.vx_mps[i], 442.380));
    CHECK(rel(gas.vy_mps[i], 408.351));
    CHECK(rel(gas.vz_mps[i], 374.322));
    CHECK(rel(gas.p_Pa[i], 326266.5));
    CHECK(rel(gas.T_K[i], 1030.937));
    CHECK(rel(gas.a_mps[i], 643.663));
    const double mach = std::sqrt(gas.vx_mps[i] * gas.vx_mps[i] + gas.vy_mps[i] * gas.vy_mps[i] + gas.vz_mps[i] * gas.vz_mps[i]) / gas.a_mps[i];
    CHECK(rel(mach, 1.101383));
  }
  // the generator did not write free stream: q1 0.9, p* 2.3, |V*| 2.08 vs M 0.5
  CHECK(warnings.size() == 3);
  const std::vector<std::string> all = CheckFreeStream(g, q, ref);
  CHECK(all.size() == 15);
  // the same state from p and rho, and from a and p
  ReferenceState ref2;
  ref2.p_inf_Pa = 101325;
  ref2.rho_inf_kgpm3 = 1.225012;
  CHECK(rel(ConvertQ(q, 0, ref2, nullptr).T_K[0], 1030.937));
  ReferenceState ref3;
  ref3.p_inf_Pa = 101325;
  ref3.a_inf_mps = 340.2923;
  CHECK(rel(ConvertQ(q, 0, ref3, nullptr).p_Pa[0], 326266.5));
  // incomplete reference, bad block
  ReferenceState none;
  none.T_inf_K = 288.15;
  CHECK(Has(Message([&] { ConvertQ(q, 0, none, nullptr); }), "two of"));
  CHECK(Has(Message([&] { ConvertQ(q, 7, ref, nullptr); }), "block 7"));
  // U-infinity scaling: V = V* U, p = p* rho U^2 with U = M a (header M 0.5)
  ReferenceState u = ref;
  u.scaling = QScaling::kFreeStreamVelocity;
  const NodalGas gu = ConvertQ(q, 0, u, nullptr);
  const double U = 0.5 * 340.2923;
  CHECK(rel(gu.vx_mps[0], 1.3 * U));
  CHECK(rel(gu.p_Pa[0], 2.3 * 1.225012 * U * U));
  CHECK(rel(gu.T_K[0], gu.p_Pa[0] / (gu.rho_kgpm3[0] * 287.05)));
}

TEST_CASE("plot3d: vtkdata combxyz.bin / combq.bin (big-endian C, not normalised)") {
  const Plot3dGrid g = ReadPlot3dGrid(kData + "vtkdata_combxyz.bin");
  CHECK(g.layout.encoding == Plot3dEncoding::kC);
  CHECK(g.layout.byte_order == ByteOrder::kBig);
  CHECK_FALSE(g.layout.multi);
  CHECK(g.layout.ndim == 3);
  CHECK(g.layout.real_bytes == 4);
  CHECK_FALSE(g.layout.iblank);
  REQUIRE(g.blocks.size() == 1);
  CHECK(g.blocks[0].ni == 57);
  CHECK(g.blocks[0].nj == 33);
  CHECK(g.blocks[0].nk == 25);
  CheckBox(g.blocks[0], 0, 16.51, -5.66214, 5.66214, 23.3312, 36.195);

  const Plot3dSolution q = ReadPlot3dSolution(kData + "vtkdata_combq.bin", g);
  CHECK(q.layout.real_bytes == 4);
  CHECK(q.warnings.empty());
  const Plot3dQBlock& b = q.blocks[0];
  CheckHeader(b, 0, 0, 0, 0);
  CheckVar(b, 0, 0.197813, 0.710419);
  CheckVar(b, 1, -368.541, 368.378);
  CheckVar(b, 2, -392.29, 380.31);
  CheckVar(b, 3, -287.27, 297.851);
  CheckVar(b, 4, 0, 0);
  CheckPstarMach(b, 3, -118486, 0, 0);

  ReferenceState ref;
  ref.T_inf_K = 288.15;
  ref.p_inf_Pa = 101325;
  const std::string msg = Message([&] { ConvertQ(q, 0, ref, nullptr); });
  CHECK(Has(msg, "vtkdata_combq.bin"));
  CHECK(Has(msg, "not PLOT3D-normalised"));
  CHECK(Has(msg, "47025 valid points"));
  ref.allow_unnormalised = true;
  std::vector<std::string> warnings;
  const NodalGas gas = ConvertQ(q, 0, ref, &warnings);
  CHECK(gas.size() == 47025);
  REQUIRE(!warnings.empty());
  CHECK(Has(warnings[0], "converted anyway"));
  const std::vector<std::string> fs = CheckFreeStream(g, q, ref);
  REQUIRE(!fs.empty());
  CHECK(Has(fs[0], "not PLOT3D-normalised"));
}

void CheckMultiBinGrid(const Plot3dGrid& g) {
  REQUIRE(g.blocks.size() == 2);
  for (const StructuredBlock& b : g.blocks) {
    CHECK(b.ni == 8);
    CHECK(b.nj == 12);
    CHECK(b.nk == 12);
  }
  CheckBox(g.blocks[0], -7.81575, 0.443918, 0, 8.18898, 0, 5.72425);
  CheckBox(g.blocks[1], -1.00228, 14.3622, 0.496845, 8.32756, 0, 5.72425);
}
void CheckMultiBinQ(const Plot3dSolution& q) {
  REQUIRE(q.blocks.size() == 2);
  for (const Plot3dQBlock& b : q.blocks) CheckHeader(b, 2.95, 0, 2.1e6, 1.3911);
  const Plot3dQBlock& b0 = q.blocks[0];
  CheckVar(b0, 0, 0.29036, 4.8283);
  CheckVar(b0, 1, -2.0956, 5.0795);
  CheckVar(b0, 2, -0.020351, 3.3142);
  CheckVar(b0, 3, -3.7236, 1.1509);
  CheckVar(b0, 4, 1.10715, 24.0777);
  CheckPstarMach(b0, 3, 0.442859, 9.60509, 3.08381);
  const Plot3dQBlock& b1 = q.blocks[1];
  CheckVar(b1, 0, 0.19896, 3.1799);
  CheckVar(b1, 1, -0.021522, 5.6949);
  CheckVar(b1, 2, -0.31942, 2.7533);
  CheckVar(b1, 3, -1.15, 0.62144);
  CheckVar(b1, 4, 0.788637, 17.232);
  CheckPstarMach(b1, 3, 0.259548, 4.45612, 3.03145);
}

TEST_CASE("plot3d: vtkdata multi-bin (Fortran f64), multi-bin-C, multi-ascii") {
  const Plot3dGrid f = ReadPlot3dGrid(kData + "vtkdata_multi-bin.xyz");
  CHECK(f.layout.Describe() == "Fortran unformatted, 4-byte markers, little-endian, multi-grid, 3D, float64");
  CheckMultiBinGrid(f);
  const Plot3dSolution fq = ReadPlot3dSolution(kData + "vtkdata_multi-bin.q", f);
  CHECK(fq.layout.real_bytes == 8);
  CHECK(fq.warnings.empty());
  CheckMultiBinQ(fq);

  const Plot3dGrid c = ReadPlot3dGrid(kData + "vtkdata_multi-bin-C.xyz");
  CHECK(c.layout.Describe() == "C binary, little-endian, multi-grid, 3D, float64");
  CheckMultiBinGrid(c);
  const Plot3dSolution cq = ReadPlot3dSolution(kData + "vtkdata_multi-bin-C.q", c);
  CheckMultiBinQ(cq);
  // bit-identical to the Fortran file
  for (std::size_t b = 0; b < 2; ++b) {
    CHECK(c.blocks[b].p_W.back().x == f.blocks[b].p_W.back().x);
    CHECK(cq.blocks[b].q == fq.blocks[b].q);
  }

  const Plot3dGrid a = ReadPlot3dGrid(kData + "vtkdata_multi-ascii.xyz");
  CHECK(a.layout.encoding == Plot3dEncoding::kAscii);
  CHECK(a.layout.Describe() == "ASCII, multi-grid, 3D");
  CheckMultiBinGrid(a);
  const Plot3dSolution aq = ReadPlot3dSolution(kData + "vtkdata_multi-ascii.q", a);
  CHECK(aq.warnings.empty());
  CheckMultiBinQ(aq);
  for (std::size_t b = 0; b < 2; ++b) {
    for (std::size_t i = 0; i < f.blocks[b].p_W.size(); ++i) {
      CHECK(std::abs(a.blocks[b].p_W[i].y - f.blocks[b].p_W[i].y) <= 1e-6);
    }
    for (std::size_t i = 0; i < fq.blocks[b].q.size(); i += 37) CHECK(std::abs(aq.blocks[b].q[i] - fq.blocks[b].q[i]) <= 1e-6);
  }
}

TEST_CASE("plot3d: vtkdata multi-bin-2D (C, 2D, 4 variables)") {
  const Plot3dGrid g = ReadPlot3dGrid(kData + "vtkdata_multi-bin-2D.xyz");
  CHECK(g.layout.Describe() == "C binary, little-endian, multi-grid, 2D, float64");
  REQUIRE(g.blocks.size() == 2);
  for (const StructuredBlock& b : g.blocks) {
    CHECK(b.ni == 11);
    CHECK(b.nj == 17);
    CHECK(b.nk == 1);
    CHECK(b.planar);
  }
  CheckBox(g.blocks[0], -7.81575, 0.443918, 0, 8.18898, 0, 0);
  CheckBox(g.blocks[1], -1.00228, 14.3622, 0.496845, 8.32756, 0, 0);
  const Plot3dSolution q = ReadPlot3dSolution(kData + "vtkdata_multi-bin-2D.q", g);
  CHECK(q.ndim == 2);
  REQUIRE(q.blocks.size() == 2);
  for (const Plot3dQBlock& b : q.blocks) {
    CheckHeader(b, 2.95, 0, 2.1e6, 1.3911);
    CHECK(b.nvar == 4);
  }
  CheckVar(q.blocks[0], 0, 0.40666, 2.694);
  CheckVar(q.blocks[0], 1, 0, 2.9059);
  CheckVar(q.blocks[0], 2, -0.00224, 1.8357);
  CheckVar(q.blocks[0], 3, 1.58087, 14.198);
  CheckPstarMach(q.blocks[0], 2, 0.632346, 5.66963, 2.49403);
  CheckVar(q.blocks[1], 0, 0.26623, 1.294);
  CheckVar(q.blocks[1], 1, 0, 2.6371);
  CheckVar(q.blocks[1], 2, -0.072262, 0.93937);
  CheckVar(q.blocks[1], 3, 1.07447, 7.1636);
  CheckPstarMach(q.blocks[1], 2, 0.42493, 1.95837, 2.47535);
  // 2D conversion: w = 0
  ReferenceState ref;
  ref.T_inf_K = 288.15;
  ref.p_inf_Pa = 101325;
  const NodalGas gas = ConvertQ(q, 0, ref, nullptr);
  CHECK(gas.size() == 187);
  CHECK(gas.vz_mps[5] == 0);
}

TEST_CASE("plot3d: DescribePlot3d") {
  const Plot3dGrid g = ReadPlot3dGrid(kData + "vtkdata_multi-bin.xyz");
  const Plot3dSolution q = ReadPlot3dSolution(kData + "vtkdata_multi-bin.q", g);
  const std::string text = DescribePlot3d(g, {q}, {});
  CHECK(Has(text, "Fortran unformatted, 4-byte markers, little-endian, multi-grid, 3D, float64"));
  CHECK(Has(text, "blocks: 2"));
  CHECK(Has(text, "block 1: 8 x 12 x 12"));
  CHECK(Has(text, "x [-7.81575, 0.443918]"));
  CHECK(Has(text, "header fsmach 2.95, alpha 0 deg, re 2.1e+06, time 1.3911"));
  CHECK(Has(text, "q5 [1.10715, 24.0777]"));
  CHECK(Has(text, "p* (gamma 1.4) [0.442859, 9.60509], Mach [")) ;
  CHECK(Has(text, "3.08381]"));
}

// --- detection --------------------------------------------------------------------

std::string MakeBytes(std::initializer_list<unsigned> b) {
  std::string s;
  for (unsigned v : b) s += static_cast<char>(v);
  return s;
}

TEST_CASE("plot3d: the ambiguous 24-byte C file of §1.3") {
  TempDir dir("p3d");
  const std::string path = dir.Write("amb.x", MakeBytes({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0xf0, 0x3f, 0, 0, 0, 0, 0, 0, 0, 0x40}));
  const std::string msg = Message([&] { ReadPlot3dGrid(path); });
  INFO(msg);
  CHECK(Has(msg, path));
  CHECK(Has(msg, "AMBIGUOUS"));
  CHECK(Has(msg, "size 24 B"));
  CHECK(Has(msg, "01000000 01000000 01000000 0000f03f"));
  CHECK(Has(msg, "C binary, little-endian, single-grid, 3D, float32"));
  CHECK(Has(msg, "C binary, little-endian, single-grid, 2D, float64"));
  CHECK(Has(msg, "dropped as implausible: [C binary, little-endian, multi-grid, 2D, float32, iblank"));
  // hints resolve it; validation still runs
  Plot3dHints h;
  h.ndim = 3;
  const Plot3dGrid g = ReadPlot3dGrid(path, h);
  CHECK(g.layout.Describe() == "C binary, little-endian, single-grid, 3D, float32");
  CHECK(g.blocks[0].p_W[0].x == 1.875);
  h.ndim = 2;
  h.real_bytes = 8;
  CHECK(ReadPlot3dGrid(path, h).layout.real_bytes == 8);
  // hints that fit nothing
  Plot3dHints bad;
  bad.encoding = Plot3dEncoding::kFortran;
  const std::string m2 = Message([&] { ReadPlot3dGrid(path, bad); });
  CHECK(Has(m2, "UNRECOGNISED"));
  CHECK(Has(m2, "no layout matches the hints (Fortran)"));
}

TEST_CASE("plot3d: unrecognised files report size, first bytes and the best walk") {
  TempDir dir("p3d");
  const std::string path = dir.Write("junk.x", MakeBytes({0x10, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  const std::string msg = Message([&] { ReadPlot3dGrid(path); });
  INFO(msg);
  CHECK(Has(msg, "UNRECOGNISED"));
  CHECK(Has(msg, "size 13 B"));
  CHECK(Has(msg, "10000000 01020304"));
  CHECK(Has(msg, "best Fortran walk"));
  CHECK(Has(Message([&] { ReadPlot3dGrid(dir.Write("empty.x", "")); }), "empty"));
  CHECK(Has(Message([&] { ReadPlot3dGrid(dir / "missing.x"); }), "cannot open"));
  CHECK(Has(Message([&] { ReadPlot3dGrid(dir.Write("meta.p3d", "{\"filenames\": []}")); }), "meta file"));
}

TEST_CASE("plot3d: 64-bit integer files are reported as unsupported") {
  TempDir dir("p3d");
  // ngrid and dims as int64 in 4-byte-marker records
  std::string rec0(8, '\0');
  rec0[0] = 1;
  std::string body;
  auto marker = [](std::int32_t n) { return std::string(reinterpret_cast<const char*>(&n), 4); };
  body += marker(8) + rec0 + marker(8);
  std::string dims;
  for (std::int64_t d : {2, 2, 2}) dims += std::string(reinterpret_cast<const char*>(&d), 8);
  body += marker(24) + dims + marker(24);
  std::string xyz(8 * 3 * 8, '\0');
  body += marker(static_cast<std::int32_t>(xyz.size())) + xyz + marker(static_cast<std::int32_t>(xyz.size()));
  const std::string msg = Message([&] { ReadPlot3dGrid(dir.Write("i8.x", body)); });
  CHECK(Has(msg, "64-bit integers"));
  CHECK(Has(msg, "unsupported"));
}

TEST_CASE("plot3d: Fortran sub-records, gfortran's example words (docs/field_formats.md §1.1)") {
  P3dFormat f;
  f.max_subrecord = 16;
  P3dEmitter e(f);
  for (int i = 1; i <= 20; ++i) e.Int(i * i);
  e.EndRecord();
  const std::string s = e.Finish();
  REQUIRE(s.size() == 5 * 24);
  std::vector<std::int32_t> w(s.size() / 4);
  std::memcpy(w.data(), s.data(), s.size());
  const std::vector<std::int32_t> expected = {-16, 1,   4,   9,   16,  16,  -16, 25,  36,  49,  64,  -16,
                                              -16, 81,  100, 121, 144, -16, -16, 169, 196, 225, 256, -16,
                                              16,  289, 324, 361, 400, -16};
  CHECK(w == expected);
  const plot3d::Bytes bytes(s.begin(), s.end());
  plot3d::Record rec;
  std::string why;
  REQUIRE(plot3d::ReadRecord(bytes, 0, ByteOrder::kLittle, 4, &rec, &why));
  CHECK(rec.length == 80);
  CHECK(rec.segs.size() == 5);
  CHECK(rec.end_offset == 120);
  plot3d::ByteCursor c(bytes, rec.segs, ByteOrder::kLittle, "x", "");
  for (int i = 1; i <= 20; ++i) CHECK(c.I32() == i * i);
  // m = 8 rejects negative leaders; a wrong trailer is named
  CHECK_FALSE(plot3d::ReadRecord(bytes, 0, ByteOrder::kLittle, 8, &rec, &why));
  plot3d::Bytes broken = bytes;
  broken[20] = 17;
  CHECK_FALSE(plot3d::ReadRecord(broken, 0, ByteOrder::kLittle, 4, &rec, &why));
  CHECK(Has(why, "trailing marker 17 at byte 20"));
}

// --- round trips of every variant ----------------------------------------------------

void CheckSameGrid(const std::vector<StructuredBlock>& a, const std::vector<StructuredBlock>& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t g = 0; g < a.size(); ++g) {
    CHECK(a[g].ni == b[g].ni);
    CHECK(a[g].nj == b[g].nj);
    CHECK(a[g].nk == b[g].nk);
    CHECK(a[g].planar == b[g].planar);
    CHECK(a[g].iblank == b[g].iblank);
    REQUIRE(a[g].p_W.size() == b[g].p_W.size());
    bool same = true;
    for (std::size_t i = 0; i < a[g].p_W.size(); ++i) {
      same = same && a[g].p_W[i].x == b[g].p_W[i].x && a[g].p_W[i].y == b[g].p_W[i].y && a[g].p_W[i].z == b[g].p_W[i].z;
    }
    CHECK(same);
  }
}

struct Variant {
  P3dFormat f;
  bool iblank = false;
  int q_real_bytes = 0;  // 0: as the grid
};

std::string Name(const Variant& v) {
  Plot3dLayout l;
  l.encoding = v.f.encoding;
  l.byte_order = v.f.order;
  l.marker_bytes = v.f.encoding == Plot3dEncoding::kFortran ? v.f.marker_bytes : 0;
  l.multi = v.f.multi;
  l.ndim = v.f.ndim;
  l.real_bytes = v.f.real_bytes;
  l.iblank = v.iblank;
  l.planes = v.f.planes;
  return l.Describe() + (v.f.max_subrecord ? ", sub-records of " + std::to_string(v.f.max_subrecord) : "") +
         (v.f.commas ? ", commas" : "") + (v.f.d_exponents ? ", D" : "") + (v.f.repeats ? ", r*v" : "") +
         (v.q_real_bytes ? ", Q float" + std::to_string(8 * v.q_real_bytes) : "");
}

void RoundTrip(const Variant& v, const TempDir& dir) {
  INFO(Name(v));
  const std::vector<StructuredBlock> blocks = MakeBlocks(v.f.ndim, v.iblank, v.f.multi);
  const std::string gpath = dir.Write("g.x", WriteP3dGrid(blocks, v.f, v.iblank));
  Plot3dGrid g;
  try {
    g = ReadPlot3dGrid(gpath);
  } catch (const InputError& e) {
    FAIL_CHECK(e.what());
    return;
  }
  CHECK(g.layout.encoding == v.f.encoding);
  CHECK(g.layout.multi == v.f.multi);
  CHECK(g.layout.ndim == v.f.ndim);
  CHECK(g.layout.iblank == v.iblank);
  CHECK(g.layout.planes == v.f.planes);
  if (v.f.encoding != Plot3dEncoding::kAscii) {
    CHECK(g.layout.byte_order == v.f.order);
    CHECK(g.layout.real_bytes == v.f.real_bytes);
  }
  if (v.f.encoding == Plot3dEncoding::kFortran) {
    CHECK(g.layout.marker_bytes == v.f.marker_bytes);
    CHECK(g.layout.subrecords == (v.f.max_subrecord > 0));
  }
  CheckSameGrid(g.blocks, blocks);

  P3dFormat qf = v.f;
  if (v.q_real_bytes) qf.real_bytes = v.q_real_bytes;
  const std::vector<Plot3dQBlock> q = MakeQ(blocks, v.f.ndim);
  const Plot3dSolution s = ReadPlot3dSolution(dir.Write("g.q", WriteP3dQ(q, qf)), g);
  CHECK(s.warnings.empty());
  CHECK_FALSE(s.overflow);
  if (v.f.encoding != Plot3dEncoding::kAscii) CHECK(s.layout.real_bytes == qf.real_bytes);
  REQUIRE(s.blocks.size() == q.size());
  for (std::size_t b = 0; b < q.size(); ++b) {
    CHECK(s.blocks[b].nvar == q[b].nvar);
    CHECK(s.blocks[b].q == q[b].q);
    CHECK(s.blocks[b].time == q[b].time);
    CHECK(s.blocks[b].alpha_deg == 2.5);
    CHECK(s.blocks[b].iblank == blocks[b].iblank);
  }

  const std::vector<Plot3dFunctionBlock> fb = MakeF(blocks);
  const Plot3dFunction fn = ReadPlot3dFunction(dir.Write("g.f", WriteP3dFunction(fb, qf)), g);
  CHECK(fn.warnings.empty());
  REQUIRE(fn.blocks.size() == fb.size());
  for (std::size_t b = 0; b < fb.size(); ++b) {
    CHECK(fn.blocks[b].nvar == fb[b].nvar);
    CHECK(fn.blocks[b].f == fb[b].f);
  }
}

TEST_CASE("plot3d: round trip of every binary variant") {
  TempDir dir("p3d");
  int count = 0;
  for (Plot3dEncoding enc : {Plot3dEncoding::kFortran, Plot3dEncoding::kC}) {
    for (ByteOrder order : {ByteOrder::kLittle, ByteOrder::kBig}) {
      for (int m : {4, 8}) {
        if (enc == Plot3dEncoding::kC && m == 8) continue;
        for (bool multi : {true, false}) {
          for (int ndim : {3, 2}) {
            for (int p : {4, 8}) {
              for (bool ib : {false, true}) {
                Variant v;
                v.f.encoding = enc;
                v.f.order = order;
                v.f.marker_bytes = m;
                v.f.multi = multi;
                v.f.ndim = ndim;
                v.f.real_bytes = p;
                v.iblank = ib;
                RoundTrip(v, dir);
                ++count;
              }
            }
          }
        }
      }
    }
  }
  CHECK(count == 96);
}

TEST_CASE("plot3d: round trip of PLANES, sub-records and mixed precision") {
  TempDir dir("p3d");
  for (int m : {4, 8}) {
    for (bool ib : {false, true}) {
      Variant v;
      v.f.marker_bytes = m;
      v.f.planes = true;
      v.f.order = m == 4 ? ByteOrder::kBig : ByteOrder::kLittle;
      v.iblank = ib;
      RoundTrip(v, dir);
      v.f.multi = false;
      RoundTrip(v, dir);
    }
  }
  // sub-records: 16 (aligned) and 10 / 7 bytes, where values straddle the boundaries
  for (int sub : {16, 10, 7}) {
    for (int p : {4, 8}) {
      Variant v;
      v.f.max_subrecord = sub;
      v.f.real_bytes = p;
      v.iblank = true;
      v.f.order = sub == 7 ? ByteOrder::kBig : ByteOrder::kLittle;
      RoundTrip(v, dir);
      v.f.planes = true;
      RoundTrip(v, dir);
    }
  }
  // f64 grid with f32 Q, f32 grid with f64 Q (Fortran and C)
  for (Plot3dEncoding enc : {Plot3dEncoding::kFortran, Plot3dEncoding::kC}) {
    Variant v;
    v.f.encoding = enc;
    v.f.real_bytes = 8;
    v.q_real_bytes = 4;
    RoundTrip(v, dir);
    v.f.real_bytes = 4;
    v.q_real_bytes = 8;
    RoundTrip(v, dir);
  }
}

TEST_CASE("plot3d: round trip of ASCII variants") {
  TempDir dir("p3d");
  for (bool multi : {true, false}) {
    for (int ndim : {3, 2}) {
      for (bool ib : {false, true}) {
        for (int style = 0; style < 3; ++style) {
          Variant v;
          v.f.encoding = Plot3dEncoding::kAscii;
          v.f.multi = multi;
          v.f.ndim = ndim;
          v.iblank = ib;
          v.f.commas = style == 1;
          v.f.d_exponents = style >= 1;
          v.f.repeats = style == 2;
          RoundTrip(v, dir);
        }
      }
    }
  }
}

TEST_CASE("plot3d: ASCII tokens are strict") {
  TempDir dir("p3d");
  // D exponents, r*v repeats and commas: a single 1 x 1 x 2 grid
  const Plot3dGrid g = ReadPlot3dGrid(dir.Write("ok.x", "1,1,2\n 0.5D+00 2*1.25d0 , -3.0E-1 2*+7.5\n"));
  CHECK(g.layout.Describe() == "ASCII, single-grid, 3D");
  REQUIRE(g.blocks.size() == 1);
  CHECK(g.blocks[0].p_W[0].x == 0.5);
  CHECK(g.blocks[0].p_W[1].x == 1.25);
  CHECK(g.blocks[0].p_W[0].y == 1.25);
  CHECK(g.blocks[0].p_W[1].y == -0.3);
  CHECK(g.blocks[0].p_W[1].z == 7.5);
  // fused fields and a dropped E are hard errors naming the line
  const std::string fused = Message([&] { ReadPlot3dGrid(dir.Write("fused.x", "1 1 1\n0.5 0.25\n-0.1E+01-0.2E+01\n")); });
  INFO(fused);
  CHECK(Has(fused, "fused.x:3:"));
  CHECK(Has(fused, "-0.1E+01-0.2E+01"));
  CHECK(Has(Message([&] { ReadPlot3dGrid(dir.Write("e.x", "1 1 1\n0.5 0.25 0.1-100\n")); }), "0.1-100"));
  CHECK(Has(Message([&] { ReadPlot3dGrid(dir.Write("null.x", "1 1 1\n3*\n")); }), "null value"));
  const std::string cnt = Message([&] { ReadPlot3dGrid(dir.Write("cnt.x", "1 1 1 0.5 0.5 0.5 0.5\n")); });
  INFO(cnt);
  CHECK(Has(cnt, "UNRECOGNISED"));
  double v = 0;
  CHECK(plot3d::ParseRealLiteral("1.5d-3", &v));
  CHECK(v == 1.5e-3);
  CHECK_FALSE(plot3d::ParseRealLiteral("1.5e", &v));
  CHECK_FALSE(plot3d::ParseRealLiteral("+-1", &v));
  std::int64_t n = 0;
  CHECK(plot3d::ParseIntLiteral("+12", &n));
  CHECK_FALSE(plot3d::ParseIntLiteral("1.0", &n));
  // ASCII Q: extra tokens warn, missing ones are an error
  const Plot3dSolution q = ReadPlot3dSolution(dir.Write("ok.q", "1 1 2 0.5 0 1e5 0 10*1.0 99\n"), g);
  REQUIRE(q.warnings.size() == 1);
  CHECK(Has(q.warnings[0], "1 extra values"));
  CHECK(Has(Message([&] { ReadPlot3dSolution(dir.Write("short.q", "1 1 2 0.5 0 1e5 0 9*1.0\n"), g); }), "ends early"));
}

// --- iblank, OVERFLOW, function files, meta ------------------------------------------------

TEST_CASE("plot3d: iblank values 1, 0, -n, 2 are preserved and counted") {
  TempDir dir("p3d");
  P3dFormat f;
  std::vector<StructuredBlock> blocks = MakeBlocks(3, true, true);
  blocks[1].iblank[3] = 7;  // solver specific: warned once
  const Plot3dGrid g = ReadPlot3dGrid(dir.Write("ib.x", WriteP3dGrid(blocks, f, true)));
  CHECK(g.layout.iblank);
  CHECK(g.blocks[0].iblank[0] == 1);
  CHECK(g.blocks[0].iblank[1] == 0);
  CHECK(g.blocks[0].iblank[2] == -2);
  CHECK(g.blocks[0].iblank[3] == 2);
  CHECK(g.blocks[1].iblank == blocks[1].iblank);
  REQUIRE(g.warnings.size() == 1);
  CHECK(Has(g.warnings[0], "block 1: 1 iblank values outside"));
  const std::string text = DescribePlot3d(g, {}, {});
  CHECK(Has(text, "iblank: field 6, hole 6, fringe 6, wall 6"));
  CHECK(Has(text, "other 1"));
  // blanked points do not count as non-normalised
  std::vector<Plot3dQBlock> q = MakeQ(blocks, 3);
  for (std::size_t i = 0; i < q[0].num_points(); ++i) {
    if (blocks[0].iblank[i] == 0) q[0].q[i] = 0;  // q1 = 0 only at holes
  }
  const Plot3dSolution s = ReadPlot3dSolution(dir.Write("ib.q", WriteP3dQ(q, f)), g);
  ReferenceState ref;
  ref.T_inf_K = 300;
  ref.p_inf_Pa = 1e5;
  CHECK_NOTHROW(ConvertQ(s, 0, ref, nullptr));
}

TEST_CASE("plot3d: OVERFLOW Q header, nvar from the record and pointwise gamma") {
  TempDir dir("p3d");
  P3dFormat f;
  f.real_bytes = 8;
  const std::vector<StructuredBlock> blocks = MakeBlocks(3, false, true);
  const Plot3dGrid g = ReadPlot3dGrid(dir.Write("o.x", WriteP3dGrid(blocks, f, false)));
  std::vector<Plot3dQBlock> q = MakeQ(blocks, 3, 6);
  for (Plot3dQBlock& b : q) {
    b.gaminf = 1.3;
    b.beta_deg = 1.5;
    b.tinf_R = 518.67;
    b.overflow_fsmach = 0.8;
    const std::size_t n = b.num_points();
    for (std::size_t i = 0; i < n; ++i) {
      // free stream: q1 = 1, V* = (M, 0, 0), p* = 1/gamma with gamma = 1.3 in q6
      b.q[i] = 1;
      b.q[n + i] = 0.8;
      b.q[2 * n + i] = 0;
      b.q[3 * n + i] = 0;
      b.q[4 * n + i] = (1 / 1.3) / 0.3 + 0.5 * 0.64;
      b.q[5 * n + i] = 1.3;
    }
  }
  for (int real : {8, 4}) {
    P3dFormat qf = f;
    qf.real_bytes = real;
    const Plot3dSolution s = ReadPlot3dSolution(dir.Write("o.q", WriteP3dQ(q, qf, true, 0)), g);
    CHECK(s.overflow);
    CHECK(s.nq == 6);
    CHECK(s.nqc == 0);
    CHECK(s.layout.real_bytes == real);
    REQUIRE(s.blocks.size() == 2);
    CHECK(s.blocks[1].nvar == 6);
    CHECK(s.blocks[1].beta_deg == 1.5);
    CHECK(static_cast<float>(s.blocks[1].tinf_R) == static_cast<float>(518.67));
    CHECK(static_cast<float>(HeaderMach(s.blocks[1])) == 0.8f);
    if (real == 8) {
      CHECK(s.blocks[1].q == q[1].q);
      ReferenceState ref;
      ref.T_inf_K = 288.15;
      ref.p_inf_Pa = 101325;
      std::vector<std::string> warnings;
      const NodalGas gas = ConvertQ(s, 1, ref, &warnings);
      // GAMINF 1.3: p* = 1/1.3 -> p = p* rho a^2 = p_inf; a = a_inf = sqrt(1.3 R T)
      CHECK(std::abs(gas.p_Pa[0] / 101325 - 1) < 1e-12);
      CHECK(std::abs(gas.a_mps[0] / std::sqrt(1.3 * 287.05 * 288.15) - 1) < 1e-12);
      CHECK(std::abs(gas.T_K[0] / 288.15 - 1) < 1e-12);
      CHECK(warnings.empty());
      ref.mach_inf = 0.9;
      const std::vector<std::string> fs = CheckFreeStream(g, s, ref);
      REQUIRE(!fs.empty());
      CHECK(Has(fs[0], "differs from the header"));
    }
  }
  // NQC > 0: temperature out of scope
  const Plot3dSolution s2 = ReadPlot3dSolution(dir.Write("o2.q", WriteP3dQ(q, f, true, 3)), g);
  CHECK(s2.nqc == 3);
  ReferenceState ref;
  ref.T_inf_K = 288.15;
  ref.p_inf_Pa = 101325;
  CHECK(Has(Message([&] { ConvertQ(s2, 0, ref, nullptr); }), "NQC"));
}

TEST_CASE("plot3d: free-stream check is quiet on a free stream") {
  TempDir dir("p3d");
  P3dFormat f;
  const std::vector<StructuredBlock> blocks = MakeBlocks(3, false, false);
  const Plot3dGrid g = ReadPlot3dGrid(dir.Write("fs.x", WriteP3dGrid(blocks, f, false)));
  std::vector<Plot3dQBlock> q = MakeQ(blocks, 3);
  const std::size_t n = q[0].num_points();
  for (std::size_t i = 0; i < n; ++i) {
    q[0].q[i] = 1;
    q[0].q[n + i] = 0.5;
    q[0].q[2 * n + i] = q[0].q[3 * n + i] = 0;
    q[0].q[4 * n + i] = 1 / (1.4 * 0.4) + 0.125;
  }
  const Plot3dSolution s = ReadPlot3dSolution(dir.Write("fs.q", WriteP3dQ(q, f)), g);
  ReferenceState ref;
  ref.T_inf_K = 288.15;
  ref.p_inf_Pa = 101325;
  CHECK(CheckFreeStream(g, s, ref).empty());
}

// --- the free-stream box (§1.5) ------------------------------------------------------

struct PadInMemory {
  Plot3dGrid grid;
  Plot3dSolution q;
};
PadInMemory Pad() {
  FreeStreamPad pad = MakeFreeStreamPad();
  PadInMemory p;
  p.grid.path = "pad.x";
  p.grid.blocks = std::move(pad.grid);
  p.q.path = "pad.q";
  p.q.ndim = 3;
  p.q.blocks = std::move(pad.q);
  return p;
}

FreeStreamBox GridBox(const Vec3d& lo_grid, const Vec3d& hi_grid, const std::string& name = "box") {
  FreeStreamBox box;
  box.lo_grid = lo_grid;
  box.hi_grid = hi_grid;
  box.name = name;
  return box;
}

ReferenceState SeaLevel() {
  ReferenceState ref;
  ref.T_inf_K = 288.15;
  ref.p_inf_Pa = 101325;
  return ref;
}

std::size_t CountHaving(const std::vector<std::string>& lines, const std::string& what) {
  return static_cast<std::size_t>(std::count_if(lines.begin(), lines.end(), [&](const std::string& l) { return Has(l, what); }));
}

TEST_CASE("plot3d: free-stream box: the medians come from the user's box, not the disturbed outer faces") {
  PadInMemory pad = Pad();
  ReferenceState ref = SeaLevel();
  // without a box: the jet on block 0's faces warns for q1, p* and |V*|; block 1's faces are free stream
  const std::vector<std::string> faces = CheckFreeStream(pad.grid, pad.q, ref);
  CHECK(faces.size() == 3);
  CHECK(CountHaving(faces, "pad.q: block 0: outer-face median") == 3);
  std::vector<std::string> converted;
  ConvertQ(pad.q, 0, ref, &converted);
  CHECK(converted.size() == 3);

  SUBCASE("a box in block 0's free-stream interior is quiet, and ConvertQ leaves the medians to it") {
    ref.freestream_box = GridBox({0.5, 0.5, 0.5}, {4.5, 4.5, 4.5});
    CHECK(CheckFreeStreamBox(pad.grid, pad.q, ref).empty());
    CHECK(CheckFreeStream(pad.grid, pad.q, ref).empty());
    std::vector<std::string> w;
    ConvertQ(pad.q, 0, ref, &w);
    CHECK(w.empty());
  }
  SUBCASE("a box over the jet warns, naming the box and how many points it holds") {
    ref.freestream_box = GridBox({-0.5, -0.5, -0.5}, {0.5, 5.5, 5.5}, "field.reference.freestream_box");
    const std::vector<std::string> w = CheckFreeStreamBox(pad.grid, pad.q, ref);
    CHECK(w.size() == 3);
    CHECK(CountHaving(w, "pad.q: field.reference.freestream_box (36 valid points) median") == 3);
    CHECK(CountHaving(w, "q1 = 0.3,") == 1);
    CHECK(CountHaving(w, "|V*| = 2, expected about 0.5 (M-infinity)") == 1);
    CHECK(CountHaving(w, "p* = 1, expected about 0.714286") == 1);
    CHECK(CheckFreeStream(pad.grid, pad.q, ref) == w);
  }
  SUBCASE("the box pools the blocks") {
    // block 1 (64 free-stream points) outvotes block 0's jet face (36)
    ref.freestream_box = GridBox({-4.5, -0.5, -0.5}, {0.5, 5.5, 5.5});
    CHECK(CheckFreeStreamBox(pad.grid, pad.q, ref).empty());
    // block 1's slab at x = -1 (16 points) does not
    ref.freestream_box = GridBox({-1.5, -0.5, -0.5}, {0.5, 5.5, 5.5});
    const std::vector<std::string> w = CheckFreeStreamBox(pad.grid, pad.q, ref);
    CHECK(w.size() == 3);
    CHECK(CountHaving(w, "box (52 valid points)") == 3);
  }
  SUBCASE("blanked points are not sampled; a box without a valid point is an error at the box's key") {
    // blank the jet: the whole of block 0 then holds only its free-stream interior
    Plot3dQBlock& b0 = pad.q.blocks[0];
    b0.iblank.assign(b0.num_points(), 1);
    for (std::size_t i = 0; i < b0.num_points(); ++i) {
      if (b0.q[i] == kPadJet.q1) b0.iblank[i] = 0;
    }
    pad.grid.blocks[0].iblank = b0.iblank;
    ref.freestream_box = GridBox({-0.5, -0.5, -0.5}, {5.5, 5.5, 5.5}, "field.reference.freestream_box");
    ref.freestream_box->where = FileLoc{"case.toml", 12};
    CHECK(CheckFreeStreamBox(pad.grid, pad.q, ref).empty());
    // the face x = 0 is all blanked
    ref.freestream_box->hi_grid.x = 0.5;
    const std::string msg = Message([&] { CheckFreeStreamBox(pad.grid, pad.q, ref); });
    CHECK(msg.rfind("case.toml:12: field.reference.freestream_box: no valid grid point of pad.q inside the box x [-0.5, 0.5]", 0) == 0);
    CHECK(Has(msg, "grid coordinates and units"));
    CHECK(Has(msg, "the valid points span x [-4, 4] y [0, 4] z [0, 4]"));
    CHECK(Has(Message([&] { CheckFreeStream(pad.grid, pad.q, ref); }), "no valid grid point"));
  }
}

TEST_CASE("plot3d: free-stream box: a 2D grid serves every z, whatever the box's z range") {
  Plot3dGrid grid;
  grid.path = "flat.x";
  StructuredBlock b;
  b.ni = b.nj = 5;
  b.planar = true;
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) b.p_W.push_back({static_cast<double>(i), static_cast<double>(j), 0.0});
  grid.blocks.push_back(b);
  Plot3dSolution s;
  s.path = "flat.q";
  s.ndim = 2;
  Plot3dQBlock q;
  q.ni = q.nj = 5;
  q.fsmach = 0.5;
  q.nvar = 4;
  q.q.assign(4 * q.num_points(), 0.0);
  // free stream at x <= 2, the jet beyond
  for (std::size_t i = 0; i < q.num_points(); ++i) SetPadState(&q, 2, i, b.p_W[i].x <= 2 ? kPadFreeStream : kPadJet);
  s.blocks.push_back(q);
  ReferenceState ref = SeaLevel();
  ref.freestream_box = GridBox({-1, -1, 10}, {2.5, 5, 20});
  CHECK(CheckFreeStreamBox(grid, s, ref).empty());
  ref.freestream_box->lo_grid.x = 2.5;
  ref.freestream_box->hi_grid.x = 5;
  CHECK(CheckFreeStreamBox(grid, s, ref).size() == 3);
}

TEST_CASE("plot3d: meta file (.p3d JSON)") {
  TempDir dir("p3d");
  const std::string path = dir.Write("case.p3d", R"({
    "auto-detect-format": false, "byte-order": "big", "precision": 32, "multi-grid": false,
    "format": "binary", "language": "C", "blanking": false, "2D": false, "R": 8.314, "gamma": 1.3,
    "filenames": [ {"time": 0.5, "xyz": "combxyz.bin", "q": "combq.bin"},
                   {"time": 1.5, "xyz": "/abs/g.x", "function": "f.fun"} ] })");
  CHECK(IsPlot3dMetaFile(path));
  const Plot3dMeta m = ReadPlot3dMeta(path);
  CHECK(m.hints.byte_order == ByteOrder::kBig);
  CHECK(m.hints.real_bytes == 4);
  CHECK(m.hints.multi == false);
  CHECK(m.hints.encoding == Plot3dEncoding::kC);
  CHECK(m.hints.iblank == false);
  CHECK(m.hints.ndim == 3);
  CHECK(m.R == 8.314);
  CHECK(m.gamma == 1.3);
  REQUIRE(m.files.size() == 2);
  CHECK(m.files[0].time == 0.5);
  CHECK(m.files[0].xyz == dir / "combxyz.bin");
  CHECK(m.files[0].q == dir / "combq.bin");
  CHECK(m.files[0].function.empty());
  CHECK(m.files[1].xyz == "/abs/g.x");
  CHECK(m.files[1].function == dir / "f.fun");
  // the hints read the sample
  const Plot3dGrid g = ReadPlot3dGrid(kData + "vtkdata_combxyz.bin", m.hints);
  CHECK(g.blocks[0].ni == 57);
  // auto-detect ignores the layout keys
  const Plot3dMeta a = ReadPlot3dMeta(dir.Write("a.p3d", R"({"auto-detect-format": true, "precision": 64, "filenames": []})"));
  CHECK_FALSE(a.hints.real_bytes.has_value());
  CHECK(Has(Message([&] { ReadPlot3dMeta(dir.Write("b.p3d", "{\"precision\": 16}")); }), "precision"));
  CHECK(Has(Message([&] { ReadPlot3dMeta(dir.Write("c.p3d", "{\"filenames\": [ {\"q\": \"x\"} ]}")); }), "no 'xyz'"));
  CHECK(Has(Message([&] { ReadPlot3dMeta(dir.Write("d.p3d", "{ nope")); }), "d.p3d"));
  CHECK_FALSE(IsPlot3dMetaFile(kData + "mayavi_tiny.xyz"));
}

TEST_CASE("plot3d: function file describe") {
  TempDir dir("p3d");
  P3dFormat f;
  const std::vector<StructuredBlock> blocks = MakeBlocks(3, false, true);
  const Plot3dGrid g = ReadPlot3dGrid(dir.Write("f.x", WriteP3dGrid(blocks, f, false)));
  const Plot3dFunction fn = ReadPlot3dFunction(dir.Write("f.f", WriteP3dFunction(MakeF(blocks), f)), g);
  const std::string text = DescribePlot3d(g, {}, {fn});
  CHECK(Has(text, "block 1: 3 functions"));
  CHECK(Has(text, "f1 [-2.5, 0.375]"));
}

// --- errors ------------------------------------------------------------------------------

TEST_CASE("plot3d: trailing bytes: never in grids, padding in Q files") {
  TempDir dir("p3d");
  const std::string grid = ReadText(kData + "mayavi_tiny.xyz");
  const std::string msg = Message([&] { ReadPlot3dGrid(dir.Write("extra.xyz", grid + '\0')); });
  CHECK(Has(msg, "extra.xyz"));
  CHECK(Has(msg, "UNRECOGNISED"));
  const std::string cgrid = ReadText(kData + "vtkdata_multi-bin-C.xyz");
  CHECK(Has(Message([&] { ReadPlot3dGrid(dir.Write("extra.bin", cgrid + '\0')); }), "UNRECOGNISED"));

  const Plot3dGrid g = ReadPlot3dGrid(kData + "mayavi_tiny.xyz");
  const Plot3dSolution q = ReadPlot3dSolution(dir.Write("pad.q", ReadText(kData + "mayavi_tiny.q") + std::string(8, '\0')), g);
  REQUIRE(q.warnings.size() == 1);
  CHECK(Has(q.warnings[0], "8 trailing zero bytes"));
  CHECK(q.blocks[4].q[0] == 0.9f);
  const Plot3dGrid cg = ReadPlot3dGrid(kData + "vtkdata_combxyz.bin");
  const Plot3dSolution cq = ReadPlot3dSolution(dir.Write("pad.bin", ReadText(kData + "vtkdata_combq.bin") + std::string(12, '\0')), cg);
  REQUIRE(cq.warnings.size() == 1);
  CHECK(Has(cq.warnings[0], "12 trailing zero bytes"));
}

TEST_CASE("plot3d: truncated files name the file") {
  TempDir dir("p3d");
  for (const char* name : {"mayavi_tiny.xyz", "vtkdata_multi-bin.xyz", "vtkdata_multi-bin-C.xyz", "vtkdata_combxyz.bin",
                           "vtkdata_multi-ascii.xyz"}) {
    const std::string full = ReadText(kData + name);
    // ASCII: cut before the last token (a cut inside a number still parses)
    const std::size_t last = Has(name, "ascii") ? full.find_last_of(" \n", full.find_last_not_of(" \r\n")) : full.size() - 1;
    for (std::size_t cut : {std::size_t{3}, full.size() / 2, last}) {
      const std::string path = dir.Write(std::string("cut_") + name, full.substr(0, cut));
      const std::string msg = Message([&] { ReadPlot3dGrid(path); });
      INFO(name << " cut at " << cut << ": " << msg);
      CHECK(Has(msg, path));
    }
  }
  const Plot3dGrid g = ReadPlot3dGrid(kData + "vtkdata_multi-bin.xyz");
  const std::string q = ReadText(kData + "vtkdata_multi-bin.q");
  for (std::size_t cut : {std::size_t{2}, std::size_t{40}, q.size() - 4}) {
    const std::string path = dir.Write("cut.q", q.substr(0, cut));
    const std::string msg = Message([&] { ReadPlot3dSolution(path, g); });
    INFO(msg);
    CHECK(Has(msg, path));
    CHECK(Has(msg, "record"));
  }
  const Plot3dGrid cg = ReadPlot3dGrid(kData + "vtkdata_multi-bin-C.xyz");
  const std::string cq = ReadText(kData + "vtkdata_multi-bin-C.q");
  const std::string msg = Message([&] { ReadPlot3dSolution(dir.Write("cut_c.q", cq.substr(0, cq.size() - 100)), cg); });
  CHECK(Has(msg, "cut_c.q"));
  CHECK(Has(msg, "truncated"));
}

TEST_CASE("plot3d: Q and function files must match the grid") {
  TempDir dir("p3d");
  const Plot3dGrid tiny = ReadPlot3dGrid(kData + "mayavi_tiny.xyz");
  const std::string m1 = Message([&] { ReadPlot3dSolution(kData + "vtkdata_multi-bin.q", tiny); });
  CHECK(Has(m1, "vtkdata_multi-bin.q"));
  CHECK(Has(m1, "does not match the grid's 5 blocks"));
  const Plot3dGrid bin = ReadPlot3dGrid(kData + "vtkdata_multi-bin.xyz");
  P3dFormat f;
  f.real_bytes = 8;
  std::vector<StructuredBlock> other = MakeBlocks(3, false, true);
  const std::string m2 = Message([&] { ReadPlot3dSolution(dir.Write("dims.q", WriteP3dQ(MakeQ(other, 3), f)), bin); });
  CHECK(Has(m2, "dims.q"));
  CHECK(Has(m2, "block 0: 3 x 4 x 2 does not match the grid's 8 x 12 x 12"));
  const Plot3dGrid c = ReadPlot3dGrid(kData + "vtkdata_multi-bin-C.xyz");
  const std::string m3 = Message([&] { ReadPlot3dSolution(kData + "vtkdata_multi-bin-2D.q", c); });
  INFO(m3);
  CHECK(Has(m3, "block 0: dimensions 11 x 17 x 11 do not match the grid's 8 x 12 x 12"));
  CHECK(Has(Message([&] { ReadPlot3dFunction(kData + "vtkdata_multi-bin.q", bin); }), "dimensions"));
}

TEST_CASE("plot3d: non-finite coordinates are errors") {
  TempDir dir("p3d");
  P3dFormat f;
  std::vector<StructuredBlock> blocks = MakeBlocks(3, false, true);
  blocks[1].p_W[5].y = std::numeric_limits<double>::quiet_NaN();
  const std::string msg = Message([&] { ReadPlot3dGrid(dir.Write("nan.x", WriteP3dGrid(blocks, f, false))); });
  CHECK(Has(msg, "nan.x"));
  CHECK(Has(msg, "block 1 point 5 (i, j, k = 1, 2, 0): non-finite"));
}

TEST_CASE("plot3d: non-finite Q and function values are errors naming the file, block and count") {
  TempDir dir("p3d");
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  // (ASCII files cannot hold them: their tokens must be finite numbers)
  for (const Plot3dEncoding enc : {Plot3dEncoding::kFortran, Plot3dEncoding::kC}) {
    P3dFormat f;
    f.encoding = enc;
    const std::vector<StructuredBlock> blocks = MakeBlocks(3, false, true);
    const Plot3dGrid g = ReadPlot3dGrid(dir.Write("nf.x", WriteP3dGrid(blocks, f, false)));
    // block 1 (18 points): 10 NaN densities from point 3 and 2 infinite energies
    std::vector<Plot3dQBlock> q = MakeQ(blocks, 3);
    const std::size_t n = q[1].num_points();
    for (std::size_t i = 3; i < 13; ++i) q[1].q[i] = nan;
    q[1].q[4 * n + 7] = inf;
    q[1].q[4 * n + 8] = -inf;
    const std::string qpath = dir.Write("nf.q", WriteP3dQ(q, f));
    const std::string msg = Message([&] { ReadPlot3dSolution(qpath, g); });
    INFO(static_cast<int>(enc) << ": " << msg);
    CHECK(msg == qpath + ": block 1: 12 non-finite values at points the grid does not blank (q1: 10 NaN; q5: 2 "
                         "infinite), the first at point 3 (i, j, k = 1, 1, 0): expected finite solution values");
    // a function file likewise
    std::vector<Plot3dFunctionBlock> fn = MakeF(blocks);
    fn[1].f[2 * n + 5] = nan;  // f3 of block 1
    const std::string fpath = dir.Write("nf.f", WriteP3dFunction(fn, f));
    const std::string fmsg = Message([&] { ReadPlot3dFunction(fpath, g); });
    INFO(fmsg);
    CHECK(Has(fmsg, fpath + ": block 1: 1 non-finite values at points the grid does not blank (f3: 1 NaN)"));
  }
}

TEST_CASE("plot3d: non-finite values at blanked points are counted, and field info reports them") {
  TempDir dir("p3d");
  P3dFormat f;
  const std::vector<StructuredBlock> blocks = MakeBlocks(3, true, true);  // iblank 1, 0, -2, 2 in turn
  const Plot3dGrid g = ReadPlot3dGrid(dir.Write("ib.x", WriteP3dGrid(blocks, f, true)));
  std::vector<Plot3dQBlock> q = MakeQ(blocks, 3);
  for (std::size_t i = 0; i < q[0].num_points(); ++i) {
    if (blocks[0].iblank[i] == 0) q[0].q[i] = std::numeric_limits<double>::quiet_NaN();  // holes: never served
  }
  const Plot3dSolution s = ReadPlot3dSolution(dir.Write("ib.q", WriteP3dQ(q, f)), g);
  CHECK(s.blocks[0].nonfinite_blanked == 6);
  CHECK(s.blocks[1].nonfinite_blanked == 0);
  const std::string text = DescribePlot3d(g, {s}, {});
  CHECK(Has(text, "    non-finite values: 6, all at blanked points (never served)\n"));
  CHECK(Has(text, "    non-finite values: none\n"));
  // one more at a fringe point (iblank -2, served) is an error
  q[0].q[2] = std::numeric_limits<double>::quiet_NaN();
  CHECK(Has(Message([&] { ReadPlot3dSolution(dir.Write("ib2.q", WriteP3dQ(q, f)), g); }),
            "block 0: 1 non-finite values at points the grid does not blank (q1: 1 NaN), the first at point 2"));
}

TEST_CASE("plot3d: garbage and truncations never crash") {
  TempDir dir("p3d");
  std::mt19937 rng(12345);
  std::vector<std::string> seeds;
  for (const char* name : {"mayavi_tiny.xyz", "vtkdata_multi-bin-2D.xyz", "mayavi_tiny.q"}) seeds.push_back(ReadText(kData + name));
  seeds.push_back("2\n1 1 1\n1 1 1\n0.5 0.5 0.5 1 1 1\n");
  const Plot3dGrid tiny = ReadPlot3dGrid(kData + "mayavi_tiny.xyz");
  int errors = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::string s;
    if (trial % 3 == 0) {
      s.resize(rng() % 64);
      for (char& ch : s) ch = static_cast<char>(rng() % 256);
    } else {
      s = seeds[rng() % seeds.size()];
      s = s.substr(0, rng() % (s.size() + 1));
      for (int flips = static_cast<int>(rng() % 4); flips > 0 && !s.empty(); --flips) s[rng() % s.size()] = static_cast<char>(rng() % 256);
    }
    const std::string path = dir.Write("fuzz.bin", s);
    INFO("trial " << trial << ", bytes " << plot3d::Evidence(plot3d::Bytes(s.begin(), s.end())));
    // anything but an InputError naming the file is a failure
    auto attempt = [&](const char* what, const std::function<void()>& f) {
      try {
        f();
      } catch (const InputError& e) {
        ++errors;
        CHECK(Has(e.what(), path));
      } catch (const std::exception& e) {
        const std::string why = std::string(what) + " threw " + e.what();
        FAIL_CHECK(why);
      }
    };
    attempt("grid", [&] { ReadPlot3dGrid(path); });
    attempt("q", [&] { ReadPlot3dSolution(path, tiny); });
    attempt("function", [&] { ReadPlot3dFunction(path, tiny); });
  }
  CHECK(errors > 600);
}

}  // namespace
}  // namespace dtraj::test
