#pragma once
// Shared by the libFuzzer targets: an input that reaches an invariant check it fails is a
// finding, reported by abort() (libFuzzer saves the input as crash-*).
#include <cstdio>
#include <cstdlib>

namespace l1andi::fuzz {

/// Aborts with a message when `ok` is false: the fuzzer's way to report a broken invariant.
inline void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
    std::abort();
  }
}

}  // namespace l1andi::fuzz
