#pragma once
// Internal to the campaign commands (campaign_command.cpp, campaign_mpi.cpp).
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaign_command.hpp"
#include "l1andi/campaign/campaign.hpp"
#include "l1andi/design/design_file.hpp"
#include "l1andi/report/campaign_folder.hpp"

namespace l1andi::cli {

/// The design with its /campaign section (an InputError naming the file when it has none); its
/// plausibility warnings printed unless `print_warnings` is false (load_design.hpp).
design::Design load_campaign_design(const std::string& path, const std::vector<std::string>& sets,
                                    bool print_warnings = true);
design::Design load_campaign_design(const std::string& path,
                                    const std::vector<design::Override>& overrides,
                                    bool print_warnings = true);
/// The design's campaign with the command line's --runs, --seed and --controller.
campaign::CampaignSpec campaign_spec_of(const design::Design& d, const CampaignOptionsCli& o);
/// The campaign's header (without a shard): the design identified by the SHA-256 of its resolved
/// document, its gains ("design" or "tuned": `gains_source`) and the overrides applied.
campaign::CampaignHeader campaign_header_of(const design::Design& d,
                                            const campaign::CampaignSettings& s,
                                            const std::string& gains_source,
                                            const std::vector<design::Override>& overrides);
/// The exit code of a summary (campaign and merge): kExitVerdictFailed when any requirement of
/// any controller flown has the verdict FAIL (one line on stderr naming them), else kExitOk
/// (PASS and INCONCLUSIVE). Called after summary.json is written and printed.
int summary_exit_code(const nlohmann::json& summary, const char* command);
/// The progress line on stderr ("LABEL: runs, rate, ETA, failures") when stderr is a terminal,
/// else an empty function; sets `shown` once it has printed.
std::function<void(const campaign::Progress&)> terminal_progress(bool& shown, const char* label);
/// `--mpi` (campaign_mpi.cpp; without MPI at build time an InputError naming --mpi).
int run_campaign_mpi(const CampaignOptionsCli& o);

}  // namespace l1andi::cli
