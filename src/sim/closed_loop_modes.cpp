#include "l1andi/sim/closed_loop_modes.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "simulator.hpp"

namespace l1andi::sim {
namespace {

namespace si = airframe::state_index;
constexpr int kPlantStates[] = {si::u, si::v,   si::w,     si::p,       si::q,
                                si::r, si::phi, si::theta, si::altitude};

// Which parts of the loop carry state in this configuration.
struct Layout {
  int nc = 0;
  bool controller = false, outer = false, throttle = false;
  int size() const {
    return 9 + nc + (controller ? control::kRateStates : 0) + (outer ? 3 : 0) + (throttle ? 1 : 0);
  }
};

Eigen::VectorXd read_state(detail::Simulator& sim, const Layout& l) {
  Eigen::VectorXd z(l.size());
  int i = 0;
  const detail::Flight& f = sim.flight();
  for (int k : kPlantStates) z(i++) = f.z(k);
  for (int k = 0; k < l.nc; ++k) z(i++) = f.z(12 + k);
  if (l.controller) {
    const control::RateState c =
        sim.continuous() ? sim.controller_state() : sim.controller().state();
    z.segment(i, control::kRateStates) = c;
    i += control::kRateStates;
  }
  if (l.outer) {
    z.segment<3>(i) = f.outer.signals().integral;
    i += 3;
  }
  if (l.throttle) z(i++) = f.airspeed_integral_m;
  return z;
}

void write_state(detail::Simulator& sim, const Layout& l, const Eigen::VectorXd& z) {
  int i = 0;
  detail::Flight& f = sim.flight();
  for (int k : kPlantStates) f.z(k) = z(i++);
  for (int k = 0; k < l.nc; ++k) f.z(12 + k) = z(i++);
  if (l.controller) {
    const control::RateState c = z.segment(i, control::kRateStates);
    if (sim.continuous()) {
      sim.controller_state() = c;
    } else {
      sim.controller().set_state(c);
    }
    i += control::kRateStates;
  }
  if (l.outer) {
    f.outer.set_integral(z.segment<3>(i));
    i += 3;
  }
  if (l.throttle) f.airspeed_integral_m = z(i++);
}

}  // namespace

ClosedLoopModes closed_loop_modes(const ClosedLoopSetup& setup, const SimConfig& config) {
  SimConfig c = config;
  c.commands.clear();
  c.shift_time_s = 1e30;
  c.reference_system = false;
  c.progress = nullptr;
  c.duration_s = std::max(c.duration_s, c.controller_dt_s);
  Layout l;
  l.nc = static_cast<int>(setup.actuators.channels.size());
  l.controller = setup.rate.kind != control::ControllerKind::ndi;
  l.outer = c.loop == LoopKind::attitude;
  l.throttle = c.throttle == ThrottleMode::airspeed_pi;

  // One controller period from state z, as `simulate` does it.
  auto map = [&](const Eigen::VectorXd& z) {
    detail::Simulator sim(setup, c);
    write_state(sim, l, z);
    sim.sample(0.0);
    for (long k = 0; k < sim.plant_steps_per_sample(); ++k) {
      sim.advance(static_cast<double>(k) * c.plant_dt_s);
    }
    return read_state(sim, l);
  };
  detail::Simulator base(setup, c);
  const Eigen::VectorXd z0 = read_state(base, l);
  const int n = l.size();
  Eigen::MatrixXd J(n, n);
  std::optional<Eigen::VectorXd> f0;  // map(z0), for one-sided differences only
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(z0(j)));
    Eigen::VectorXd zp = z0, zm = z0;
    zp(j) += h;
    zm(j) -= h;
    const Eigen::VectorXd fp = map(zp), fm = map(zm);
    if (fp.allFinite() && fm.allFinite()) {
      J.col(j) = (fp - fm) / (2.0 * h);
      continue;
    }
    // One side left the models' range (the altitude at an edge of the atmosphere's band: the
    // simulator's step is then NaN): a one-sided difference on the other side.
    if (!f0) f0 = map(z0);
    J.col(j) = fp.allFinite() ? Eigen::VectorXd((fp - *f0) / h) : Eigen::VectorXd((*f0 - fm) / h);
  }

  ClosedLoopModes out;
  out.states = n;
  if (!std::isfinite(J.norm())) {
    // One controller period from trim blows up (or leaves the models on both sides): no
    // eigenvalues (a non-finite matrix never reaches the eigensolver); the loop is unstable.
    out.finite = false;
    out.stable = false;
    out.min_damping = -1.0;
    out.max_real_part = std::numeric_limits<double>::infinity();
    return out;
  }
  out.max_real_part = -std::numeric_limits<double>::infinity();
  const Eigen::VectorXcd mu = Eigen::EigenSolver<Eigen::MatrixXd>(J, false).eigenvalues();
  const double T = c.controller_dt_s;
  for (Eigen::Index k = 0; k < mu.size(); ++k) {
    ClosedLoopMode m;
    if (std::abs(mu(k)) < 1e-300) continue;  // infinitely fast: no mode to report
    m.s = std::log(mu(k)) / T;
    m.frequency_rad_s = std::abs(m.s);
    if (m.frequency_rad_s < kNeutralModeFrequency) {
      ++out.neutral;
      continue;
    }
    m.damping = -m.s.real() / m.frequency_rad_s;
    out.max_real_part = std::max(out.max_real_part, m.s.real());
    if (!(m.s.real() < 0.0)) out.stable = false;
    out.modes.push_back(m);
  }
  std::sort(out.modes.begin(), out.modes.end(),
            [](const ClosedLoopMode& a, const ClosedLoopMode& b) { return a.damping < b.damping; });
  if (!out.modes.empty()) {
    out.min_damping = out.modes.front().damping;
    out.min_damping_frequency_rad_s = out.modes.front().frequency_rad_s;
  } else {
    out.max_real_part = 0.0;
  }
  return out;
}

double min_damping_above(const ClosedLoopModes& m, double min_frequency_rad_s) {
  double z = 1.0;
  for (const ClosedLoopMode& mode : m.modes) {
    if (mode.frequency_rad_s >= min_frequency_rad_s) z = std::min(z, mode.damping);
  }
  return z;
}

}  // namespace l1andi::sim
