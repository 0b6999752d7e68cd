// CGNS flow solutions as the dimensional gas state (docs/field_formats.md §3.3):
// the SIDS variable names, DataClass and DimensionalUnits (nearest node wins),
// DataConversion, and the reference state of nondimensional solutions.
#include <cmath>
#include <map>
#include <sstream>

#include "io/cgns_file.hpp"

namespace dtraj::cgns {

namespace {

// SI factor of each unit (value_SI = value * factor (+ offset for temperatures)).
double MassFactor(int u) {
  switch (u) {
    case CGNS_ENUMV(Gram): return 1e-3;
    case CGNS_ENUMV(Slug): return 14.593902937206364;
    case CGNS_ENUMV(PoundMass): return 0.45359237;
    default: return 1.0;
  }
}
double LengthFactor(int u) {
  switch (u) {
    case CGNS_ENUMV(Centimeter): return 1e-2;
    case CGNS_ENUMV(Millimeter): return 1e-3;
    case CGNS_ENUMV(Foot): return 0.3048;
    case CGNS_ENUMV(Inch): return 0.0254;
    default: return 1.0;
  }
}

}  // namespace

NodeClass ClassHere(const File& file, const NodeClass& parent, const std::string& where, bool data_array) {
  NodeClass c = parent;
  CGNS_ENUMT(DataClass_t) dc{};
  int ier = cg_dataclass_read(&dc);
  if (ier == CG_OK) {
    c.data_class = static_cast<int>(dc);
    c.class_given = true;
  } else if (ier != CG_NODE_NOT_FOUND) {
    file.Check(ier, where, "DataClass");
  }
  CGNS_ENUMT(MassUnits_t) m{};
  CGNS_ENUMT(LengthUnits_t) l{};
  CGNS_ENUMT(TimeUnits_t) t{};
  CGNS_ENUMT(TemperatureUnits_t) T{};
  CGNS_ENUMT(AngleUnits_t) a{};
  ier = cg_units_read(&m, &l, &t, &T, &a);
  if (ier == CG_OK) {
    auto user = [&](int u, const char* what) {
      if (u == CG_UserDefined) file.Fail(where, std::string("DimensionalUnits: UserDefined ") + what + " units cannot be converted to SI");
    };
    user(m, "mass"), user(l, "length"), user(t, "time"), user(T, "temperature");
    c.units_given = true;
    c.mass = MassFactor(m);
    c.length = LengthFactor(l);
    c.time = 1.0;  // Second is the only time unit CGNS defines
    c.temperature = 1.0, c.temperature_offset = 0.0;
    if (T == CGNS_ENUMV(Celsius)) c.temperature_offset = 273.15;
    if (T == CGNS_ENUMV(Rankine)) c.temperature = 5.0 / 9.0;
    if (T == CGNS_ENUMV(Fahrenheit)) c.temperature = 5.0 / 9.0, c.temperature_offset = 459.67 * 5.0 / 9.0;
  } else if (ier != CG_NODE_NOT_FOUND) {
    file.Check(ier, where, "DimensionalUnits");
  }
  // DataConversion belongs to the node itself (not inherited)
  c.scale = 1.0, c.offset = 0.0, c.conversion_given = false;
  if (!data_array) return c;
  CGNS_ENUMT(DataType_t) type{};
  ier = cg_conversion_info(&type);
  if (ier == CG_OK) {
    double f[2] = {1, 0};
    if (type == CGNS_ENUMV(RealSingle)) {
      float g[2] = {1, 0};
      file.Check(cg_conversion_read(g), where, "DataConversion");
      f[0] = g[0], f[1] = g[1];
    } else {
      file.Check(cg_conversion_read(f), where, "DataConversion");
    }
    if (!std::isfinite(f[0]) || !std::isfinite(f[1]) || f[0] == 0)
      file.Fail(where, "DataConversion: ConversionScale must be finite and non-zero, ConversionOffset finite");
    c.scale = f[0], c.offset = f[1], c.conversion_given = true;
  } else if (ier != CG_NODE_NOT_FOUND) {
    file.Check(ier, where, "DataConversion");
  }
  return c;
}

double SiFactor(const NodeClass& c, const Dims& d) {
  return std::pow(c.mass, d.mass) * std::pow(c.length, d.length) * std::pow(c.time, d.time) *
         std::pow(c.temperature, d.temperature);
}

const std::map<std::string, Dims>& SidsDims() {
  // mass, length, time, temperature exponents of the SIDS names dtraj reads
  static const std::map<std::string, Dims> dims = {
      {"Density", {1, -3, 0, 0}},         {"Pressure", {1, -1, -2, 0}},    {"Temperature", {0, 0, 0, 1}},
      {"SpeedOfSound", {0, 1, -1, 0}},    {"VelocitySound", {0, 1, -1, 0}}, {"VelocityX", {0, 1, -1, 0}},
      {"VelocityY", {0, 1, -1, 0}},       {"VelocityZ", {0, 1, -1, 0}},    {"MomentumX", {1, -2, -1, 0}},
      {"MomentumY", {1, -2, -1, 0}},      {"MomentumZ", {1, -2, -1, 0}},   {"EnergyStagnationDensity", {1, -1, -2, 0}},
      {"CoordinateX", {0, 1, 0, 0}},      {"CoordinateY", {0, 1, 0, 0}},   {"CoordinateZ", {0, 1, 0, 0}},
      {"LengthReference", {0, 1, 0, 0}},  {"VelocityMagnitude", {0, 1, -1, 0}}, {"Mach", {0, 0, 0, 0}},
      {"SpecificHeatRatio", {0, 0, 0, 0}}, {"IdealGasConstant", {0, 2, -2, -1}}};
  return dims;
}

void Dimensionalise(const File& file, const std::string& where, const std::string& name, const NodeClass& c,
                    std::vector<double>* values, bool* nondimensional) {
  const auto it = SidsDims().find(name);
  const Dims d = it == SidsDims().end() ? Dims{} : it->second;
  const int dc = c.data_class;
  *nondimensional = false;
  if (dc == CGNS_ENUMV(NormalizedByUnknownDimensional) || dc == CGNS_ENUMV(NondimensionalParameter)) {
    *nondimensional = true;
    return;
  }
  if (dc == CGNS_ENUMV(NormalizedByDimensional) && !c.conversion_given)
    file.Fail(where, name + ": DataClass NormalizedByDimensional needs a DataConversion (ConversionScale, ConversionOffset)");
  if (dc == CGNS_ENUMV(DataClassUserDefined)) file.Fail(where, name + ": a UserDefined DataClass cannot be converted");
  // dimensional (or normalised by dimensional values: DataConversion makes it dimensional)
  const double f = SiFactor(c, d);
  const bool temperature = d.temperature == 1 && d.mass == 0 && d.length == 0 && d.time == 0;
  for (double& v : *values) {
    v = v * c.scale + c.offset;
    v = temperature ? v * f + c.temperature_offset : v * f;
  }
}

}  // namespace dtraj::cgns
