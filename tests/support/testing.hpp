#pragma once
// Helpers shared by the test suites (header-only; tests/ is on the include path).
#include <string>

#include <gtest/gtest.h>

#include "l1andi/core/error.hpp"
#include "l1andi/lti/state_space.hpp"

namespace l1andi::testing {

/// Expects `f` to throw l1andi::Error whose subject() is `subject`.
template <class F>
void expect_error_subject(F&& f, const std::string& subject) {
  try {
    f();
    ADD_FAILURE() << "no l1andi::Error thrown (expected subject \"" << subject << "\")";
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), subject) << e.what();
  }
}

/// ωn²/(s² + 2ζωn s + ωn²) in companion form.
inline lti::StateSpace second_order(double zeta, double wn) {
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << 0.0, 1.0, -wn * wn, -2.0 * zeta * wn;
  B << 0.0, wn * wn;
  C << 1.0, 0.0;
  return lti::StateSpace(A, B, C);
}

}  // namespace l1andi::testing
