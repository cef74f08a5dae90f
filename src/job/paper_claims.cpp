#include "l1andi/job/paper_claims.hpp"

#include <algorithm>
#include <cmath>

#include "evidence_text.hpp"

namespace l1andi::job {
namespace {

using control::ControllerKind;
namespace th = claim_thresholds;
using detail::evidence_number;
using detail::kRadToDeg;

struct Runs {
  std::vector<const app::ScenarioRun*> all;
  const app::ScenarioRun* get(ControllerKind k) const {
    for (const app::ScenarioRun* r : all) {
      if (r->kind == k) return r;
    }
    return nullptr;
  }
};

ClaimJudgement claim(const char* id, const char* text) {
  ClaimJudgement c;
  c.id = id;
  c.claim = text;
  return c;
}

// not_applicable with its reason when a controller is missing or (for the one the paper says is
// better, `must_be_ok`) left the envelope; true when the claim can be judged.
bool needs(ClaimJudgement& c, const app::ScenarioRun* r, ControllerKind k, bool must_be_ok) {
  if (r == nullptr) {
    c.status = ClaimStatus::not_applicable;
    c.explanation = std::string("the scenario does not fly ") + control::to_string(k);
    return false;
  }
  if (must_be_ok && r->result.status != sim::RunStatus::ok) {
    c.status = ClaimStatus::not_applicable;
    c.explanation = std::string(control::to_string(k)) + "'s run is " +
                    sim::to_string(r->result.status) +
                    ": the comparison would measure the surface limits, not the controller";
    return false;
  }
  return true;
}

double end_time(const sim::SimResult& r) { return r.log.empty() ? 0.0 : r.log.back().t_s; }

// Worst overshoot (%) over the commanded channels (those with a defined overshoot) of the loop.
double worst_overshoot(const sim::RunMetrics& m, bool attitude, int* defined) {
  const auto& ch = attitude ? m.attitude : m.rate;
  double w = -1e300;
  *defined = 0;
  for (const sim::ChannelMetrics& c : ch) {
    if (std::isnan(c.overshoot_pct)) continue;
    w = std::max(w, c.overshoot_pct);
    ++*defined;
  }
  return w;
}

void judge_ndi_degrades(ClaimJudgement& c, const Runs& runs, const design::ScenarioSpec& s) {
  const app::ScenarioRun* ndi = runs.get(ControllerKind::ndi);
  const double t_shift = s.config.shift_time_s;
  if (s.config.loop == sim::LoopKind::attitude) {
    const app::ScenarioRun* l1andi = runs.get(ControllerKind::l1andi);
    if (!needs(c, ndi, ControllerKind::ndi, true) ||
        !needs(c, l1andi, ControllerKind::l1andi, true)) {
      return;
    }
    const double e_ndi = ndi->metrics.attitude[0].rms_error_after_event;
    const double e_l1andi = l1andi->metrics.attitude[0].rms_error_after_event;
    c.measured = {{"ndi_rms_alpha_error_after_event", e_ndi, "deg"},
                  {"l1andi_rms_alpha_error_after_event", e_l1andi, "deg"}};
    c.threshold =
        "NDI's RMS alpha error after the shift >= " + evidence_number(th::kAttitudeRatio) +
        " x L1-ANDI's (attitude loop)";
    c.threshold_value = th::kAttitudeRatio;
    const bool yes = e_ndi >= th::kAttitudeRatio * e_l1andi;
    c.status = yes ? ClaimStatus::reproduced : ClaimStatus::not_reproduced;
    c.explanation = "the attitude loop on NDI keeps an alpha error of " + evidence_number(e_ndi) +
                    " deg RMS after the shift, on L1-ANDI " + evidence_number(e_l1andi) + " deg (" +
                    evidence_number(e_ndi / std::max(e_l1andi, 1e-300)) + "x)";
    return;
  }
  if (!needs(c, ndi, ControllerKind::ndi, true)) return;
  const double t1 = end_time(ndi->result), t0 = t1 - th::kSteadyWindowS;
  c.threshold = "NDI's mean rate error over the last " + evidence_number(th::kSteadyWindowS) +
                " s (command held, after the shift) > " + evidence_number(th::kNdiSteadyErrorDegS) +
                " deg/s";
  c.threshold_value = th::kNdiSteadyErrorDegS;
  if (!(t0 >= t_shift) || !rate_command_held(ndi->result, t0, t1)) {
    c.status = ClaimStatus::not_applicable;
    c.explanation = "no held rate command over the last " + evidence_number(th::kSteadyWindowS) +
                    " s after the shift: the steady error is not defined";
    return;
  }
  const RateErrorWindow w = rate_error(ndi->result, t0, t1);
  c.measured = {{"ndi_steady_rate_error", w.mean, "deg/s"}};
  if (const app::ScenarioRun* l1andi = runs.get(ControllerKind::l1andi)) {
    c.measured.push_back(
        {"l1andi_steady_rate_error", rate_error(l1andi->result, t0, t1).mean, "deg/s"});
  }
  c.status =
      w.mean > th::kNdiSteadyErrorDegS ? ClaimStatus::reproduced : ClaimStatus::not_reproduced;
  c.explanation =
      "NDI's model lacks the shift's moments (gravity at the displaced CG, products "
      "of inertia): it keeps " +
      evidence_number(w.mean) + " deg/s of rate error after the shift";
}

void judge_l1andi_recovers(ClaimJudgement& c, const Runs& runs, const design::ScenarioSpec& s) {
  const app::ScenarioRun* ndi = runs.get(ControllerKind::ndi);
  const app::ScenarioRun* l1andi = runs.get(ControllerKind::l1andi);
  c.threshold = "L1-ANDI's rate error last above " + evidence_number(100 * th::kRecoveryFraction) +
                " % of NDI's steady error within " + evidence_number(th::kRecoveryTimeS) +
                " s of the shift";
  c.threshold_value = th::kRecoveryTimeS;
  if (s.config.loop != sim::LoopKind::rate) {
    c.explanation = "rate-loop claim: in the attitude loop see ndi_degrades";
    return;
  }
  if (!needs(c, ndi, ControllerKind::ndi, true) ||
      !needs(c, l1andi, ControllerKind::l1andi, true)) {
    return;
  }
  const double t_shift = s.config.shift_time_s, t1 = end_time(l1andi->result);
  const double t0 = t1 - th::kSteadyWindowS;
  if (!(t0 >= t_shift) || !rate_command_held(l1andi->result, t_shift, t1)) {
    c.explanation =
        "the rate command changes after the shift: the recovery is not separable "
        "from the command response";
    return;
  }
  const double ndi_steady = rate_error(ndi->result, t0, t1).mean;
  const double level = th::kRecoveryFraction * ndi_steady;
  const double rec = recovery_time_s(l1andi->result, t_shift, level);
  const double after = rate_error(l1andi->result, t_shift + th::kRecoveryTimeS, t1).max;
  c.measured = {{"ndi_steady_rate_error", ndi_steady, "deg/s"},
                {"recovery_level", level, "deg/s"},
                {"l1andi_recovery_time", rec, "s"},
                {"l1andi_max_rate_error_after_recovery_window", after, "deg/s"}};
  const bool yes = rec <= th::kRecoveryTimeS && ndi_steady > 0.0;
  c.status = yes ? ClaimStatus::reproduced : ClaimStatus::not_reproduced;
  c.explanation = "L1-ANDI is below " + evidence_number(level) + " deg/s (5 % of NDI's " +
                  evidence_number(ndi_steady) + ") from " + evidence_number(rec) +
                  " s after the shift; max " + evidence_number(after) + " deg/s afterwards";
}

void judge_mrac_oscillates(ClaimJudgement& c, const Runs& runs) {
  const app::ScenarioRun* mrac = runs.get(ControllerKind::mrac);
  const app::ScenarioRun* l1andi = runs.get(ControllerKind::l1andi);
  c.threshold = "MRAC's surface-rate energy above 5 Hz >= " + evidence_number(th::kRingingRatio) +
                " x L1-ANDI's";
  c.threshold_value = th::kRingingRatio;
  if (!needs(c, mrac, ControllerKind::mrac, false) ||
      !needs(c, l1andi, ControllerKind::l1andi, true)) {
    return;
  }
  const double em = mrac->metrics.surface_rate_energy_above_5hz;
  const double el = l1andi->metrics.surface_rate_energy_above_5hz;
  c.measured = {{"mrac_energy_above_5hz", em, "(deg/s)^2 s"},
                {"l1andi_energy_above_5hz", el, "(deg/s)^2 s"},
                {"mrac_least_damping", mrac->modes.min_damping, "1"},
                {"mrac_least_damping_frequency", mrac->modes.min_damping_frequency_rad_s, "rad/s"}};
  const bool yes = em >= th::kRingingRatio * el;
  c.status = yes ? ClaimStatus::reproduced : ClaimStatus::not_reproduced;
  c.explanation = "MRAC rings with " + evidence_number(em) + " against " + evidence_number(el) +
                  " (deg/s)^2 s; its " + "linearised loop has least damping " +
                  evidence_number(mrac->modes.min_damping) + " at " +
                  evidence_number(mrac->modes.min_damping_frequency_rad_s) + " rad/s" +
                  (mrac->modes.stable ? ""
                                      : " (unstable with the actuators: a limit cycle bounded "
                                        "by the rate limits, stronger than the paper's "
                                        "oscillation)");
}

void judge_no_oscillation(ClaimJudgement& c, const Runs& runs) {
  const app::ScenarioRun* l1andi = runs.get(ControllerKind::l1andi);
  const app::ScenarioRun* l1 = runs.get(ControllerKind::l1);
  c.threshold = "L1-ANDI and L1 stay ok and their linearised loops are stable (least damping > 0)";
  c.threshold_value = 0.0;
  if (!needs(c, l1andi, ControllerKind::l1andi, true) || !needs(c, l1, ControllerKind::l1, false)) {
    return;
  }
  c.measured = {
      {"l1andi_least_damping", l1andi->modes.min_damping, "1"},
      {"l1_least_damping", l1->modes.min_damping, "1"},
      {"l1andi_energy_above_5hz", l1andi->metrics.surface_rate_energy_above_5hz, "(deg/s)^2 s"},
      {"l1_energy_above_5hz", l1->metrics.surface_rate_energy_above_5hz, "(deg/s)^2 s"}};
  const bool yes = l1->result.status == sim::RunStatus::ok && l1andi->modes.stable &&
                   l1->modes.stable && l1andi->modes.min_damping > 0.0 &&
                   l1->modes.min_damping > 0.0;
  c.status = yes ? ClaimStatus::reproduced : ClaimStatus::not_reproduced;
  c.explanation = "least damping L1-ANDI " + evidence_number(l1andi->modes.min_damping) + " at " +
                  evidence_number(l1andi->modes.min_damping_frequency_rad_s) + " rad/s, L1 " +
                  evidence_number(l1->modes.min_damping) + " at " +
                  evidence_number(l1->modes.min_damping_frequency_rad_s) + " rad/s" +
                  (yes && std::min(l1andi->modes.min_damping, l1->modes.min_damping) < 0.1
                       ? ": stable, but the fast estimation loop is lightly damped"
                       : "");
}

void judge_overshoot(ClaimJudgement& c, const Runs& runs, ControllerKind other, bool attitude) {
  const app::ScenarioRun* l1andi = runs.get(ControllerKind::l1andi);
  const app::ScenarioRun* o = runs.get(other);
  const std::string name = control::to_string(other);
  c.threshold = "L1-ANDI's worst overshoot over the commanded channels at least " +
                evidence_number(th::kOvershootMarginPct) + " points below " + name + "'s";
  c.threshold_value = th::kOvershootMarginPct;
  if (!needs(c, l1andi, ControllerKind::l1andi, true) || !needs(c, o, other, false)) return;
  int nl = 0, no = 0;
  const double wl = worst_overshoot(l1andi->metrics, attitude, &nl);
  const double wo = worst_overshoot(o->metrics, attitude, &no);
  if (nl == 0 || no == 0) {
    c.status = ClaimStatus::not_applicable;
    c.explanation = "no channel ends on a held command: the overshoot is not defined";
    return;
  }
  c.measured = {{"l1andi_worst_overshoot", wl, "%"}, {name + "_worst_overshoot", wo, "%"}};
  const bool yes = wo - wl >= th::kOvershootMarginPct;
  c.status = yes ? ClaimStatus::reproduced : ClaimStatus::not_reproduced;
  if (yes) {
    c.explanation = "L1-ANDI overshoots " + evidence_number(wl) + " %, " + name + " " +
                    evidence_number(wo) + " %";
  } else if (other == ControllerKind::l1) {
    c.explanation = "L1-ANDI " + evidence_number(wl) + " % vs L1 " + evidence_number(wo) +
                    " %: for small commands about trim the linear baseline equals the inversion "
                    "to first order, so the two fly alike";
  } else {
    c.explanation =
        "L1-ANDI " + evidence_number(wl) + " % vs " + name + " " + evidence_number(wo) + " %";
  }
}

void judge_estimates(ClaimJudgement& c, const Runs& runs, ControllerKind other) {
  const app::ScenarioRun* l1andi = runs.get(ControllerKind::l1andi);
  const app::ScenarioRun* o = runs.get(other);
  const std::string name = control::to_string(other);
  c.threshold =
      name + "'s max |sigma-hat| >= " + evidence_number(th::kEstimateRatio) + " x L1-ANDI's";
  c.threshold_value = th::kEstimateRatio;
  if (!needs(c, l1andi, ControllerKind::l1andi, true) || !needs(c, o, other, false)) return;
  const double sl = l1andi->metrics.max_abs_sigma_hat, so = o->metrics.max_abs_sigma_hat;
  if (!(sl > 0.0)) {
    c.status = ClaimStatus::not_applicable;
    c.explanation = "L1-ANDI's estimates stay zero: no ratio";
    return;
  }
  c.measured = {{"l1andi_max_abs_sigma_hat", sl, "rad"}, {name + "_max_abs_sigma_hat", so, "rad"}};
  const bool yes = so >= th::kEstimateRatio * sl;
  c.status = yes ? ClaimStatus::reproduced : ClaimStatus::not_reproduced;
  c.explanation = "max |sigma-hat| " + name + " " + evidence_number(so) + " rad vs L1-ANDI " +
                  evidence_number(sl) + " rad (" + evidence_number(so / sl) + "x)" +
                  (yes ? "" : ": the linear baseline about trim leaves L1 little more to estimate");
}

}  // namespace

const char* to_string(ClaimStatus s) {
  switch (s) {
    case ClaimStatus::reproduced:
      return "reproduced";
    case ClaimStatus::not_reproduced:
      return "not_reproduced";
    case ClaimStatus::not_applicable:
      return "not_applicable";
  }
  return "?";
}

RateErrorWindow rate_error(const sim::SimResult& r, double t0_s, double t1_s) {
  RateErrorWindow w;
  for (const sim::LogSample& s : r.log) {
    if (s.t_s < t0_s || s.t_s > t1_s) continue;
    const double e =
        (s.x.segment<3>(airframe::state_index::p) - s.omega_cmd_rad_s).lpNorm<Eigen::Infinity>() *
        kRadToDeg;
    w.max = std::max(w.max, e);
    w.mean += e;
    ++w.samples;
  }
  w.mean /= std::max(w.samples, 1);
  return w;
}

double recovery_time_s(const sim::SimResult& r, double t_event_s, double level_deg_s) {
  double last = t_event_s;
  for (const sim::LogSample& s : r.log) {
    if (s.t_s < t_event_s) continue;
    const double e =
        (s.x.segment<3>(airframe::state_index::p) - s.omega_cmd_rad_s).lpNorm<Eigen::Infinity>() *
        kRadToDeg;
    if (e > level_deg_s) last = s.t_s;
  }
  return last - t_event_s;
}

bool rate_command_held(const sim::SimResult& r, double t0_s, double t1_s) {
  const sim::LogSample* first = nullptr;
  for (const sim::LogSample& s : r.log) {
    if (s.t_s < t0_s || s.t_s > t1_s) continue;
    if (first == nullptr) first = &s;
    if ((s.omega_cmd_rad_s - first->omega_cmd_rad_s).lpNorm<Eigen::Infinity>() > 1e-12) {
      return false;
    }
  }
  return first != nullptr;
}

std::vector<ClaimJudgement> judge_paper_claims(const design::ScenarioSpec& s,
                                               const std::vector<const app::ScenarioRun*>& all) {
  const Runs runs{all};
  const bool attitude = s.config.loop == sim::LoopKind::attitude;
  std::vector<ClaimJudgement> out;
  const bool shifted = s.config.shift_time_s < 1e29;
  {
    ClaimJudgement c = claim("ndi_degrades", "NDI degrades strongly after the CG shift");
    if (shifted) {
      judge_ndi_degrades(c, runs, s);
    } else {
      c.explanation = "no CG shift in this scenario";
    }
    out.push_back(c);
  }
  {
    ClaimJudgement c = claim("l1andi_recovers",
                             "L1-ANDI removes the rate error the CG shift leaves in NDI "
                             "(Figs 5-7)");
    if (shifted) {
      judge_l1andi_recovers(c, runs, s);
    } else {
      c.explanation = "no CG shift in this scenario";
    }
    out.push_back(c);
  }
  out.push_back(claim("mrac_oscillates", "MRAC oscillates at Gamma = 400"));
  judge_mrac_oscillates(out.back(), runs);
  out.push_back(claim("l1_no_oscillation", "L1-ANDI and L1 do not oscillate"));
  judge_no_oscillation(out.back(), runs);
  out.push_back(claim("overshoot_below_andi", "L1-ANDI has a smaller overshoot than ANDI"));
  judge_overshoot(out.back(), runs, ControllerKind::andi, attitude);
  out.push_back(claim("overshoot_below_l1", "L1-ANDI has a smaller overshoot than L1"));
  judge_overshoot(out.back(), runs, ControllerKind::l1, attitude);
  out.push_back(claim("estimates_mrac_larger", "MRAC's estimates are much larger than L1-ANDI's"));
  judge_estimates(out.back(), runs, ControllerKind::mrac);
  out.push_back(claim("estimates_l1_larger", "L1's estimates are much larger than L1-ANDI's"));
  judge_estimates(out.back(), runs, ControllerKind::l1);
  return out;
}

}  // namespace l1andi::job
