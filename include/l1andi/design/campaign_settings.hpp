#pragma once
// The typed settings of a design's campaign that the runner and its summary need
// (campaign/campaign.hpp): the spec with its controllers resolved and each dispersible
// parameter's nominal value in the design.

#include "l1andi/campaign/campaign.hpp"
#include "l1andi/design/design_file.hpp"

namespace l1andi::design {

/// The controllers a campaign flies (the campaign's, else the scenario's).
std::vector<control::ControllerKind> campaign_controllers(const Design& d,
                                                          const campaign::CampaignSpec& c);

/// `c` (the design's campaign, possibly with the command line's runs, seed and controllers) with
/// its controllers resolved, and the nominal values of the dispersion table: the scenario's CG
/// after the shift, the design's CG at trim, the shift time (NaN when the scenario has no shift)
/// and ramp, the mass, inertia scale 1, the first actuator's bandwidth, the input delay, the
/// noise σ (deg/s, deg) and command scale 1.
campaign::CampaignSettings campaign_settings(const Design& d, const campaign::CampaignSpec& c);

}  // namespace l1andi::design
