#pragma once
// What the tuner (l1andi tune) needs from the simulator: the closed-loop least damping at the
// nominal trim and the simulated objective, as a tune::ClosedLoopModel for a design. The tune
// module knows no simulator; this layer (trim once, fly, measure) supplies both.
//
// Damping: sim::closed_loop_modes of the L1-ANDI closed loop (app::closed_loop_setup) with the
// candidate gains, sampled mode at the design's controller sample time (plant step = sample
// time), limited actuators, throttle held, rate loop; the least damping ratio over the modes at or
// above /tuning/zeta_min_frequency_rad_s (sim::min_damping_above). At the nominal trim only: at a
// CG corner the trim is not an equilibrium of the closed loop (σ̂ must first adapt to the CG
// moment), so the Jacobian there is not that of the loop at rest.
//
// Simulated objective: for each scenario of /tuning/sim_scenarios, the design with the candidate
// gains (with_gains) is flown by app::run_scenario with L1-ANDI (the reference system off: it does
// not act on the flown aircraft) and
//   J_s = ∫₀^T ‖ω − ω_cmd‖² dt   (rad²/s; trapezoid rule over the log samples),
// J = Σ_s J_s. Penalties keep J finite and ordered, with K = 3·(10 rad/s)² = 300 rad²/s² (every
// rate error of a run that does not diverge stays below 10 rad/s: the simulator's divergence
// threshold is 5 rad/s on the rates, the commands are a few deg/s):
//   diverged at t_d:  J_s = ∫₀^t_d ‖e‖² dt + K·(2T − t_d)   (above any run that did not diverge)
//   saturated:        J_s = ∫₀^T ‖e‖² dt + K·(time on a position limit)
//   failed (an exception, a non-finite integral):  J_s = 2KT.

#include <string>

#include "l1andi/app/scenario_run.hpp"
#include "l1andi/design/design_file.hpp"
#include "l1andi/tune/l1_tuning.hpp"

namespace l1andi::app {

inline constexpr double kSimPenaltyRate = 300.0;  ///< K above, rad²/s²

/// The design with /controller/rate K_D, Γ, diag Q and ω replaced by `g`: design::with_rate_gains
/// (the typed fields and the resolved text).
design::Design with_gains(const design::Design& d, const tune::Gains& g);

/// The configuration of the damping check (see above).
sim::SimConfig damping_config(const design::Design& d);

/// ∫ ‖ω − ω_cmd‖² dt over the log by the trapezoid rule, rad²/s (0 for fewer than 2 samples).
double rate_error_integral(const sim::SimResult& r);

/// J_s of one run with the penalties above.
double penalised_rate_error(const sim::SimResult& r, double duration_s);

/// The tuner's closed-loop model for design `d` (trimmed once here) and its tuning spec (scenario
/// names, damping frequency floor). Throws design::InputError when the design does not trim.
tune::ClosedLoopModel tuning_closed_loop(const design::Design& d, const tune::TuningSpec& spec);

}  // namespace l1andi::app
