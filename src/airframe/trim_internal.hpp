#pragma once
// Shared between the trim solvers (trim.cpp, trim_ipopt.cpp); not a public header.
#include "l1andi/airframe/trim.hpp"

namespace l1andi::airframe {

using Vec8 = Eigen::Matrix<double, 8, 1>;
using Mat8 = Eigen::Matrix<double, 8, 8>;

struct SolveOutcome {
  Vec8 z = Vec8::Zero();
  int iterations = 0;
  bool hit_iteration_limit = false;
  bool non_finite_jacobian = false;  ///< stopped before factorising a non-finite Jacobian
};

/// ∂r/∂z by central differences (see trim.cpp for the step choice).
Mat8 trim_jacobian(const AirframeModel& model, const TrimRequest& rq, const AirData& air,
                   const Vec8& z);

/// Ipopt back end: feasibility problem r(z) = 0 with the limits as bounds on z; serialised
/// behind a process-wide mutex (Ipopt 3.11 with MUMPS is not thread-safe).
SolveOutcome solve_ipopt(const AirframeModel& model, const TrimRequest& rq, const AirData& air,
                         const TrimLimits& lim, const Vec8& z0);

}  // namespace l1andi::airframe
