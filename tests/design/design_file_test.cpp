// The design file: typed reading of the shipped design, every class of schema violation as an
// InputError naming the file and the JSON pointer, `--set` overrides (parsed, applied before
// validation), the airframe / mass / trim request built from a design, and the generated
// reference documentation kept current with the schema.
#include "l1andi/design/design_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "l1andi/airframe/rcam.hpp"
#include "l1andi/design/json_input.hpp"
#include "support/temp_dir.hpp"
#include "support/design.hpp"

namespace l1andi::design {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Round-off allowance for a product or quotient of a few doubles: a handful of ulps.
constexpr double kRoundTol = 1e-14;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const fs::path kSource(L1ANDI_SOURCE_DIR);
const std::string kCruisePath = (kSource / "designs" / "rcam_cruise.json").string();

// The shipped design and schema, parsed by nlohmann directly (not through the code under test).
json cruise_doc() { return json::parse(slurp(kCruisePath)); }
json schema_doc() { return json::parse(slurp(kSource / "designs" / "schema" / "design.schema.json")); }

// docs/airframes.md §1.3: RCAM inertia tensor per unit mass (body axes, tensor form), m².
Mat3 rcam_inertia_per_mass_m2() {
  Mat3 J;
  J << 40.07, 0.0, -2.0923,  //
      0.0, 64.0, 0.0,        //
      -2.0923, 0.0, 99.92;
  return J;
}

using l1andi::testing::catch_input_error;

// Each test gets its own folder for the design files it writes.
class DesignFile : public l1andi::testing::TempDirTest {
 protected:
  std::string write_design(const json& doc, const std::string& name = "design.json") const {
    return write(name, doc.dump(2));
  }
  // The InputError of reading `doc` (written to a file of the test folder).
  InputError read_error(const json& doc, const std::vector<Override>& overrides = {}) {
    path_ = write_design(doc);
    return catch_input_error([&] { (void)read_design(path_, overrides); });
  }
  std::string path_;
};

// ---- Reading the shipped design ----------------------------------------------------------------

TEST_F(DesignFile, ReadsShippedCruiseDesignIntoTypedValues) {
  const Design d = read_design(kCruisePath);
  EXPECT_EQ(d.file, kCruisePath);
  EXPECT_EQ(d.schema_version, 1);
  EXPECT_EQ(d.description.rfind("RCAM in the paper's cruise condition", 0), 0u) << d.description;
  EXPECT_EQ(d.airframe_model, "rcam");
  EXPECT_EQ(d.rcam.transfer, airframe::MomentTransfer::consistent);
  // Decimal literals of the file, read to the same double.
  EXPECT_EQ(d.rcam.a0, 15.212);
  EXPECT_EQ(d.rcam.thrust_per_throttle_N, 1177200.0);
  EXPECT_EQ(d.mass_kg, 120000.0);
  EXPECT_FALSE(d.inertia_cg_kg_m2.has_value());
  EXPECT_EQ(d.flight.airspeed_m_s, 80.0);
  EXPECT_EQ(d.flight.altitude_m, 500.0);
  EXPECT_EQ(d.flight.flight_path_rad, 0.0);
  EXPECT_EQ(d.flight.closing, airframe::TrimClosing::wings_level);
  EXPECT_EQ(d.cg.offset_m, Vec3::Zero());
  ASSERT_TRUE(d.cg.shift_m.has_value());
  EXPECT_EQ(*d.cg.shift_m, Vec3(0.2, 0.3, 0.25));
  EXPECT_EQ(d.cg.envelope_min_m, Vec3(-0.3, -0.4, -0.3));
  EXPECT_EQ(d.cg.envelope_max_m, Vec3(0.3, 0.4, 0.3));
  EXPECT_EQ(d.actuator_set, "paper");
}

TEST_F(DesignFile, KeepsTheDocumentItRead) {
  const Design d = read_design(kCruisePath);
  EXPECT_EQ(json::parse(d.resolved_json), cruise_doc());
  EXPECT_EQ(d.resolved_json, cruise_doc().dump());  // the canonical text that is hashed
}

TEST_F(DesignFile, ShippedDesignSatisfiesTheSchema) {
  EXPECT_NO_THROW(validate_design_document(cruise_doc(), kCruisePath));
}

TEST_F(DesignFile, ConvertsFlightPathDegreesToRadians) {
  json doc = cruise_doc();
  doc["flight_condition"]["flight_path_deg"] = 3.0;
  const Design d = read_design(write_design(doc));
  // 3° = 3π/180 rad exactly; the two orders of evaluation differ by at most an ulp or two.
  EXPECT_DOUBLE_EQ(d.flight.flight_path_rad, 3.0 * std::numbers::pi / 180.0);
}

TEST_F(DesignFile, NegativeFlightPathIsDescent) {
  json doc = cruise_doc();
  doc["flight_condition"]["flight_path_deg"] = -3.0;
  EXPECT_DOUBLE_EQ(read_design(write_design(doc)).flight.flight_path_rad,
                   -3.0 * std::numbers::pi / 180.0);
}

TEST_F(DesignFile, OptionalKeysTakeTheDefaultsTheSchemaDocuments) {
  json doc = cruise_doc();
  doc.erase("description");
  doc["airframe"].erase("moment_transfer");
  doc["airframe"].erase("lift_a0");
  doc["airframe"].erase("thrust_per_throttle_N_per_rad");
  doc["flight_condition"].erase("flight_path_deg");
  doc["flight_condition"].erase("trim_closing");
  doc["cg"].erase("shift_m");
  doc.erase("scenarios");  // their CG shifts default to /cg/shift_m (see ScenarioShiftNeedsATarget)
  doc.erase("campaign");   // it names a scenario
  const Design d = read_design(write_design(doc));
  // The defaults stated in the schema's descriptions (docs/design-file.md).
  EXPECT_EQ(d.description, "");
  EXPECT_EQ(d.rcam.transfer, airframe::MomentTransfer::consistent);
  EXPECT_EQ(d.rcam.a0, 15.212);
  EXPECT_NEAR(d.rcam.thrust_per_throttle_N, 120000.0 * 9.81, kRoundTol * 1177200.0);
  EXPECT_EQ(d.flight.flight_path_rad, 0.0);
  EXPECT_EQ(d.flight.closing, airframe::TrimClosing::wings_level);
  EXPECT_FALSE(d.cg.shift_m.has_value());
}

TEST_F(DesignFile, ReadsPublicTransferAndZeroSideslipClosing) {
  json doc = cruise_doc();
  doc["airframe"]["moment_transfer"] = "public";
  doc["flight_condition"]["trim_closing"] = "zero_sideslip";
  const Design d = read_design(write_design(doc));
  EXPECT_EQ(d.rcam.transfer, airframe::MomentTransfer::public_form);
  EXPECT_EQ(d.flight.closing, airframe::TrimClosing::zero_sideslip);
}

TEST_F(DesignFile, ReadsTheRcamActuatorSet) {
  json doc = cruise_doc();
  doc["actuators"]["set"] = "rcam";
  EXPECT_EQ(read_design(write_design(doc)).actuator_set, "rcam");
}

TEST_F(DesignFile, ReadsGivenInertiaTensorRowByRow) {
  json doc = cruise_doc();
  doc["mass"]["inertia_cg_kg_m2"] = {{5e6, 0, -2e5}, {0, 8e6, 0}, {-2e5, 0, 1.2e7}};
  const Design d = read_design(write_design(doc));
  ASSERT_TRUE(d.inertia_cg_kg_m2.has_value());
  Mat3 expected;
  expected << 5e6, 0, -2e5, 0, 8e6, 0, -2e5, 0, 1.2e7;
  EXPECT_EQ(*d.inertia_cg_kg_m2, expected);
}

// ---- Schema violations: InputError with the file and the JSON pointer ------------------------

struct SchemaCase {
  std::string name;                  // test name suffix
  std::function<void(json&)> edit;   // turns the shipped design into a bad one
  std::string pointer;               // expected JSON pointer
  std::string message;               // expected part of the message
  friend void PrintTo(const SchemaCase& c, std::ostream* os) { *os << c.name; }
};

class DesignFileViolation : public DesignFile, public ::testing::WithParamInterface<SchemaCase> {};

TEST_P(DesignFileViolation, IsInputErrorNamingFileAndPointer) {
  const SchemaCase& c = GetParam();
  json doc = cruise_doc();
  c.edit(doc);
  const InputError e = read_error(doc);
  EXPECT_EQ(e.file(), path_);
  EXPECT_EQ(e.pointer(), c.pointer) << e.what();
  EXPECT_NE(e.message().find(c.message), std::string::npos)
      << "expected \"" << c.message << "\" in: " << e.what();
  EXPECT_EQ(std::string(e.what()), path_ + ": " + c.pointer + ": " + e.message());
}

INSTANTIATE_TEST_SUITE_P(
    Cases, DesignFileViolation,
    ::testing::Values(
        // Missing required keys are reported at the object that lacks them, naming the key.
        SchemaCase{"MissingMassKg", [](json& d) { d["mass"].erase("mass_kg"); }, "/mass",
                   "'mass_kg'"},
        SchemaCase{"MissingEnvelopeMax", [](json& d) { d["cg"]["envelope"].erase("max_m"); },
                   "/cg/envelope", "'max_m'"},
        SchemaCase{"MissingTopLevelSection", [](json& d) { d.erase("cg"); }, "/", "'cg'"},
        SchemaCase{"MissingSchemaVersion", [](json& d) { d.erase("schema_version"); }, "/",
                   "'schema_version'"},
        // Wrong JSON types: what was expected and what was found.
        SchemaCase{"MassAsString", [](json& d) { d["mass"]["mass_kg"] = "heavy"; },
                   "/mass/mass_kg", "expected a number, found the string \"heavy\""},
        SchemaCase{"SectionNotAnObject", [](json& d) { d["mass"] = 3; }, "/mass",
                   "expected an object, found 3"},
        SchemaCase{"DescriptionNotAString", [](json& d) { d["description"] = 3; }, "/description",
                   "expected a string, found 3"},
        SchemaCase{"DocumentNotAnObject", [](json& d) { d = json::array({1, 2}); }, "/",
                   "expected an object, found an array [1,2]"},
        // Enumerations and the version constant; the message quotes the schema's description
        // (what is expected).
        SchemaCase{"ModelF16", [](json& d) { d["airframe"]["model"] = "f16"; }, "/airframe/model",
                   "Airframe model: rcam"},
        SchemaCase{"MomentTransferMisspelt",
                   [](json& d) { d["airframe"]["moment_transfer"] = "Public"; },
                   "/airframe/moment_transfer",
                   "expected one of \"consistent\" or \"public\", found \"Public\""},
        SchemaCase{"TrimClosingUnknown",
                   [](json& d) { d["flight_condition"]["trim_closing"] = "coordinated"; },
                   "/flight_condition/trim_closing",
                   "expected one of \"wings_level\" or \"zero_sideslip\", found \"coordinated\""},
        SchemaCase{"ActuatorSetUnknown", [](json& d) { d["actuators"]["set"] = "f16"; },
                   "/actuators/set", "expected one of \"paper\" or \"rcam\", found \"f16\""},
        SchemaCase{"SchemaVersionTwo", [](json& d) { d["schema_version"] = 2; }, "/schema_version",
                   "Only 1 exists"},
        SchemaCase{"SchemaVersionAsString", [](json& d) { d["schema_version"] = "1"; },
                   "/schema_version", "Only 1 exists"},
        // Ranges: the bound appears in the message.
        SchemaCase{"AltitudeAboveTroposphere",
                   [](json& d) { d["flight_condition"]["altitude_m"] = 12000; },
                   "/flight_condition/altitude_m", "11000"},
        SchemaCase{"AltitudeBelowRange", [](json& d) { d["flight_condition"]["altitude_m"] = -501; },
                   "/flight_condition/altitude_m", "-500"},
        SchemaCase{"MassZero", [](json& d) { d["mass"]["mass_kg"] = 0; }, "/mass/mass_kg",
                   "expected a number > 0, found 0"},
        SchemaCase{"MassNegative", [](json& d) { d["mass"]["mass_kg"] = -120000; }, "/mass/mass_kg",
                   "expected a number > 0, found -120000"},
        SchemaCase{"AirspeedZero", [](json& d) { d["flight_condition"]["airspeed_m_s"] = 0; },
                   "/flight_condition/airspeed_m_s", "expected a number > 0, found 0"},
        SchemaCase{"ThrustGainZero",
                   [](json& d) { d["airframe"]["thrust_per_throttle_N_per_rad"] = 0; },
                   "/airframe/thrust_per_throttle_N_per_rad", "expected a number > 0, found 0"},
        SchemaCase{"FlightPath95", [](json& d) { d["flight_condition"]["flight_path_deg"] = 95; },
                   "/flight_condition/flight_path_deg", "90"},
        SchemaCase{"FlightPathExactly90IsExcluded",
                   [](json& d) { d["flight_condition"]["flight_path_deg"] = 90; },
                   "/flight_condition/flight_path_deg", "90"},
        SchemaCase{"FlightPathMinus90IsExcluded",
                   [](json& d) { d["flight_condition"]["flight_path_deg"] = -90; },
                   "/flight_condition/flight_path_deg", "-90"},
        // Vectors and matrices: length, and non-numbers with the index in the pointer.
        SchemaCase{"OffsetWithTwoItems", [](json& d) { d["cg"]["offset_m"] = {0.0, 0.0}; },
                   "/cg/offset_m", "3"},
        SchemaCase{"OffsetWithFourItems", [](json& d) { d["cg"]["offset_m"] = {0, 0, 0, 0}; },
                   "/cg/offset_m", "3"},
        SchemaCase{"OffsetNotAnArray", [](json& d) { d["cg"]["offset_m"] = 0.2; }, "/cg/offset_m",
                   "expected an array, found 0.2"},
        SchemaCase{"StringInsideOffset", [](json& d) { d["cg"]["offset_m"] = {0.0, "x", 0.0}; },
                   "/cg/offset_m/1", "expected a number, found the string \"x\""},
        SchemaCase{"NullInsideEnvelopeCorner",
                   [](json& d) { d["cg"]["envelope"]["min_m"] = {0.0, 0.0, nullptr}; },
                   "/cg/envelope/min_m/2", "expected a number, found null"},
        SchemaCase{"InertiaWithTwoRows",
                   [](json& d) { d["mass"]["inertia_cg_kg_m2"] = {{1, 0, 0}, {0, 1, 0}}; },
                   "/mass/inertia_cg_kg_m2", "3"},
        SchemaCase{"InertiaShortRow",
                   [](json& d) {
                     d["mass"]["inertia_cg_kg_m2"] = {{1, 0, 0}, {0, 1}, {0, 0, 1}};
                   },
                   "/mass/inertia_cg_kg_m2/1", "3"},
        SchemaCase{"StringInsideInertia",
                   [](json& d) {
                     d["mass"]["inertia_cg_kg_m2"] = {{1, 0, 0}, {0, 1, 0}, {0, "a", 1}};
                   },
                   "/mass/inertia_cg_kg_m2/2/1", "expected a number, found the string \"a\""},
        // Semantic checks after the schema.
        SchemaCase{"EnvelopeMinAboveMaxInZ",
                   [](json& d) { d["cg"]["envelope"]["max_m"] = {0.3, 0.4, -0.5}; },
                   "/cg/envelope/max_m/2", "lower corner"},
        SchemaCase{"EnvelopeMinAboveMaxInX",
                   [](json& d) { d["cg"]["envelope"]["max_m"] = {-0.5, 0.4, 0.3}; },
                   "/cg/envelope/max_m/0", "lower corner"},
        SchemaCase{"InertiaNotSymmetric",
                   [](json& d) {
                     d["mass"]["inertia_cg_kg_m2"] = {{5e6, 1e5, 0}, {0, 8e6, 0}, {0, 0, 1.2e7}};
                   },
                   "/mass/inertia_cg_kg_m2", "symmetric"},
        // Symmetric with eigenvalues 3, −1, 1: indefinite.
        SchemaCase{"InertiaIndefinite",
                   [](json& d) { d["mass"]["inertia_cg_kg_m2"] = {{1, 2, 0}, {2, 1, 0}, {0, 0, 1}}; },
                   "/mass/inertia_cg_kg_m2", "positive definite"},
        // A zero principal moment (eigenvalue exactly 0) is not positive definite.
        SchemaCase{"InertiaSemidefinite",
                   [](json& d) { d["mass"]["inertia_cg_kg_m2"] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 0}}; },
                   "/mass/inertia_cg_kg_m2", "positive definite"},
        SchemaCase{"InertiaNegativeDefinite",
                   [](json& d) {
                     d["mass"]["inertia_cg_kg_m2"] = {{-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
                   },
                   "/mass/inertia_cg_kg_m2", "positive definite"},
        // A campaign on a continuous-mode scenario cannot draw input delay or sensor noise
        // (sampled-mode features): refused at the dispersion, not in every run. The shipped
        // campaign disperses both (delay uniform up to 20 ms, noise constant > 0).
        SchemaCase{"DelayDispersionOnAContinuousScenario",
                   [](json& d) {
                     d["scenarios"]["cg_shift_wings_level"]["controller_mode"] = "continuous";
                     d["campaign"]["dispersions"].erase("rate_noise_sd_deg_s");
                     d["campaign"]["dispersions"].erase("angle_noise_sd_deg");
                   },
                   "/campaign/dispersions/input_delay_s", "continuous mode"},
        SchemaCase{"NoiseDispersionOnAContinuousScenario",
                   [](json& d) {
                     d["scenarios"]["cg_shift_wings_level"]["controller_mode"] = "continuous";
                     d["campaign"]["dispersions"]["input_delay_s"] = {{"constant", 0.0},
                                                                       {"source", "none"}};
                   },
                   "/campaign/dispersions/rate_noise_sd_deg_s", "continuous mode"}),
    [](const auto& info) { return info.param.name; });

// Unknown keys: the message lists exactly the keys the schema accepts at that place.
void expect_lists_accepted_keys(const InputError& e, const json& schema_object) {
  EXPECT_NE(e.message().find("unknown key"), std::string::npos) << e.what();
  std::string accepted;
  for (const auto& [key, value] : schema_object.at("properties").items()) {  // sorted by nlohmann
    accepted += (accepted.empty() ? "" : ", ") + key;
  }
  EXPECT_NE(e.message().find("(accepted keys here: " + accepted + ")"), std::string::npos)
      << "expected the accepted keys \"" << accepted << "\" in: " << e.what();
}

TEST_F(DesignFile, UnknownTopLevelKeyIsNamedWithTheAcceptedKeys) {
  json doc = cruise_doc();
  doc["colour"] = "blue";
  const InputError e = read_error(doc);
  EXPECT_EQ(e.file(), path_);
  EXPECT_EQ(e.pointer(), "/colour");
  expect_lists_accepted_keys(e, schema_doc());
}

TEST_F(DesignFile, MisspeltNestedKeyIsNamedWithTheAcceptedKeys) {
  json doc = cruise_doc();
  doc["mass"]["mass_kgs"] = 120000.0;
  const InputError e = read_error(doc);
  EXPECT_EQ(e.pointer(), "/mass/mass_kgs");
  expect_lists_accepted_keys(e, schema_doc().at("/properties/mass"_json_pointer));
}

TEST_F(DesignFile, UnknownKeyTwoLevelsDownIsNamedWithTheAcceptedKeys) {
  json doc = cruise_doc();
  doc["cg"]["envelope"]["mid_m"] = {0.0, 0.0, 0.0};
  const InputError e = read_error(doc);
  EXPECT_EQ(e.pointer(), "/cg/envelope/mid_m");
  expect_lists_accepted_keys(e, schema_doc().at("/properties/cg/properties/envelope"_json_pointer));
}

TEST_F(DesignFile, UnknownKeyWithSlashIsEscapedInThePointer) {
  json doc = cruise_doc();
  doc["m/s"] = 1;
  EXPECT_EQ(read_error(doc).pointer(), "/m~1s");
}

TEST_F(DesignFile, RangeViolationQuotesTheSchemaDescriptionOfTheKey) {
  json doc = cruise_doc();
  doc["flight_condition"]["altitude_m"] = 12000;
  const std::string description =
      schema_doc()
          .at("/properties/flight_condition/properties/altitude_m/description"_json_pointer)
          .get<std::string>();
  EXPECT_NE(read_error(doc).message().find(description), std::string::npos);
}

TEST_F(DesignFile, RangeViolationMessageNamesTheOffendingValue) {
  json doc = cruise_doc();
  doc["flight_condition"]["altitude_m"] = 12345;
  EXPECT_NE(read_error(doc).message().find("12345"), std::string::npos);
}

TEST_F(DesignFile, DuplicateKeyIsInputErrorAtItsPointer) {
  const std::string text = slurp(kCruisePath);
  const std::string needle = "\"mass_kg\": 120000.0";
  const auto at = text.find(needle);
  ASSERT_NE(at, std::string::npos);
  const std::string path = write("dup.json", text.substr(0, at) + needle + ", \"mass_kg\": 1.0" +
                                                 text.substr(at + needle.size()));
  const InputError e = catch_input_error([&] { (void)read_design(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.pointer(), "/mass/mass_kg");
  EXPECT_NE(e.message().find("duplicate key"), std::string::npos) << e.what();
}

TEST_F(DesignFile, MissingFileIsInputErrorNamingTheFile) {
  const std::string path = (dir_ / "no_such_design.json").string();
  const InputError e = catch_input_error([&] { (void)read_design(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.pointer(), "");
  EXPECT_NE(e.message().find("cannot open"), std::string::npos) << e.what();
}

// ---- parse_override ---------------------------------------------------------------------------

TEST(ParseOverride, NumberValueIsANumber) {
  const Override o = parse_override("/a/b=3");
  EXPECT_EQ(o.pointer, "/a/b");
  ASSERT_TRUE(o.value.is_number());
  EXPECT_EQ(o.value.get<double>(), 3.0);
}

TEST(ParseOverride, NonJsonValueIsAString) {
  const Override o = parse_override("/a=abc");
  EXPECT_EQ(o.pointer, "/a");
  EXPECT_EQ(o.value, json("abc"));
}

TEST(ParseOverride, ArrayValueIsAnArray) {
  EXPECT_EQ(parse_override("/a=[1,2]").value, json::array({1, 2}));
}

TEST(ParseOverride, ObjectValueIsAnObject) {
  EXPECT_EQ(parse_override("/a={\"k\":1}").value, json({{"k", 1}}));
}

TEST(ParseOverride, QuotedJsonStringIsTheStringWithoutQuotes) {
  EXPECT_EQ(parse_override("/a=\"public\"").value, json("public"));
}

TEST(ParseOverride, TrueIsABoolean) { EXPECT_EQ(parse_override("/a=true").value, json(true)); }

TEST(ParseOverride, SplitsAtTheFirstEqualsSign) {
  const Override o = parse_override("/a=b=c");
  EXPECT_EQ(o.pointer, "/a");
  EXPECT_EQ(o.value, json("b=c"));
}

TEST(ParseOverride, EmptyValueIsTheEmptyString) {
  EXPECT_EQ(parse_override("/a=").value, json(""));
}

TEST(ParseOverride, MissingEqualsIsInputErrorOfSet) {
  const InputError e = catch_input_error([] { (void)parse_override("/airframe/model"); });
  EXPECT_EQ(e.file(), "--set");
  EXPECT_EQ(e.pointer(), "");
  EXPECT_NE(e.message().find("'/airframe/model'"), std::string::npos) << e.what();
}

TEST(ParseOverride, EmptyPointerIsInputErrorOfSet) {
  EXPECT_EQ(catch_input_error([] { (void)parse_override("=3"); }).file(), "--set");
}

TEST(ParseOverride, PointerWithoutLeadingSlashIsInputErrorOfSet) {
  const InputError e = catch_input_error([] { (void)parse_override("airframe/model=rcam"); });
  EXPECT_EQ(e.file(), "--set");
  EXPECT_NE(e.message().find("'/'"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("'airframe/model'"), std::string::npos) << e.what();
}

TEST(ParseOverride, MalformedEscapeInPointerIsInputErrorOfSet) {
  EXPECT_EQ(catch_input_error([] { (void)parse_override("/a~2=1"); }).file(), "--set");
}

// ---- read_design with overrides ----------------------------------------------------------------

TEST_F(DesignFile, OverrideReplacesTheValueBeforeTyping) {
  const Design d = read_design(kCruisePath, {parse_override("/mass/mass_kg=150000")});
  EXPECT_EQ(d.mass_kg, 150000.0);
  EXPECT_EQ(json::parse(d.resolved_json).at("/mass/mass_kg"_json_pointer), json(150000));
}

TEST_F(DesignFile, OverrideOfAStringEnumTakesEffect) {
  const Design d = read_design(kCruisePath, {parse_override("/airframe/moment_transfer=public")});
  EXPECT_EQ(d.rcam.transfer, airframe::MomentTransfer::public_form);
}

TEST_F(DesignFile, OverrideOfAVectorElementChangesOnlyThatElement) {
  const Design d = read_design(kCruisePath, {parse_override("/cg/offset_m/1=0.3")});
  EXPECT_EQ(d.cg.offset_m, Vec3(0.0, 0.3, 0.0));
}

TEST_F(DesignFile, OverrideCanAddAnOptionalKey) {
  const Design d = read_design(
      kCruisePath, {parse_override("/mass/inertia_cg_kg_m2=[[5e6,0,0],[0,8e6,0],[0,0,1.2e7]]")});
  ASSERT_TRUE(d.inertia_cg_kg_m2.has_value());
  EXPECT_EQ(d.inertia_cg_kg_m2->diagonal(), Vec3(5e6, 8e6, 1.2e7));
}

TEST_F(DesignFile, LaterOverrideOfTheSameKeyWins) {
  const Design d = read_design(kCruisePath, {parse_override("/flight_condition/airspeed_m_s=90"),
                                             parse_override("/flight_condition/airspeed_m_s=85")});
  EXPECT_EQ(d.flight.airspeed_m_s, 85.0);
}

// The value is the override's: the message names it ("--set POINTER: …"), not the design file.
TEST_F(DesignFile, OverrideMakingTheDesignInvalidIsReportedAsTheOverride) {
  const InputError e = catch_input_error(
      [] { (void)read_design(kCruisePath, {parse_override("/mass/mass_kg=-1")}); });
  EXPECT_EQ(e.file(), "--set");
  EXPECT_EQ(e.pointer(), "/mass/mass_kg");
  EXPECT_EQ(std::string(e.what()).rfind("--set /mass/mass_kg: expected a number > 0, found -1", 0),
            0u)
      << e.what();
}

TEST_F(DesignFile, OverrideOfAnUnknownKeyIsReportedAsUnknown) {
  const InputError e = catch_input_error(
      [] { (void)read_design(kCruisePath, {parse_override("/nonexistent=1")}); });
  EXPECT_EQ(e.file(), "--set");
  EXPECT_EQ(e.pointer(), "/nonexistent");
  EXPECT_NE(e.message().find("unknown key"), std::string::npos) << e.what();
}

TEST_F(DesignFile, OverrideBelowANumberIsReportedAsTheOverride) {
  const InputError e = catch_input_error(
      [] { (void)read_design(kCruisePath, {parse_override("/mass/mass_kg/x=1")}); });
  EXPECT_EQ(e.file(), "--set");
  EXPECT_EQ(e.pointer(), "/mass/mass_kg/x");
  EXPECT_EQ(std::string(e.what()), "--set /mass/mass_kg/x: " + e.message());
  EXPECT_NE(e.message().find("the parent is a number"), std::string::npos) << e.what();
}

TEST_F(DesignFile, OverrideDoesNotChangeTheFileOnDisk) {
  const std::string before = slurp(kCruisePath);
  (void)read_design(kCruisePath, {parse_override("/mass/mass_kg=150000")});
  EXPECT_EQ(slurp(kCruisePath), before);
}

// ---- Airframe, mass properties, trim request ----------------------------------------------------

TEST_F(DesignFile, MakeAirframeIsRcamWithTheDesignsOptions) {
  const Design d = read_design(kCruisePath, {parse_override("/airframe/moment_transfer=public"),
                                             parse_override("/airframe/lift_a0=15.2"),
                                             parse_override("/airframe/thrust_per_throttle_N_per_rad=1e6")});
  const auto model = make_airframe(d);
  ASSERT_NE(model, nullptr);
  EXPECT_EQ(model->name(), "rcam");
  EXPECT_EQ(model->engines(), 2);
  const auto* rcam = dynamic_cast<const airframe::RcamModel*>(model.get());
  ASSERT_NE(rcam, nullptr);
  EXPECT_EQ(rcam->options().transfer, airframe::MomentTransfer::public_form);
  EXPECT_EQ(rcam->options().a0, 15.2);
  EXPECT_EQ(rcam->options().thrust_per_throttle_N, 1e6);
}

TEST_F(DesignFile, DefaultInertiaIsNominalInertiaPerUnitMassTimesDesignMass) {
  const Design d = read_design(kCruisePath, {parse_override("/mass/mass_kg=150000")});
  const auto model = make_airframe(d);
  const airframe::MassProperties m = mass_properties(d, *model);
  EXPECT_EQ(m.mass_kg, 150000.0);
  // J = m × (J_nominal / m_nominal); J_nominal / m_nominal is the tensor of docs/airframes.md §1.3.
  const airframe::MassProperties nominal = model->nominal_mass_properties();
  const Mat3 from_model = 150000.0 * (nominal.J_cg / nominal.mass_kg);
  const Mat3 from_table = 150000.0 * rcam_inertia_per_mass_m2();
  const double scale = from_table.cwiseAbs().maxCoeff();
  EXPECT_LE((m.J_cg - from_model).cwiseAbs().maxCoeff(), kRoundTol * scale) << m.J_cg;
  EXPECT_LE((m.J_cg - from_table).cwiseAbs().maxCoeff(), kRoundTol * scale) << m.J_cg;
}

TEST_F(DesignFile, DefaultInertiaAtNominalMassIsTheTabulatedTensor) {
  const Design d = read_design(kCruisePath);
  const airframe::MassProperties m = mass_properties(d, *make_airframe(d));
  // docs/airframes.md §1.3, m = 120 000 kg: Ixx 4.8084e6, Iyy 7.68e6, Izz 1.19904e7, Ixz 2.51076e5
  // (entering the tensor as −Ixz), all exact products of the table's decimals.
  EXPECT_NEAR(m.J_cg(0, 0), 4.8084e6, kRoundTol * 1.2e7);
  EXPECT_NEAR(m.J_cg(1, 1), 7.68e6, kRoundTol * 1.2e7);
  EXPECT_NEAR(m.J_cg(2, 2), 1.19904e7, kRoundTol * 1.2e7);
  EXPECT_NEAR(m.J_cg(0, 2), -2.51076e5, kRoundTol * 1.2e7);
  EXPECT_NEAR(m.J_cg(2, 0), -2.51076e5, kRoundTol * 1.2e7);
  EXPECT_EQ(m.J_cg(0, 1), 0.0);
  EXPECT_EQ(m.J_cg(1, 2), 0.0);
}

TEST_F(DesignFile, GivenInertiaIsUsedAsIsWhateverTheMass) {
  const Design d = read_design(
      kCruisePath, {parse_override("/mass/mass_kg=150000"),
                    parse_override("/mass/inertia_cg_kg_m2=[[5e6,0,-2e5],[0,8e6,0],[-2e5,0,1.2e7]]")});
  Mat3 expected;
  expected << 5e6, 0, -2e5, 0, 8e6, 0, -2e5, 0, 1.2e7;
  EXPECT_EQ(mass_properties(d, *make_airframe(d)).J_cg, expected);
}

TEST_F(DesignFile, MassPropertiesCarryTheDesignsCgOffset) {
  const Design d = read_design(kCruisePath, {parse_override("/cg/offset_m=[0.2,-0.3,0.25]")});
  EXPECT_EQ(mass_properties(d, *make_airframe(d)).cg_offset_m, Vec3(0.2, -0.3, 0.25));
}

TEST_F(DesignFile, TrimRequestReflectsTheFlightConditionAndMass) {
  const Design d = read_design(
      kCruisePath, {parse_override("/flight_condition/airspeed_m_s=85"),
                    parse_override("/flight_condition/altitude_m=0"),
                    parse_override("/flight_condition/flight_path_deg=-3"),
                    parse_override("/flight_condition/trim_closing=zero_sideslip"),
                    parse_override("/mass/mass_kg=133800"), parse_override("/cg/offset_m=[0.2,0.3,0.25]")});
  const auto model = make_airframe(d);
  const airframe::TrimRequest rq = trim_request(d, *model);
  EXPECT_EQ(rq.airspeed_m_s, 85.0);
  EXPECT_EQ(rq.altitude_m, 0.0);
  EXPECT_DOUBLE_EQ(rq.flight_path_rad, -3.0 * std::numbers::pi / 180.0);
  EXPECT_EQ(rq.closing, airframe::TrimClosing::zero_sideslip);
  EXPECT_EQ(rq.mass.mass_kg, 133800.0);
  EXPECT_EQ(rq.mass.cg_offset_m, Vec3(0.2, 0.3, 0.25));
  EXPECT_EQ(rq.mass.J_cg, mass_properties(d, *model).J_cg);
}

TEST_F(DesignFile, ActuatorSetPaperHasThePapersAileronLimit) {
  const Design d = read_design(kCruisePath);
  const airframe::ActuatorSet a = actuator_set(d, 2);
  EXPECT_EQ(a.name, "paper");
  ASSERT_EQ(a.channels.size(), 5u);  // three surfaces, two throttles
  // docs/method.md §7: aileron ±21.5°.
  EXPECT_NEAR(a.channels[0].max, 21.5 * std::numbers::pi / 180.0, kRoundTol);
}

TEST_F(DesignFile, ActuatorSetRcamHasRcamsTailplaneLimit) {
  // The shipped file lists the paper set's values per channel; without them the rcam set is pure.
  const Design d = read_design(
      kCruisePath, {parse_override("/actuators/set=rcam"), parse_override("/actuators/channels={}")});
  const airframe::ActuatorSet a = actuator_set(d, 2);
  EXPECT_EQ(a.name, "rcam");
  ASSERT_EQ(a.channels.size(), 5u);
  // docs/airframes.md §1.9: tailplane −25° … +10°.
  EXPECT_NEAR(a.channels[1].min, -25.0 * std::numbers::pi / 180.0, kRoundTol);
  EXPECT_NEAR(a.channels[1].max, 10.0 * std::numbers::pi / 180.0, kRoundTol);
}

TEST_F(DesignFile, ActuatorChannelsReplaceTheSetsValuesInDegrees) {
  // /actuators/channels/rudder/min = -12 (deg) replaces the paper set's −30°.
  const Design d = read_design(kCruisePath, {parse_override("/actuators/channels/rudder/min=-12")});
  const airframe::ActuatorSet a = actuator_set(d, 2);
  EXPECT_NEAR(a.channels[2].min, -12.0 * std::numbers::pi / 180.0, kRoundTol);
  EXPECT_NEAR(a.channels[2].max, 30.0 * std::numbers::pi / 180.0, kRoundTol);
  EXPECT_FALSE(a.channels[3].confirmed);  // the shipped throttle rate is marked unverified
}

TEST_F(DesignFile, InconsistentActuatorLimitsNameTheChannel) {
  const InputError e = catch_input_error([&] {
    (void)read_design(kCruisePath, {parse_override("/actuators/channels/rudder/min=40")});
  });
  EXPECT_EQ(e.pointer(), "/actuators/channels/rudder");
}

// ---- The schema and its generated documentation ------------------------------------------------

TEST(DesignSchema, CompiledTextIsTheCommittedSchemaFile) {
  EXPECT_EQ(design_schema_text(), slurp(kSource / "designs" / "schema" / "design.schema.json"));
}

// docs/design-file.md is generated by `l1andi schema --markdown`: regenerate it when this fails.
TEST(DesignSchema, MarkdownEqualsTheCommittedReferenceByteForByte) {
  const std::string committed = slurp(kSource / "docs" / "design-file.md");
  ASSERT_FALSE(committed.empty());
  EXPECT_EQ(design_schema_markdown(), committed);
}

// Every member of every "properties" map (at any depth, definitions included) has a non-empty
// description: the generated reference and the error messages rely on it.
void collect_undescribed(const json& node, const std::string& path, std::vector<std::string>& out,
                         int& count) {
  if (node.is_object()) {
    if (node.contains("properties") && node.at("properties").is_object()) {
      for (const auto& [key, child] : node.at("properties").items()) {
        ++count;
        const std::string p = path + "/properties/" + key;
        if (!child.contains("description") || !child.at("description").is_string() ||
            child.at("description").get<std::string>().empty()) {
          out.push_back(p);
        }
      }
    }
    for (const auto& [key, child] : node.items()) collect_undescribed(child, path + "/" + key, out, count);
  } else if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      collect_undescribed(node[i], path + "/" + std::to_string(i), out, count);
    }
  }
}

TEST(DesignSchema, EveryPropertyHasADescription) {
  std::vector<std::string> undescribed;
  int count = 0;
  collect_undescribed(schema_doc(), "", undescribed, count);
  // The schema has over 300 properties (the rows of docs/design-file.md): ≥ 23 shows the walk ran.
  EXPECT_GE(count, 23);
  EXPECT_TRUE(undescribed.empty()) << ::testing::PrintToString(undescribed);
}

TEST(DesignSchema, EveryDefinitionHasADescription) {
  // The document must outlive the loop: a range-for over `schema_doc().at(…).items()` iterates
  // a destroyed temporary (C++20; heap-use-after-free found by AddressSanitizer).
  const json schema = schema_doc();
  for (const auto& [name, def] : schema.at("definitions").items()) {
    EXPECT_FALSE(def.value("description", std::string()).empty()) << name;
  }
}

// The reference has one table row per property path, found by walking the schema here.
void collect_paths(const json& schema, const json& node, const std::string& prefix,
                   std::vector<std::string>& out) {
  const json* n = &node;
  while (n->contains("$ref")) {
    n = &schema.at(json::json_pointer(n->at("$ref").get<std::string>().substr(1)));
  }
  // Maps and arrays of objects are documented through a placeholder token.
  if (n->contains("additionalProperties") && n->at("additionalProperties").is_object()) {
    collect_paths(schema, n->at("additionalProperties"), prefix + "/NAME", out);
  }
  if (n->contains("items") && n->at("items").is_object()) {
    collect_paths(schema, n->at("items"), prefix + "/N", out);
  }
  if (!n->contains("properties")) return;
  for (const auto& [key, child] : n->at("properties").items()) {
    out.push_back(prefix + "/" + key);
    collect_paths(schema, child, prefix + "/" + key, out);
  }
}

TEST(DesignSchema, MarkdownHasOneRowPerProperty) {
  const json schema = schema_doc();
  std::vector<std::string> paths;
  collect_paths(schema, schema, "", paths);
  const std::string md = design_schema_markdown();
  for (const std::string& p : paths) {
    EXPECT_NE(md.find("\n| `" + p + "` |"), std::string::npos) << p;
  }
  std::size_t rows = 0;
  for (std::size_t at = md.find("\n| `"); at != std::string::npos; at = md.find("\n| `", at + 1)) ++rows;
  EXPECT_EQ(rows, paths.size());
}

}  // namespace
}  // namespace l1andi::design

namespace l1andi::design {
namespace {

// The shipped controller section: the paper's gains and the documented Table 1 choice.
TEST(DesignController, ShippedDesignHasThePaperGains) {
  const l1andi::design::Design d = read_design(kCruisePath);
  const l1andi::control::RateControllerParams& p = d.rate_controller;
  EXPECT_EQ(p.K_D, 20.0);
  EXPECT_EQ(p.Gamma, 400.0);
  EXPECT_EQ(p.Q.diagonal(), Eigen::Vector3d(2.0, 5.0, 10.0));
  EXPECT_EQ(p.omega_rad_s, Eigen::Vector3d(5.0, 5.0, 3.0));
  EXPECT_EQ(p.lambda_box.lower(0), 0.2);
  EXPECT_EQ(p.theta_box.upper(2), 2.0);
  EXPECT_EQ(p.sigma_box.lower(1), -5.0);
  EXPECT_EQ(d.controller_sample_time_s, 0.001);
  EXPECT_NEAR(d.outer_loop.rate_limit_rad_s(0), 30.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_FALSE(d.controller_rationale.empty());
}

// Semantic checks of the controller section name the design key.
TEST(DesignController, InvalidControllerValuesNameTheirKey) {
  const auto pointer_of = [](const std::string& set) {
    return l1andi::testing::catch_input_error(
               [&] { (void)read_design(kCruisePath, {parse_override(set)}); })
        .pointer();
  };
  EXPECT_EQ(pointer_of("/controller/rate/lambda_box=[0,1.2]"), "/controller/rate/lambda_box");
  EXPECT_EQ(pointer_of("/controller/rate/lambda_box=[1.1,1.2]"), "/controller/rate/lambda_box");
  EXPECT_EQ(pointer_of("/controller/rate/K_D=-1"), "/controller/rate/K_D");
  EXPECT_EQ(pointer_of("/controller/outer/zeta=[0.8,0,0.8]"), "/controller/outer/zeta");
}

}  // namespace
// ---- Scenarios (/scenarios, schema #/definitions/scenario) -------------------------------------

constexpr double kDegRad = 3.14159265358979323846 / 180.0;

TEST_F(DesignFile, ReadsTheShippedScenariosInSiUnits) {
  const Design d = read_design(kCruisePath);
  const ScenarioSpec& a = find_scenario(d, "cg_shift_wings_level");
  EXPECT_EQ(a.config.loop, sim::LoopKind::rate);
  EXPECT_EQ(a.config.duration_s, 20.0);
  EXPECT_EQ(a.config.shift_time_s, 12.0);
  EXPECT_EQ(a.config.shift_ramp_s, 0.0);
  EXPECT_EQ(a.config.cg_after_m, Vec3(0.2, 0.3, 0.25));  // /cg/shift_m, the default target
  EXPECT_EQ(a.config.controller_dt_s, 1e-3);
  EXPECT_EQ(a.config.plant_dt_s, 1e-3);
  EXPECT_EQ(a.controllers.size(), 5u);
  EXPECT_TRUE(a.config.reference_system);
  EXPECT_EQ(a.metrics_event_s, 12.0);  // the shift time
  EXPECT_TRUE(a.config.commands.empty());

  const ScenarioSpec& b = find_scenario(d, "rate_commands");
  ASSERT_EQ(b.config.commands.size(), 4u);
  const sim::CommandSegment& p = b.config.commands[0];
  EXPECT_EQ(p.shape, sim::CommandSegment::Shape::doublet);
  EXPECT_EQ(p.channel, 0);
  EXPECT_DOUBLE_EQ(p.amplitude, 3.0 * kDegRad);  // deg/s in the file, rad/s here
  EXPECT_EQ(b.config.throttle, sim::ThrottleMode::airspeed_pi);
  EXPECT_EQ(b.config.throttle_pi.kp_rad_per_m_s, 0.02);
  EXPECT_EQ(b.config.throttle_pi.ki_rad_per_m, 0.004);

  const ScenarioSpec& dd = find_scenario(d, "attitude_commands");
  EXPECT_EQ(dd.config.loop, sim::LoopKind::attitude);
  EXPECT_EQ(dd.config.commands.at(1).channel, 2);  // phi
  EXPECT_DOUBLE_EQ(dd.config.commands.at(1).amplitude, 5.0 * kDegRad);
  EXPECT_EQ(dd.config.shift_time_s, 6.0);
}

TEST_F(DesignFile, ScenarioShiftWithoutATargetNamesTheKey) {
  json doc = cruise_doc();
  doc["cg"].erase("shift_m");
  const InputError e = read_error(doc);
  EXPECT_EQ(e.pointer().rfind("/scenarios/", 0), 0u) << e.what();
  EXPECT_NE(e.pointer().find("/cg_shift/to_m"), std::string::npos) << e.what();
}

TEST_F(DesignFile, ScenarioChannelOfTheOtherLoopIsAnError) {
  json doc = cruise_doc();
  doc["scenarios"]["attitude_commands"]["commands"][0]["channel"] = "q";
  const InputError e = read_error(doc);
  EXPECT_EQ(e.pointer(), "/scenarios/attitude_commands/commands/0/channel");
  EXPECT_NE(e.message().find("alpha, beta or phi"), std::string::npos) << e.what();
}

TEST_F(DesignFile, ScenarioPlantStepMustDivideTheSampleTime) {
  json doc = cruise_doc();
  doc["scenarios"]["rate_commands"]["plant_step_s"] = 0.0003;
  const InputError e = read_error(doc);
  EXPECT_EQ(e.pointer(), "/scenarios/rate_commands/plant_step_s");
}

TEST_F(DesignFile, ScenarioSchemaViolationsNameTheMember) {
  json doc = cruise_doc();
  doc["scenarios"]["rate_commands"]["loop"] = "pitch";
  EXPECT_EQ(read_error(doc).pointer(), "/scenarios/rate_commands/loop");
  doc = cruise_doc();
  doc["scenarios"]["Bad-Name"] = doc["scenarios"]["rate_commands"];
  EXPECT_EQ(read_error(doc).pointer(), "/scenarios/Bad-Name");
}

TEST_F(DesignFile, UnknownScenarioListsTheKnownOnes) {
  const Design d = read_design(kCruisePath);
  const InputError e = catch_input_error([&] { (void)find_scenario(d, "loop_the_loop"); });
  EXPECT_EQ(e.pointer(), "/scenarios");
  EXPECT_NE(e.message().find("cg_shift_wings_level"), std::string::npos) << e.what();
}

}  // namespace l1andi::design
