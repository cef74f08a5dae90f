#pragma once
// Helpers shared by the design test suites.
#include <gtest/gtest.h>

#include "l1andi/design/json_input.hpp"

namespace l1andi::testing {

/// Runs f, expects design::InputError, returns it for further checks.
template <class F>
design::InputError catch_input_error(F&& f) {
  try {
    f();
  } catch (const design::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError thrown";
  return design::InputError("", "", "");
}

}  // namespace l1andi::testing
