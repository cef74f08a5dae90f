#include "l1andi/design/design_file.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <regex>
#include <sstream>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include "l1andi/core/error.hpp"
#include "l1andi/design/design_schema_text.hpp"  // generated: kDesignSchemaJson
#include "l1andi/design/json_input.hpp"

namespace l1andi::design {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

const nlohmann::json& schema_json() {
  static const nlohmann::json j = nlohmann::json::parse(design_schema_text());
  return j;
}

// Parsed once (thread-safe static initialisation); valijson::Schema is not copyable.
const valijson::Schema& compiled_schema() {
  static const std::unique_ptr<valijson::Schema> schema = [] {
    auto s = std::make_unique<valijson::Schema>();
    valijson::SchemaParser parser;
    valijson::adapters::NlohmannJsonAdapter adapter(schema_json());
    parser.populateSchema(adapter, *s);
    return s;
  }();
  return *schema;
}

// The schema node of a property path (tokens of the instance pointer) in `root`, following
// "properties", "items" and local "$ref"s; null when the path leaves the schema.
const nlohmann::json* schema_node(const nlohmann::json& root,
                                  const std::vector<std::string>& tokens) {
  const nlohmann::json* node = &root;
  auto resolve = [&](const nlohmann::json* n) {
    while (n != nullptr && n->is_object() && n->contains("$ref")) {
      const std::string ref = n->at("$ref").get<std::string>();  // "#/definitions/…"
      n = &root.at(nlohmann::json::json_pointer(ref.substr(1)));
    }
    return n;
  };
  node = resolve(node);
  for (const std::string& t : tokens) {
    if (node == nullptr || !node->is_object()) return nullptr;
    if (node->contains("properties") && node->at("properties").contains(t)) {
      node = resolve(&node->at("properties").at(t));
    } else if (node->contains("items") && node->at("items").is_object()) {
      node = resolve(&node->at("items"));
    } else if (node->contains("additionalProperties") &&
               node->at("additionalProperties").is_object()) {
      node = resolve(&node->at("additionalProperties"));
    } else {
      return nullptr;
    }
  }
  return node;
}

std::string join_pointer(const std::vector<std::string>& tokens) {
  std::string p;
  for (const std::string& t : tokens) p += "/" + escape_pointer_token(t);
  return p;
}

// The value at an instance path; null when there is none.
const nlohmann::json* value_at(const nlohmann::json& doc, const std::vector<std::string>& tokens) {
  const nlohmann::json* v = &doc;
  for (const std::string& t : tokens) {
    if (v->is_object() && v->contains(t)) {
      v = &v->at(t);
    } else if (v->is_array() && !t.empty() && t.size() <= 9 &&
               t.find_first_not_of("0123456789") == std::string::npos &&
               std::stoul(t) < v->size()) {
      v = &v->at(std::stoul(t));
    } else {
      return nullptr;
    }
  }
  return v;
}

// A JSON value for a message, cut at 80 characters.
std::string shown(const nlohmann::json& v) {
  std::string text = v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (text.size() > 80) text = text.substr(0, 77) + "...";
  return text;
}

// What was found, with its type where that is the point: "the string \"x\"", "an array [1]".
std::string found_typed(const nlohmann::json& v) {
  if (v.is_string()) return "the string " + shown(v);
  if (v.is_object()) return "an object " + shown(v);
  if (v.is_array()) return "an array " + shown(v);
  return shown(v);  // a number, true, false, null
}

// "a number", "an integer", "a string", "an object", "an array", "true or false", "null".
std::string type_phrase(const std::string& t) {
  if (t == "integer" || t == "object" || t == "array") return "an " + t;
  if (t == "boolean") return "true or false";
  if (t == "null") return "null";
  return "a " + t;
}

bool has_type(const nlohmann::json& v, const std::string& t) {
  if (t == "number") return v.is_number();
  if (t == "integer") return v.is_number_integer();  // valijson's strict types: 3.0 is not
  if (t == "string") return v.is_string();
  if (t == "object") return v.is_object();
  if (t == "array") return v.is_array();
  if (t == "boolean") return v.is_boolean();
  if (t == "null") return v.is_null();
  return true;
}

// "a, b or c".
std::string either(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    out += (i == 0 ? "" : i + 1 == items.size() ? " or " : ", ") + items[i];
  }
  return out;
}

// The value's range in a schema node: "> 0", "<= 11000", "in (-90, 90)"; empty without bounds.
std::string range_phrase(const nlohmann::json& node) {
  std::string lo, hi;
  if (node.contains("exclusiveMinimum")) {
    lo = "(" + node.at("exclusiveMinimum").dump();
  } else if (node.contains("minimum")) {
    lo = "[" + node.at("minimum").dump();
  }
  if (node.contains("exclusiveMaximum")) {
    hi = node.at("exclusiveMaximum").dump() + ")";
  } else if (node.contains("maximum")) {
    hi = node.at("maximum").dump() + "]";
  }
  if (!lo.empty() && !hi.empty()) return "in " + lo + ", " + hi;
  if (!lo.empty()) return (lo[0] == '(' ? "> " : ">= ") + lo.substr(1);
  if (!hi.empty()) return (hi.back() == ')' ? "< " : "<= ") + hi.substr(0, hi.size() - 1);
  return {};
}

bool in_range(const nlohmann::json& node, double v) {
  if (node.contains("exclusiveMinimum") && !(v > node.at("exclusiveMinimum").get<double>()))
    return false;
  if (node.contains("minimum") && !(v >= node.at("minimum").get<double>())) return false;
  if (node.contains("exclusiveMaximum") && !(v < node.at("exclusiveMaximum").get<double>()))
    return false;
  if (node.contains("maximum") && !(v <= node.at("maximum").get<double>())) return false;
  return true;
}

// "exactly 3 items", "at least 1 item", "from 2 to 4 items".
std::string count_phrase(const nlohmann::json& node, const char* min_key, const char* max_key,
                         const std::string& noun) {
  const auto plural = [&](std::size_t n) {
    return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
  };
  const bool has_min = node.contains(min_key), has_max = node.contains(max_key);
  const std::size_t lo = has_min ? node.at(min_key).get<std::size_t>() : 0;
  const std::size_t hi = has_max ? node.at(max_key).get<std::size_t>() : 0;
  if (has_min && has_max) {
    return lo == hi ? "exactly " + plural(lo) : "from " + std::to_string(lo) + " to " + plural(hi);
  }
  return has_min ? "at least " + plural(lo) : "at most " + plural(hi);
}

bool count_fits(const nlohmann::json& node, const char* min_key, const char* max_key,
                std::size_t n) {
  return !(node.contains(min_key) && n < node.at(min_key).get<std::size_t>()) &&
         !(node.contains(max_key) && n > node.at(max_key).get<std::size_t>());
}

// "expected …, found …" for the constraint of `node` that `v` violates (checked in the order
// type, const, enum, range, string length, pattern, array length, unique items, required keys,
// number of keys); empty when none does (the caller keeps the validator's own text).
std::string expected_found(const nlohmann::json& node, const nlohmann::json& v) {
  std::string noun = "a number";
  if (node.contains("type")) {
    std::vector<std::string> types;
    if (node.at("type").is_string()) {
      types.push_back(node.at("type").get<std::string>());
    } else {
      for (const nlohmann::json& t : node.at("type")) types.push_back(t.get<std::string>());
    }
    bool ok = false;
    std::vector<std::string> phrases;
    for (const std::string& t : types) {
      ok = ok || has_type(v, t);
      phrases.push_back(type_phrase(t));
    }
    if (!ok) return "expected " + either(phrases) + ", found " + found_typed(v);
    if (types.size() == 1) noun = type_phrase(types[0]);
  }
  if (node.contains("const") && v != node.at("const")) {
    return "expected " + shown(node.at("const")) + ", found " + shown(v);
  }
  if (node.contains("enum")) {
    const nlohmann::json& e = node.at("enum");
    if (std::find(e.begin(), e.end(), v) == e.end()) {
      std::vector<std::string> values;
      for (const nlohmann::json& x : e) values.push_back(shown(x));
      return "expected " + (values.size() == 1 ? values[0] : "one of " + either(values)) +
             ", found " + shown(v);
    }
  }
  if (v.is_number() && !in_range(node, v.get<double>())) {
    return "expected " + noun + " " + range_phrase(node) + ", found " + shown(v);
  }
  if (v.is_string()) {
    // JSON Schema counts characters (code points), not bytes.
    const std::string& t = v.get_ref<const std::string&>();
    const auto length = static_cast<std::size_t>(
        std::count_if(t.begin(), t.end(), [](char c) { return (c & 0xC0) != 0x80; }));
    if (!count_fits(node, "minLength", "maxLength", length)) {
      return "expected a string of " + count_phrase(node, "minLength", "maxLength", "character") +
             ", found " + shown(v);
    }
    if (node.contains("pattern")) {
      const std::string pattern = node.at("pattern").get<std::string>();
      try {
        if (!std::regex_search(t, std::regex(pattern, std::regex::ECMAScript))) {
          return "expected a string matching the regular expression " + pattern + ", found " +
                 shown(v);
        }
      } catch (const std::regex_error&) {
        // A pattern std::regex cannot compile: leave the judgement to the validator's text.
      }
    }
  }
  if (v.is_array()) {
    if (!count_fits(node, "minItems", "maxItems", v.size())) {
      return "expected an array of " + count_phrase(node, "minItems", "maxItems", "item") +
             ", found " + std::to_string(v.size()) + ": " + shown(v);
    }
    if (node.value("uniqueItems", false)) {
      for (std::size_t i = 0; i < v.size(); ++i) {
        for (std::size_t j = i + 1; j < v.size(); ++j) {
          if (v[i] == v[j]) {
            return "expected distinct items, found " + shown(v[i]) + " twice (items " +
                   std::to_string(i) + " and " + std::to_string(j) + ")";
          }
        }
      }
    }
  }
  if (v.is_object()) {
    if (node.contains("required")) {
      for (const nlohmann::json& k : node.at("required")) {
        if (!v.contains(k.get<std::string>())) {
          return "expected the required key '" + k.get<std::string>() +
                 "', found an object without it";
        }
      }
    }
    if (!count_fits(node, "minProperties", "maxProperties", v.size())) {
      return "expected an object of " +
             count_phrase(node, "minProperties", "maxProperties", "key") + ", found " +
             std::to_string(v.size()) + ": " + shown(v);
    }
  }
  return {};
}

Vec3 vec3(const nlohmann::json& j) {
  return Vec3(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>());
}

}  // namespace

const std::string& design_schema_text() {
  static const std::string text(kDesignSchemaJson);
  return text;
}

namespace {

// The InputError of the first violation in `results` (validation of `doc` failed).
InputError first_violation(valijson::ValidationResults& results, const nlohmann::json& doc,
                           const nlohmann::json& schema, const std::string& file) {
  valijson::ValidationResults::Error err;
  results.popError(err);  // the first error is the most specific one of the first failure
  std::vector<std::string> tokens;
  for (const std::string& c : err.context) {
    if (c.size() >= 2 && c.front() == '[' && c.back() == ']')
      tokens.push_back(c.substr(1, c.size() - 2));
  }
  std::string message = err.description;
  const nlohmann::json* node = schema_node(schema, tokens);
  const std::string unknown = "additionalProperties' constraints: '";
  if (const auto pos = message.find(unknown); pos != std::string::npos) {
    const std::string key =
        message.substr(pos + unknown.size(), message.size() - pos - unknown.size() - 2);
    std::string accepted;
    if (node != nullptr && node->contains("properties")) {
      for (const auto& [k, v] : node->at("properties").items()) {
        accepted += (accepted.empty() ? "" : ", ") + k;
      }
    }
    tokens.push_back(key);
    message = "unknown key (accepted keys here: " + accepted + ")";
  } else {
    const nlohmann::json* value = value_at(doc, tokens);
    std::string sentence;
    if (node != nullptr && value != nullptr) sentence = expected_found(*node, *value);
    if (sentence.empty()) {
      // A constraint this does not spell out: the validator's text and the value.
      sentence = message;
      if (value != nullptr) sentence += ", found " + shown(*value);
    }
    message = sentence;
    if (node != nullptr && node->contains("description")) {
      message += " (schema: " + node->at("description").get<std::string>() + ")";
    }
  }
  return InputError(file, tokens.empty() ? "/" : join_pointer(tokens), message);
}

}  // namespace

void validate_design_document(const nlohmann::json& doc, const std::string& file) {
  valijson::Validator validator;
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter adapter(doc);
  if (validator.validate(compiled_schema(), adapter, &results)) return;
  throw first_violation(results, doc, schema_json(), file);
}

void validate_against_schema(const nlohmann::json& doc, const nlohmann::json& schema,
                             const std::string& file) {
  valijson::Schema compiled;
  valijson::SchemaParser parser;
  valijson::adapters::NlohmannJsonAdapter schema_adapter(schema);
  parser.populateSchema(schema_adapter, compiled);
  valijson::Validator validator;
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter adapter(doc);
  if (validator.validate(compiled, adapter, &results)) return;
  throw first_violation(results, doc, schema, file);
}

std::vector<Override> parse_overrides(const std::vector<std::string>& texts) {
  std::vector<Override> out;
  for (const std::string& t : texts) out.push_back(parse_override(t));
  return out;
}

Override parse_override(const std::string& text) {
  if (!is_valid_utf8(text)) {
    // Fuzz finding: a non-JSON value became a string that made every later dump() throw.
    throw InputError("--set", "", "the override is not valid UTF-8 text");
  }
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--set", "", "expected /json/pointer=VALUE, got '" + text + "'");
  }
  Override o;
  o.pointer = text.substr(0, eq);
  if (o.pointer.front() != '/') {
    throw InputError("--set", "", "the pointer must start with '/', got '" + o.pointer + "'");
  }
  try {
    (void)nlohmann::json::json_pointer(o.pointer);  // RFC 6901 syntax (only ~0 and ~1 escapes)
  } catch (const nlohmann::json::exception&) {
    throw InputError(
        "--set", "",
        "malformed JSON pointer '" + o.pointer + "' (RFC 6901: '~' must be followed by 0 or 1)");
  }
  const std::string value = text.substr(eq + 1);
  // Text that is not JSON is a string; JSON text is parsed strictly (duplicate keys, depth and
  // size limits are errors, not a silent fallback to a string).
  if (nlohmann::json::accept(value)) {
    o.value = parse_json_text(value, "--set");
  } else {
    o.value = value;
  }
  return o;
}

void apply_override(nlohmann::json& doc, const Override& o) {
  // Named as the override: "--set POINTER", or the option it stands for (--mass).
  const auto error = [&o](const std::string& message) {
    return o.option.empty() ? InputError("--set", o.pointer, message, o.pointer)
                            : InputError(o.option, o.pointer, message);
  };
  // Walk the pointer as nlohmann's operator[] would, refusing what would grow an array by more
  // than one entry (operator[] fills the gap with nulls: a memory bomb for a large index).
  nlohmann::json::json_pointer ptr;
  try {
    ptr = nlohmann::json::json_pointer(o.pointer);
  } catch (const nlohmann::json::exception&) {
    throw error("malformed JSON pointer '" + o.pointer + "'");
  }
  std::vector<std::string> tokens;
  for (nlohmann::json::json_pointer p = ptr; !p.empty(); p.pop_back()) tokens.push_back(p.back());
  std::reverse(tokens.begin(), tokens.end());
  const nlohmann::json* node = &doc;
  for (const std::string& t : tokens) {
    const bool digits = !t.empty() && t.find_first_not_of("0123456789") == std::string::npos;
    if (node == nullptr) {
      // Below a member that does not exist yet, operator[] turns the new null into an array for
      // a numeric token and fills it up to that index (a memory bomb for a large one; found by
      // the set_override fuzzer): the new array is empty, so only "0" (or "-") is its end.
      if (digits && t != "0") {
        throw error("cannot apply --set here: array index '" + t +
                    "' out of range (a new array has 0 entries)");
      }
      continue;
    }
    if (node->is_array()) {
      if (t != "-" && (!digits || t.size() > 9 || std::stoul(t) > node->size())) {
        throw error("cannot apply --set here: array index '" + t + "' out of range (the " +
                    "array has " + std::to_string(node->size()) + " entries)");
      }
      node = (t != "-" && std::stoul(t) < node->size()) ? &(*node)[std::stoul(t)] : nullptr;
    } else if (node->is_object()) {
      const auto it = node->find(t);
      node = it == node->end() ? nullptr : &*it;
    } else if (!node->is_null()) {
      throw error(std::string("cannot apply --set here: the parent is a ") + node->type_name());
    } else {
      node = nullptr;
    }
  }
  try {
    doc[ptr] = o.value;
  } catch (const nlohmann::json::exception& e) {
    throw error(std::string("cannot apply --set here: ") + e.what());
  }
}

Design read_design(const std::string& path, const std::vector<Override>& overrides) {
  return read_design_document(read_json_file(path), path, overrides);
}

Design read_design_text(const std::string& text, const std::string& name,
                        const std::vector<Override>& overrides) {
  return read_design_document(parse_json_text(text, name), name, overrides);
}

namespace {

// The last override whose pointer is `pointer` or one of its parents: the value there is its.
const Override* override_at(const std::vector<Override>& overrides, const std::string& pointer) {
  for (auto it = overrides.rbegin(); it != overrides.rend(); ++it) {
    const std::string& p = it->pointer;
    if (pointer == p || (pointer.size() > p.size() && pointer.compare(0, p.size(), p) == 0 &&
                         pointer[p.size()] == '/')) {
      return &*it;
    }
  }
  return nullptr;
}

// A warning about the design named by its source: the override that put the value there.
Warning attributed(const Warning& w, const std::vector<Override>& overrides,
                   const std::string& path) {
  const Override* o = w.file == path ? override_at(overrides, w.pointer) : nullptr;
  if (o == nullptr) return w;
  if (!o->option.empty()) return {o->option, w.pointer, w.message};
  return {"--set", w.pointer, w.message, o->pointer};
}

Design read_validated(const nlohmann::json& doc, const std::string& path);

}  // namespace

Design read_design_document(nlohmann::json doc, const std::string& path,
                            const std::vector<Override>& overrides) {
  for (const Override& o : overrides) apply_override(doc, o);
  Design d;
  try {
    d = read_validated(doc, path);
  } catch (const InputError& e) {
    const Warning w = attributed({e.file(), e.pointer(), e.message()}, overrides, path);
    if (w.file == e.file()) throw;
    throw InputError(w.file, w.pointer, w.message, w.set_pointer);
  }
  for (Warning& w : d.warnings) w = attributed(w, overrides, path);
  return d;
}

namespace {

Design read_validated(const nlohmann::json& doc, const std::string& path) {
  validate_design_document(doc, path);

  Design d;
  d.file = path;
  d.resolved_json = doc.dump();
  d.schema_version = doc.at("schema_version").get<int>();
  d.description = doc.value("description", std::string());
  const nlohmann::json& af = doc.at("airframe");
  d.airframe_model = af.at("model").get<std::string>();
  d.rcam.transfer = af.value("moment_transfer", std::string("consistent")) == "public"
                        ? airframe::MomentTransfer::public_form
                        : airframe::MomentTransfer::consistent;
  d.rcam.a0 = af.value("lift_a0", d.rcam.a0);
  d.rcam.thrust_per_throttle_N =
      af.value("thrust_per_throttle_N_per_rad", d.rcam.thrust_per_throttle_N);
  const nlohmann::json& mass = doc.at("mass");
  d.mass_kg = mass.at("mass_kg").get<double>();
  if (mass.contains("inertia_cg_kg_m2")) {
    Mat3 J;
    for (int i = 0; i < 3; ++i) J.row(i) = vec3(mass.at("inertia_cg_kg_m2").at(i)).transpose();
    if ((J - J.transpose()).norm() > 1e-12 * J.norm()) {
      throw InputError(path, "/mass/inertia_cg_kg_m2", "the inertia tensor must be symmetric");
    }
    if (Eigen::SelfAdjointEigenSolver<Mat3>(J).eigenvalues().minCoeff() <= 0.0) {
      throw InputError(path, "/mass/inertia_cg_kg_m2",
                       "the inertia tensor must be positive definite");
    }
    d.inertia_cg_kg_m2 = J;
  }
  const nlohmann::json& fc = doc.at("flight_condition");
  d.flight.airspeed_m_s = fc.at("airspeed_m_s").get<double>();
  d.flight.altitude_m = fc.at("altitude_m").get<double>();
  d.flight.flight_path_rad = fc.value("flight_path_deg", 0.0) * kDegToRad;
  d.flight.closing = fc.value("trim_closing", std::string("wings_level")) == "zero_sideslip"
                         ? airframe::TrimClosing::zero_sideslip
                         : airframe::TrimClosing::wings_level;
  const nlohmann::json& cg = doc.at("cg");
  d.cg.offset_m = vec3(cg.at("offset_m"));
  if (cg.contains("shift_m")) d.cg.shift_m = vec3(cg.at("shift_m"));
  d.cg.envelope_min_m = vec3(cg.at("envelope").at("min_m"));
  d.cg.envelope_max_m = vec3(cg.at("envelope").at("max_m"));
  for (int k = 0; k < 3; ++k) {
    if (d.cg.envelope_min_m(k) > d.cg.envelope_max_m(k)) {
      throw InputError(path, "/cg/envelope/max_m/" + std::to_string(k),
                       "the upper corner must be >= the lower corner (" +
                           std::to_string(d.cg.envelope_min_m(k)) + ")");
    }
  }
  if (doc.contains("controller")) {
    const nlohmann::json& ctl = doc.at("controller");
    control::RateControllerParams& rp = d.rate_controller;
    if (ctl.contains("rate")) {
      const nlohmann::json& r = ctl.at("rate");
      if (r.contains("omega_rad_s")) rp.omega_rad_s = vec3(r.at("omega_rad_s"));
      rp.K_D = r.value("K_D", rp.K_D);
      rp.Gamma = r.value("Gamma", rp.Gamma);
      if (r.contains("Q_diag")) rp.Q = vec3(r.at("Q_diag")).asDiagonal();
      const double eps = r.value("projection_boundary_layer", 0.1);
      if (r.contains("lambda_box")) {
        rp.lambda_box = {Eigen::Vector3d::Constant(r.at("lambda_box").at(0).get<double>()),
                         Eigen::Vector3d::Constant(r.at("lambda_box").at(1).get<double>()), eps};
      }
      const double tb = r.value("theta_box_abs", rp.theta_box.upper(0));
      const double sb = r.value("sigma_box_abs", rp.sigma_box.upper(0));
      rp.theta_box = {Eigen::Vector3d::Constant(-tb), Eigen::Vector3d::Constant(tb), eps};
      rp.sigma_box = {Eigen::Vector3d::Constant(-sb), Eigen::Vector3d::Constant(sb), eps};
      rp.lambda_box.boundary_layer = eps;
      d.controller_sample_time_s = r.value("sample_time_s", d.controller_sample_time_s);
    }
    if (ctl.contains("outer")) {
      const nlohmann::json& o = ctl.at("outer");
      if (o.contains("omega_rad_s")) d.outer_loop.omega_rad_s = vec3(o.at("omega_rad_s"));
      if (o.contains("zeta")) d.outer_loop.zeta = vec3(o.at("zeta"));
      if (o.contains("rate_limit_deg_s")) {
        d.outer_loop.rate_limit_rad_s = vec3(o.at("rate_limit_deg_s")) * kDegToRad;
      }
    }
    d.controller_rationale = ctl.value("rationale", std::string());
    try {
      rp.validate();
    } catch (const Error& e) {
      // Parameter names of RateControllerParams → keys of /controller/rate.
      const std::string key = e.subject() == "Q"           ? "Q_diag"
                              : e.subject() == "theta_box" ? "theta_box_abs"
                              : e.subject() == "sigma_box" ? "sigma_box_abs"
                                                           : e.subject();
      throw InputError(path, "/controller/rate/" + key, e.what());
    }
    try {
      d.outer_loop.validate();
    } catch (const Error& e) {
      throw InputError(path, "/controller/outer/" + e.subject(), e.what());
    }
  }
  read_scenarios(doc, path, d);
  read_campaign(doc, path, d);
  read_tuning(doc, d);
  d.actuator_set = doc.at("actuators").at("set").get<std::string>();
  if (doc.at("actuators").contains("channels")) {
    for (const auto& [name, j] : doc.at("actuators").at("channels").items()) {
      ActuatorChannelOverride& c = d.actuator_channels[name];
      if (j.contains("bandwidth_rad_s")) c.bandwidth_rad_s = j.at("bandwidth_rad_s").get<double>();
      if (j.contains("min")) c.min = j.at("min").get<double>();
      if (j.contains("max")) c.max = j.at("max").get<double>();
      if (j.contains("rate_limit")) c.rate_limit = j.at("rate_limit").get<double>();
      if (j.contains("confirmed")) c.confirmed = j.at("confirmed").get<bool>();
    }
  }
  try {
    (void)actuator_set(d, 2);  // limits consistent (min < max), names the channel otherwise
  } catch (const Error& e) {
    throw InputError(path, "/actuators/channels/" + e.subject(), e.what());
  }
  d.warnings = plausibility_warnings(d);
  return d;
}

}  // namespace

std::unique_ptr<airframe::AirframeModel> make_airframe(const Design& d) {
  return std::make_unique<airframe::RcamModel>(d.rcam);  // the schema admits only "rcam" (v1)
}

airframe::MassProperties mass_properties(const Design& d, const airframe::AirframeModel& model) {
  airframe::MassProperties m = model.nominal_mass_properties();
  const double scale = d.mass_kg / m.mass_kg;  // inertia per unit mass kept (RCAM data form)
  m.J_cg = d.inertia_cg_kg_m2 ? *d.inertia_cg_kg_m2 : Mat3(m.J_cg * scale);
  m.mass_kg = d.mass_kg;
  m.cg_offset_m = d.cg.offset_m;
  return m;
}

airframe::ActuatorSet actuator_set(const Design& d, int engines) {
  airframe::ActuatorSet set = d.actuator_set == "rcam" ? airframe::rcam_actuators(engines)
                                                       : airframe::paper_actuators(engines);
  for (airframe::ActuatorChannel& c : set.channels) {
    const auto it = d.actuator_channels.find(c.name);
    if (it == d.actuator_channels.end()) continue;
    const ActuatorChannelOverride& o = it->second;
    const bool throttle = c.name.rfind("throttle", 0) == 0;
    const double scale = throttle ? 1.0 : kDegToRad;  // surfaces in deg in the file
    c.bandwidth_rad_s = o.bandwidth_rad_s.value_or(c.bandwidth_rad_s);
    if (o.min) c.min = *o.min * scale;
    if (o.max) c.max = *o.max * scale;
    if (o.rate_limit) c.rate_limit = *o.rate_limit * scale;
    c.confirmed = o.confirmed.value_or(c.confirmed);
  }
  set.validate();
  return set;
}

airframe::TrimRequest trim_request(const Design& d, const airframe::AirframeModel& model) {
  airframe::TrimRequest rq;
  rq.airspeed_m_s = d.flight.airspeed_m_s;
  rq.altitude_m = d.flight.altitude_m;
  rq.flight_path_rad = d.flight.flight_path_rad;
  rq.closing = d.flight.closing;
  rq.mass = mass_properties(d, model);
  return rq;
}

nlohmann::json resolved_document(const Design& d) { return nlohmann::json::parse(d.resolved_json); }

std::string design_file_text(const Design& d) { return resolved_document(d).dump(2) + "\n"; }

std::string design_schema_markdown() {
  std::ostringstream os;
  const nlohmann::json& s = schema_json();
  os << "# Design file reference\n\n"
     << "Generated from `designs/schema/design.schema.json` by `l1andi schema --markdown`; do "
        "not edit by hand (a test checks that this file is current).\n\n"
     << s.at("description").get<std::string>() << "\n\n"
     << "| key | type | required | description |\n|---|---|---|---|\n";
  std::function<void(const nlohmann::json&, const std::string&)> walk =
      [&](const nlohmann::json& node, const std::string& prefix) {
        const nlohmann::json* n = &node;
        while (n->contains("$ref")) {
          n = &s.at(nlohmann::json::json_pointer(n->at("$ref").get<std::string>().substr(1)));
        }
        // Maps (`/scenarios/NAME`) and arrays of objects (`…/commands/N`) document their members.
        if (n->contains("additionalProperties") && n->at("additionalProperties").is_object()) {
          walk(n->at("additionalProperties"), prefix + "/NAME");
        }
        if (n->contains("items") && n->at("items").is_object()) walk(n->at("items"), prefix + "/N");
        if (!n->contains("properties")) return;
        const nlohmann::json required = n->value("required", nlohmann::json::array());
        for (const auto& [key, child] : n->at("properties").items()) {
          const std::string path = prefix + "/" + key;
          const nlohmann::json* c = &child;
          std::string type;
          if (c->contains("$ref")) {
            type = c->at("$ref").get<std::string>().substr(std::string("#/definitions/").size());
          } else if (c->contains("enum")) {
            for (const auto& e : c->at("enum"))
              type += (type.empty() ? "" : " \\| ") + e.get<std::string>();
          } else if (c->contains("const")) {
            type = "const " + c->at("const").dump();
          } else {
            type = c->value("type", std::string());
          }
          const bool req = std::find(required.begin(), required.end(), key) != required.end();
          os << "| `" << path << "` | " << type << " | " << (req ? "yes" : "no") << " | "
             << child.value("description", std::string()) << " |\n";
          walk(child, path);
        }
      };
  walk(s, "");
  os << "\nTypes: `vector3` = "
     << s.at("/definitions/vector3/description"_json_pointer).get<std::string>()
     << " `matrix3` = " << s.at("/definitions/matrix3/description"_json_pointer).get<std::string>()
     << "\n";
  return os.str();
}

}  // namespace l1andi::design
