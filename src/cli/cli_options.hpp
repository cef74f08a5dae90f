#pragma once
// Option helpers shared by the subcommands.
#include <CLI/CLI.hpp>
#include <charconv>
#include <limits>
#include <string>
#include <system_error>

#include "l1andi/design/json_input.hpp"

namespace l1andi::cli {

/// A repeatable option that takes exactly one value per occurrence (`--set A --set B`), so that it
/// never swallows the positional arguments that follow it.
inline CLI::Option* one_value_each(CLI::Option* o) {
  return o->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)->allow_extra_args(
      false);
}

/// A check for an integer option of type T: a decimal number (optional '-', digits) within T's
/// range, else "NUMBER is out of range (…)" or "expected a whole decimal number". CLI11's own
/// conversion would clamp 99999999999999999999 to the 64-bit maximum, wrap −1 to 2^64 − 1 for an
/// unsigned option and read 0x10 as hexadecimal, 010 as octal; the check rewrites the accepted
/// number in canonical decimal, so the conversion that follows reads exactly that number.
template <class T>
CLI::Validator whole_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::string digits = text.substr(!text.empty() && text[0] == '-' ? 1 : 0);
        if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) {
          return "expected a whole decimal number, got '" + text + "'";
        }
        T value{};
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (ec == std::errc::result_out_of_range ||
            (ec == std::errc() && end != text.data() + text.size()) ||
            (ec == std::errc::invalid_argument && text[0] == '-')) {
          return text + " is out of range (expected a whole number from " +
                 std::to_string(std::numeric_limits<T>::min()) + " to " +
                 std::to_string(std::numeric_limits<T>::max()) + ")";
        }
        if (ec != std::errc()) return "expected a whole decimal number, got '" + text + "'";
        text = std::to_string(value);
        return {};
      },
      "INT", "whole_number");
}

/// The largest campaign flown without `--force` (docs/errors.md "Limits"): 100 000 runs of five
/// controllers take about 20 min on 2 cores and a 1 GiB runs.jsonl; a typo such as
/// `--runs 1000000000` must not start a month-long job.
inline constexpr long kMaxRunsWithoutForce = 100'000;

/// Throws InputError("--runs", …) for runs < 1, or above kMaxRunsWithoutForce unless forced.
inline void check_run_count(long runs, bool force) {
  if (runs < 1) throw design::InputError("--runs", "", "expected a number of runs >= 1");
  if (runs > kMaxRunsWithoutForce && !force) {
    throw design::InputError("--runs", "",
                             std::to_string(runs) + " runs is more than the maximum of " +
                                 std::to_string(kMaxRunsWithoutForce) +
                                 " (add --force to fly them anyway)");
  }
}

}  // namespace l1andi::cli
