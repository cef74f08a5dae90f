// Speed of the plant model and the trim. Figures for the README, with ratios measured in the
// same run: the full plant derivative (ISA + RCAM aerodynamics/propulsion + rigid body with CG
// offset) against its parts, and the Newton trim against the Ipopt trim.
//
//   build/bench/l1andi_airframe_bench

#include <benchmark/benchmark.h>

#include <numbers>

#include "l1andi/airframe/rcam.hpp"
#include "l1andi/airframe/trim.hpp"

namespace {

using namespace l1andi::airframe;

struct Setup {
  RcamModel model;
  TrimRequest rq;
  TrimLimits limits;
  TrimResult trimmed;
  Setup() {
    rq.airspeed_m_s = 80.0;
    rq.altitude_m = 500.0;
    rq.mass = model.nominal_mass_properties();
    rq.mass.cg_offset_m = l1andi::Vec3(0.2, 0.3, 0.25);
    limits = TrimLimits::from(paper_actuators(2), 18.0 * std::numbers::pi / 180.0);
    trimmed = trim(model, rq, limits);
  }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

void BM_PlantDerivative(benchmark::State& state) {
  const Setup& s = setup();
  StateVector x = s.trimmed.point.x;
  for (auto _ : state) {
    benchmark::DoNotOptimize(plant_derivative(s.model, s.rq.mass, x, s.trimmed.point.u));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_PlantDerivative);

void BM_AeroOnly(benchmark::State& state) {
  const Setup& s = setup();
  const Eigen::VectorXd none(0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        s.model.forces_moments(s.trimmed.point.x, s.trimmed.point.u, s.trimmed.point.air, none));
  }
}
BENCHMARK(BM_AeroOnly);

void BM_RigidBodyOnly(benchmark::State& state) {
  const Setup& s = setup();
  ForcesMoments fm;
  fm.force_N = l1andi::Vec3(1e4, 2e3, -1.2e6);
  fm.moment_O_Nm = l1andi::Vec3(1e3, -2e4, 5e2);
  for (auto _ : state) {
    benchmark::DoNotOptimize(rigid_body_derivative(s.trimmed.point.x, s.rq.mass, fm, 9.81));
  }
}
BENCHMARK(BM_RigidBodyOnly);

void BM_AtmosphereOnly(benchmark::State& state) {
  double h = 500.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(isa_troposphere(h));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_AtmosphereOnly);

void BM_TrimNewton(benchmark::State& state) {
  const Setup& s = setup();
  for (auto _ : state) benchmark::DoNotOptimize(trim(s.model, s.rq, s.limits, TrimSolver::newton));
}
BENCHMARK(BM_TrimNewton)->Unit(benchmark::kMicrosecond);

void BM_TrimIpopt(benchmark::State& state) {
  const Setup& s = setup();
  for (auto _ : state) benchmark::DoNotOptimize(trim(s.model, s.rq, s.limits, TrimSolver::ipopt));
}
BENCHMARK(BM_TrimIpopt)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
