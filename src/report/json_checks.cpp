#include "l1andi/report/json_checks.hpp"

#include <cmath>

#include "l1andi/core/error.hpp"
#include "l1andi/design/json_input.hpp"  // escape_pointer_token

namespace l1andi::report {
namespace {

void collect(const nlohmann::json& j, const std::string& pointer, std::vector<std::string>& out,
             std::size_t limit) {
  if (out.size() >= limit) return;
  if (j.is_number_float()) {
    if (!std::isfinite(j.get<double>())) out.push_back(pointer.empty() ? "/" : pointer);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      collect(j[i], pointer + "/" + std::to_string(i), out, limit);
    }
  } else if (j.is_object()) {
    for (const auto& [key, v] : j.items()) {
      collect(v, pointer + "/" + design::escape_pointer_token(key), out, limit);
    }
  }
}

}  // namespace

std::vector<std::string> non_finite_pointers(const nlohmann::json& j, std::size_t limit) {
  std::vector<std::string> out;
  collect(j, "", out, limit);
  return out;
}

std::vector<std::string> null_non_finite(nlohmann::json& j) {
  std::vector<std::string> bad = non_finite_pointers(j, static_cast<std::size_t>(-1));
  for (const std::string& p : bad) j[nlohmann::json::json_pointer(p == "/" ? "" : p)] = nullptr;
  return bad;
}

std::string dump_finite(const nlohmann::json& j, int indent) {
  const std::vector<std::string> bad = non_finite_pointers(j, 1);
  if (!bad.empty()) {
    throw Error("internal", "a non-finite number at " + bad.front() +
                                " would be written as null (a bug: undefined values must be "
                                "explicit nulls)");
  }
  return j.dump(indent);
}

}  // namespace l1andi::report
