#pragma once
// Input files of the `l1norm` and `bounds` subcommands.
//   l1norm: {"A": [[…]], "B": [[…]], "C": [[…]], "D": [[…]]}   (D optional, zero by default)
//   bounds: {"A_m", "G", "K_D", "lambda_min", "Gamma", "Q", "theta_b", "sigma_b", "d_theta",
//            "d_sigma"}   (matrices as arrays of rows; see analysis/l1_design.hpp)
// Optional in both: "description" (a string, ignored by the computation).

#include <nlohmann/json.hpp>
#include <string>

#include "l1andi/analysis/l1_design.hpp"
#include "l1andi/lti/state_space.hpp"

namespace l1andi::design {

/// Throws InputError naming the file and the key.
lti::StateSpace read_state_space(const nlohmann::json& doc, const std::string& file);

/// Throws InputError naming the file and the key. Validation of values (Hurwitz A_m,
/// invertible G, positive definite Q, ranges) happens in analysis::analyse_l1_design, whose
/// errors the caller maps with rethrow_as_input_error.
analysis::L1DesignInputs read_l1_design_inputs(const nlohmann::json& doc, const std::string& file);

/// Converts an l1andi::Error about a named object (subject "A", "K_D", …) into an InputError
/// pointing at the key of the same name at the top level of `file`.
[[noreturn]] void rethrow_as_input_error(const std::exception& e, const std::string& file);

}  // namespace l1andi::design
