// `mpirun -n R l1andi campaign DESIGN.json … --mpi -o DIR` (docs/campaigns.md): rank r of R
// flies shard r/R of the campaign into DIR/mpi/rank-r-of-R (the same runs as `--shard r/R`),
// then rank 0 merges the R shards into DIR/runs.jsonl and DIR/summary.json exactly as
// `l1andi merge` does, so the summary equals that of one unsharded campaign (tested against it,
// byte for byte). Only rank 0 prints. Built when CMake finds MPI (Debian: OpenMPI, linked before
// Ipopt, whose sequential MUMPS brings a fake MPI_Init; docs/campaigns.md "MPI").
//
// Failure handling without hangs: every rank reaches the same two collectives whatever happens.
// After the shards, an all-reduce finds the first failing rank; it alone reports its error (the
// same message and exit code as without --mpi) and then broadcasts the code, with which every
// rank leaves. After the merge, rank 0 prints the summary (or its error) and then broadcasts its
// exit code. Printing before the broadcast matters: mpirun ends the job at the first non-zero
// exit. MPI_Finalize runs on every path (RAII), and nothing forks after MPI_Init.
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "campaign_command.hpp"
#include "campaign_internal.hpp"
#include "exit_codes.hpp"
#include "l1andi/app/campaign_flyer.hpp"
#include "l1andi/campaign/campaign.hpp"
#include "l1andi/core/error.hpp"
#include "l1andi/design/campaign_settings.hpp"
#include "l1andi/design/json_input.hpp"
#include "report_error.hpp"

namespace l1andi::cli {
namespace {

namespace fs = std::filesystem;

// MPI_Init_thread … MPI_Finalize for the scope (only the main thread calls MPI: FUNNELED).
class MpiSession {
 public:
  MpiSession() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    // Ranks on this node, to share its cores between them by default.
    MPI_Comm node;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
    MPI_Comm_size(node, &node_size_);
    MPI_Comm_free(&node);
  }
  ~MpiSession() { MPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  int node_size() const { return node_size_; }

 private:
  int rank_ = 0, size_ = 1, node_size_ = 1;
};

std::string shard_dir(const std::string& out, int rank, int size) {
  return (fs::path(out) / "mpi" / ("rank-" + std::to_string(rank) + "-of-" + std::to_string(size)))
      .string();
}

}  // namespace

int run_campaign_mpi(const CampaignOptionsCli& o) {
  MpiSession mpi;
  const int rank = mpi.rank(), size = mpi.size();
  nlohmann::json summary;
  design::Design d;
  campaign::CampaignSettings settings;
  campaign::CampaignHeader header;

  // 1. Every rank flies its shard.
  std::exception_ptr failure;
  try {
    if (!o.shard.empty()) {
      throw design::InputError("--shard", "", "--mpi makes the shards (one per rank): no --shard");
    }
    // As without --mpi, an existing campaign log is continued only with --resume (the merge
    // would replace it).
    const fs::path merged_log = fs::path(o.output_dir) / "runs.jsonl";
    if (!o.resume && fs::exists(merged_log)) {
      throw design::InputError(merged_log.string(), "",
                               "a campaign log exists: use --resume, or another -o");
    }
    d = load_campaign_design(o.design, o.sets, rank == 0);  // warnings once, by rank 0
    const campaign::CampaignSpec c = campaign_spec_of(d, o);
    settings = design::campaign_settings(d, c);
    header = campaign_header_of(d, settings, "design", design::parse_overrides(o.sets));
    report::FolderOptions opt;
    opt.out_dir = shard_dir(o.output_dir, rank, size);
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    opt.threads =
        o.threads > 0 ? o.threads : std::max(1, static_cast<int>(cores) / mpi.node_size());
    opt.resume = o.resume;
    opt.shard_index = rank;
    opt.shard_count = size;
    bool shown = false;
    if (rank == 0) opt.progress = terminal_progress(shown, "campaign (rank 0's shard)");
    const app::DesignCaseFlyer flyer(d, c);
    report::fly_campaign_folder(flyer, settings, header, opt);
    if (shown) std::fprintf(stderr, "\n");
  } catch (...) {
    failure = std::current_exception();
  }
  int mine = failure ? rank : size, first = size;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (first < size) {
    // The first failing rank reports (as main() would) before any rank exits: mpirun ends the
    // job at the first non-zero exit, which could cut the report short.
    int code = rank == first ? report_error(failure) : 0;
    std::cerr.flush();
    MPI_Bcast(&code, 1, MPI_INT, first, MPI_COMM_WORLD);
    return code;
  }

  // 2. Rank 0 merges; every rank leaves with its exit code.
  int code = kExitOk;
  if (rank == 0) {
    try {
      std::vector<std::string> dirs;
      for (int r = 0; r < size; ++r) dirs.push_back(shard_dir(o.output_dir, r, size));
      summary = report::merge_campaigns(dirs, o.output_dir, settings, header);
      std::cout << summary.dump(2) << "\n";
      std::cout.flush();
      code = summary_exit_code(summary, "campaign");
    } catch (...) {
      code = report_error(std::current_exception());
    }
    std::cerr.flush();
  }
  MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);  // after rank 0 has printed everything
  return code;
}

}  // namespace l1andi::cli
