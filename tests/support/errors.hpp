// Checking input errors in tests: the message a call throws, and substrings.
#pragma once

#include <doctest/doctest.h>

#include <functional>
#include <string>

#include "io/input_error.hpp"

namespace dtraj::test {

// The message of the InputError `f` throws ("" when it does not throw, failing the check).
inline std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL_CHECK("expected an InputError");
  return "";
}

inline bool Has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace dtraj::test
