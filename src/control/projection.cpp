#include "l1andi/control/projection.hpp"

#include <algorithm>
#include <cmath>

#include "l1andi/core/error.hpp"

namespace l1andi::control {
namespace {

[[noreturn, gnu::cold, gnu::noinline]] void reject(const Box& box) {
  if (!(box.boundary_layer > 0.0 && box.boundary_layer < 1.0)) {
    throw Error("projection", "projection boundary layer must be in (0, 1), got " +
                                  std::to_string(box.boundary_layer));
  }
  for (int k = 0; k < 3; ++k) {
    if (!(box.lower(k) < box.upper(k))) {
      throw Error("projection", "projection box component " + std::to_string(k) +
                                    " is empty: lower " + std::to_string(box.lower(k)) +
                                    " >= upper " + std::to_string(box.upper(k)));
    }
  }
  throw Error("projection", "invalid projection box");
}

// The checks inline (the adaptive laws project at every sample); the messages out of line.
inline void validate(const Box& box) {
  if (!(box.boundary_layer > 0.0 && box.boundary_layer < 1.0 && box.lower(0) < box.upper(0) &&
        box.lower(1) < box.upper(1) && box.lower(2) < box.upper(2))) {
    reject(box);
  }
}

}  // namespace

Eigen::Vector3d project(const Eigen::Vector3d& theta, const Eigen::Vector3d& y, const Box& box) {
  validate(box);
  Eigen::Vector3d out = y;
  const double inner = 1.0 - box.boundary_layer;
  const double span = 1.0 - inner * inner;
  for (int k = 0; k < 3; ++k) {
    const double c = 0.5 * (box.lower(k) + box.upper(k));
    const double h = 0.5 * (box.upper(k) - box.lower(k));
    const double z = (theta(k) - c) / h;
    const double f = (z * z - inner * inner) / span;
    if (f > 0.0 && y(k) * (theta(k) - c) > 0.0) out(k) = y(k) * std::max(0.0, 1.0 - f);
  }
  return out;
}

Eigen::Vector3d project_step(const Eigen::Vector3d& theta, const Eigen::Vector3d& y, double gamma,
                             double dt, const Box& box) {
  Eigen::Vector3d next = theta + dt * gamma * project(theta, y, box);
  return next.cwiseMax(box.lower).cwiseMin(box.upper);
}

}  // namespace l1andi::control
