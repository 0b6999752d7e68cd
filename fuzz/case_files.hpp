// The files the case-reading targets (fuzz_case, fuzz_releases_csv,
// fuzz_wind_csv, fuzz_motions_csv) put next to the case, so that a case can
// name them by relative path: a small aero database, a release list, a wind
// table, a [[motions]] time table, an OBJ surface and a .p3d meta file naming
// fortran.xyz and fortran.q (fuzz/plot3d_files.hpp). fuzz/make_seeds.cpp writes seed cases that refer to them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz/fuzz_support.hpp"
#include "io/case_reader.hpp"

namespace dtraj::fuzz {

inline constexpr const char* kCaseAero = R"(dtraj-aero 1
shape fuzz block
provenance fuzz/case_files.hpp
units SI
ref_area 0.02
ref_length 0.1
ref_point 0 0 0
alpha_deg 1 0
beta_deg 1 0
mach 1 0
CX constant -0.5
CY constant 0
CZ constant 0
Cl constant 0
Cm constant 0
Cn constant 0
Clp constant -1
)";

inline constexpr const char* kCaseReleases =
    "id,x,y,z,vx,vy,vz,psi,theta,phi,p,q,r,mass,Ixx,Iyy,Izz\n"
    "a,0,0,60,0,0,0,0,0,0,0,0,0,,,,\n"
    "b,0.5,0,60,3,0,1,30,10,0,0,90,0,4.1,0.004,0.004,0.004\n";

inline constexpr const char* kCaseWind =
    "altitude,vx,vy,vz\n"
    "0,0,0,0\n"
    "10,5,1,0\n"
    "100,12,2,0\n";

inline constexpr const char* kCaseMotions =
    "t,x,y,z,psi,theta,phi\n"
    "0,0,0,10,0,0,0\n"
    "2,0,0,12,0,0,90\n"
    "4,0,0,18,0,0,180\n";

inline constexpr const char* kCaseObj =
    "o deck\n"
    "v -50 -50 0\nv 50 -50 0\nv 50 50 0\nv -50 50 0\n"
    "f 1 2 3 4\n";

inline constexpr const char* kCaseMeta =
    "{\"auto-detect-format\": true, \"filenames\": [{\"time\": 0, \"xyz\": \"fortran.xyz\", \"q\": \"fortran.q\"}]}\n";

// Writes the six files into WorkDir() (once) and returns the case path there.
inline std::string CaseWorkFiles() {
  static const std::string path = [] {
    WriteWorkFile("block.aero", kCaseAero);
    WriteWorkFile("releases.csv", kCaseReleases);
    WriteWorkFile("wind.csv", kCaseWind);
    WriteWorkFile("motions.csv", kCaseMotions);
    WriteWorkFile("deck.obj", kCaseObj);
    WriteWorkFile("series.p3d", kCaseMeta);
    return (WorkDir() / "case.toml").string();
  }();
  return path;
}

// The debris of the fixed cases of the single-file targets: a block of block.aero.
inline constexpr const char* kCaseDebris =
    "[debris]\n"
    "aero = \"block.aero\"\n"
    "mass = 2.0\n"
    "inertia = [0.01, 0.02, 0.025]\n";

// The input written as `file` beside these files, then a case of kCaseDebris
// and `sections` (which name the file) read there; `accepted` sees the case
// when the reader takes it.
template <class Accepted>
void ReadCaseNaming(std::string_view sections, const std::string& file, const std::uint8_t* data, std::size_t size,
                    Accepted&& accepted) {
  const std::string case_path = CaseWorkFiles();
  WriteWorkFile(file, AsText(data, size));
  const std::string text = std::string(kCaseDebris) + std::string(sections);
  Accepts([&] { accepted(ParseCase(text, case_path)); });
}

}  // namespace dtraj::fuzz
