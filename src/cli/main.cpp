// l1andi — command-line front end. Exit codes: 0 success; 1 internal error; 2 bad input or
// usage (one line on stderr naming the file, the JSON pointer and what was expected; nothing on
// stdout). CLI11's own codes (100-127) are mapped onto this scheme.

#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "l1andi/analysis/l1_design.hpp"
#include "l1andi/core/error.hpp"
#include "l1andi/core/version.hpp"
#include "l1andi/design/json_input.hpp"
#include "l1andi/design/lti_files.hpp"
#include "l1andi/lti/hinf_norm.hpp"
#include "l1andi/lti/l1_norm.hpp"
#include "l1andi/report/json_results.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

struct CommonOptions {
  std::string input;
  std::string output;  // empty: stdout
  double tol = 1e-9;
};

void add_common(CLI::App* cmd, CommonOptions& o, const std::string& what) {
  cmd->add_option("FILE", o.input, what)->required();
  cmd->add_option("--tol", o.tol,
                  "relative width of the certified enclosure of every L1 norm (default 1e-9)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            double v = 0.0;
            try {
              std::size_t used = 0;
              v = std::stod(text, &used);
              if (used != text.size()) return "expected a number, got '" + text + "'";
            } catch (const std::exception&) {
              return "expected a number, got '" + text + "'";
            }
            if (!(v >= 1e-14 && v <= 0.1)) return "must be in [1e-14, 0.1], got " + text;
            return {};
          },
          "in [1e-14, 0.1]"));
  cmd->add_option("-o,--output", o.output,
                  "write the JSON result to this file (atomically) instead of stdout");
}

void emit(const CommonOptions& o, const nlohmann::json& j) {
  const std::string text = j.dump(2) + "\n";
  if (o.output.empty()) {
    std::cout << text;
  } else {
    l1andi::report::write_file_atomically(o.output, text);
  }
}

int run_l1norm(const CommonOptions& o) {
  using namespace l1andi;
  const nlohmann::json doc = design::read_json_file(o.input);
  const lti::StateSpace sys = design::read_state_space(doc, o.input);
  lti::L1NormOptions opt;
  opt.relative_tolerance = o.tol;
  lti::L1NormResult l1;
  lti::HinfResult hinf;
  Eigen::VectorXd hankel;
  try {
    l1 = lti::l1_norm(sys, opt);
    hinf = lti::hinf_norm(sys);
    hankel = lti::hankel_singular_values(sys);
  } catch (const Error& e) {
    design::rethrow_as_input_error(e, o.input);  // e.g. unstable A → /A
  }
  emit(o, report::l1_norm_json(sys, l1, hinf, hankel, o.tol));
  return kExitOk;
}

int run_bounds(const CommonOptions& o) {
  using namespace l1andi;
  const nlohmann::json doc = design::read_json_file(o.input);
  const analysis::L1DesignInputs in = design::read_l1_design_inputs(doc, o.input);
  analysis::L1DesignAnalysis a;
  try {
    a = analysis::analyse_l1_design(in, o.tol);
  } catch (const Error& e) {
    design::rethrow_as_input_error(e, o.input);
  }
  emit(o, report::l1_design_json(a, o.tol));
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"l1andi " + std::string(l1andi::kVersion) +
               " - design, tuning and verification of L1-adaptive NDI flight controllers"};
  app.set_version_flag("--version", std::string("l1andi ") + l1andi::kVersion);
  app.require_subcommand(1);

  CommonOptions l1o, bo;
  CLI::App* l1 = app.add_subcommand(
      "l1norm",
      "Certified L1 norm (peak-to-peak gain) of a stable LTI system, with H-infinity and Hankel "
      "cross-checks. FILE: {\"A\": [[...]], \"B\": [[...]], \"C\": [[...]], \"D\": [[...]]} "
      "(D optional).");
  add_common(l1, l1o, "JSON file with the state-space matrices A, B, C and optionally D");
  CLI::App* bounds = app.add_subcommand(
      "bounds",
      "L1 design analysis: condition (16), P, Theta, bounds (35) and (42)-(43). FILE holds "
      "A_m, G, K_D, lambda_min, Gamma, Q, theta_b, sigma_b, d_theta, d_sigma.");
  add_common(bounds, bo, "JSON file with the raw design quantities");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "l1andi: " << e.what() << " (see l1andi --help)\n";
    return kExitBadInput;
  }

  try {
    if (l1->parsed()) return run_l1norm(l1o);
    if (bounds->parsed()) return run_bounds(bo);
  } catch (const l1andi::design::InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const l1andi::Error& e) {
    if (e.subject() == "output") {  // an unwritable -o path: a usage error
      std::cerr << e.what() << "\n";
      return kExitBadInput;
    }
    std::cerr << "l1andi: internal error: " << e.what() << "\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "l1andi: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitInternal;
}
