#include "aero/expand_config.hpp"

#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "io/input_error.hpp"
#include "io/input_file.hpp"

namespace dtraj::aero {

ExpandConfig ReadExpandConfig(const std::string& path) {
  const std::string text = ReadInputFile(path);
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(FileLoc{path, static_cast<int>(e.source().begin.line)}, std::string(e.description()));
  }
  ExpandConfig c;
  for (const auto& [key, value] : root) {
    const toml::node& node = value;  // clang 14 cannot capture a structured binding in a lambda
    const std::string k(key.str());
    const int line = static_cast<int>(node.source().begin.line);
    auto fail = [&](const std::string& what) { throw InputError(FileLoc{path, line}, k + ": expected " + what); };
    auto text_value = [&](std::optional<std::string>* out) {
      if (!node.is_string()) fail("a string");
      *out = node.as_string()->get();
    };
    auto number = [&](std::optional<double>* out) {
      if (const auto v = node.value<double>()) {
        *out = *v;
      } else {
        fail("a number");
      }
    };
    auto vec3 = [&](std::optional<std::array<double, 3>>* out) {
      const toml::array* a = node.as_array();
      if (!a || a->size() != 3) fail("an array of three numbers [x, y, z]");
      std::array<double, 3> v{};
      for (std::size_t i = 0; i < 3; ++i) {
        const auto x = (*a)[i].value<double>();
        if (!x) fail("an array of three numbers [x, y, z]");
        v[i] = *x;
      }
      *out = v;
    };
    if (k == "symmetry") text_value(&c.symmetry);
    else if (k == "axes") text_value(&c.axes);
    else if (k == "shape") text_value(&c.shape);
    else if (k == "provenance") text_value(&c.provenance);
    else if (k == "ref_area") number(&c.ref_area);
    else if (k == "ref_length") number(&c.ref_length);
    else if (k == "qbar") number(&c.qbar);
    else if (k == "tolerance") number(&c.tolerance);
    else if (k == "alpha_step") number(&c.alpha_step);
    else if (k == "beta_step") number(&c.beta_step);
    else if (k == "moment_ref") vec3(&c.moment_ref);
    else if (k == "out_ref") vec3(&c.out_ref);
    else {
      throw InputError(FileLoc{path, line}, "unknown key '" + k +
                                                "' (expected symmetry, ref_area, ref_length, qbar, moment_ref, axes, "
                                                "out_ref, tolerance, alpha_step, beta_step, shape, provenance)");
    }
  }
  return c;
}

}  // namespace dtraj::aero
