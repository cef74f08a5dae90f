#pragma once
// Flying a campaign's cases (campaign/campaign.hpp's CaseFlyer) with a design: the case applied to
// the design and the scenario, the trim, and the scenario flown with each controller.

#include <functional>
#include <vector>

#include "l1andi/campaign/campaign.hpp"
#include "l1andi/design/design_file.hpp"
#include "l1andi/sim/closed_loop.hpp"

namespace l1andi::app {

/// The case applied: the design (mass, inertia, CG at trim, actuator bandwidth) and the scenario
/// (CG after the shift, its time and ramp, input delay, noise, command amplitudes).
struct CaseSetup {
  design::Design design;
  design::ScenarioSpec scenario;
};
CaseSetup apply_case(const design::Design& d, const campaign::CampaignSpec& c,
                     const campaign::Case& k);

/// Sees each controller's flown run (its time histories), e.g. to write them as CSV.
using RunObserver = std::function<void(control::ControllerKind, const sim::SimResult&)>;

/// The campaign `c` of design `d` (which must outlive the flyer): each case copies the design,
/// applies the case, trims (a case that does not trim: every controller trim_failed, the reason
/// the trim's message) and flies the scenario with each of the campaign's controllers, with the
/// controller keeping the design's nominal mass and inertia and sensor noise a pure function of
/// (seed, run). `observe` (may be empty; then fly is safe from several threads at once) gets
/// each controller's run as it is flown.
class DesignCaseFlyer : public campaign::CaseFlyer {
 public:
  DesignCaseFlyer(const design::Design& d, const campaign::CampaignSpec& c,
                  RunObserver observe = {});
  campaign::FlownCase fly(const campaign::Case& k) const override;

 private:
  const design::Design& d_;
  campaign::CampaignSpec c_;
  std::vector<control::ControllerKind> kinds_;
  RunObserver observe_;
};

}  // namespace l1andi::app
