// Fuzz target: `--set /json/pointer=VALUE` parsing and application. The input is one override
// text; it is parsed (design::parse_override), applied to the shipped design and the result is
// validated and typed like any design. Contract: InputError or a loaded design; no other
// exception, no unbounded allocation (an array index far past the end is refused).
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "l1andi/design/design_file.hpp"
#include "l1andi/design/json_input.hpp"

namespace {
const std::string& shipped_design_text() {
  static const std::string text = [] {
    std::ifstream in(L1ANDI_SHIPPED_DESIGN, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  return text;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace l1andi;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const design::Override o = design::parse_override(text);
    (void)design::read_design_text(shipped_design_text(), "rcam_cruise.json", {o});
  } catch (const design::InputError&) {
  }
  return 0;
}
