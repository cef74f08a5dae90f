#pragma once
// Option helpers shared by the subcommands.
#include <CLI/CLI.hpp>

namespace l1andi::cli {

/// A repeatable option that takes exactly one value per occurrence (`--set A --set B`), so that it
/// never swallows the positional arguments that follow it.
inline CLI::Option* one_value_each(CLI::Option* o) {
  return o->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)->allow_extra_args(
      false);
}

}  // namespace l1andi::cli
