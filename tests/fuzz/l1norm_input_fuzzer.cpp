// Fuzz target: the input file of `l1andi l1norm` ({"A", "B", "C", "D"}), then the certified L1
// norm itself on small systems (at most 4 states, a step budget so that one input stays well
// under a second). Contract: InputError or l1andi::Error (e.g. A not Hurwitz) for bad input;
// otherwise a finite enclosure lower <= value <= upper. Any other exception is a crash.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "l1andi/core/error.hpp"
#include "l1andi/design/json_input.hpp"
#include "l1andi/design/lti_files.hpp"
#include "l1andi/lti/l1_norm.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace l1andi;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const nlohmann::json doc = design::parse_json_text(text, "fuzz.json");
    const lti::StateSpace sys = design::read_state_space(doc, "fuzz.json");
    if (sys.states() > 4 || sys.inputs() > 4 || sys.outputs() > 4) return 0;
    lti::L1NormOptions opt;
    opt.relative_tolerance = 1e-6;
    opt.max_passes = 1;
    opt.max_steps = 20'000;
    const lti::L1NormResult r = lti::l1_norm(sys, opt);
    // Certified enclosure: the bounds are finite (or +inf upper when the budget ran out, which
    // l1_norm reports as not converged) and ordered; 1e-12 relative slack for the midpoint.
    fuzz::check(!std::isnan(r.lower) && !std::isnan(r.value) && !std::isnan(r.upper),
                "no NaN in the L1 enclosure");
    fuzz::check(r.lower >= 0.0 && r.lower <= r.upper, "0 <= lower <= upper");
    fuzz::check(r.value >= r.lower * (1 - 1e-12) && r.value <= r.upper * (1 + 1e-12),
                "lower <= value <= upper");
    fuzz::check(!r.converged || std::isfinite(r.upper), "a converged norm is finite");
  } catch (const design::InputError&) {
  } catch (const Error&) {
  }
  return 0;
}
