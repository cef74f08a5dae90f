// Fuzz target: the input file of `l1andi bounds` (A_m, G, K_D, lambda_min, Gamma, Q, theta_b,
// sigma_b, d_theta, d_sigma), then the analysis on 1x1 and 2x2 designs at a loose tolerance.
// Contract: InputError or l1andi::Error (non-Hurwitz A_m, singular G, indefinite Q, ranges) for
// bad input; otherwise no NaN in the certified quantities. Any other exception is a crash.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "l1andi/analysis/l1_design.hpp"
#include "l1andi/core/error.hpp"
#include "l1andi/design/json_input.hpp"
#include "l1andi/design/lti_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace l1andi;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const nlohmann::json doc = design::parse_json_text(text, "fuzz.json");
    const analysis::L1DesignInputs in = design::read_l1_design_inputs(doc, "fuzz.json");
    if (in.A_m.rows() > 2) return 0;
    const analysis::L1DesignAnalysis a = analysis::analyse_l1_design(in, 1e-4);
    fuzz::check(!std::isnan(a.condition_value_upper), "no NaN in the certified condition (16)");
    fuzz::check(a.condition_value <= a.condition_value_upper * (1 + 1e-12) ||
                    std::isinf(a.condition_value_upper),
                "condition value <= its certified upper bound");
    fuzz::check(a.condition_met == (a.condition_value_upper < 1.0), "(16) judged on the upper");
  } catch (const design::InputError&) {
  } catch (const Error&) {
  }
  return 0;
}
