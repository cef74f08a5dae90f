// Strict JSON input: file errors with line and column, JSON pointers (RFC 6901) of offending
// values, unknown keys, and the typed readers of the l1norm and bounds input files.
#include "l1andi/design/json_input.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "l1andi/core/error.hpp"
#include "l1andi/design/lti_files.hpp"
#include "support/temp_dir.hpp"
#include "support/design.hpp"

namespace l1andi::design {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Each test gets its own folder under the system temporary directory, removed afterwards.
class JsonFiles : public l1andi::testing::TempDirTest {};

using l1andi::testing::catch_input_error;

constexpr const char* kFile = "input.json";  // a label: ObjectReader never opens it

// ---- read_json_file ---------------------------------------------------------------------------

TEST_F(JsonFiles, MissingFileIsInputErrorNamingTheFile) {
  const std::string path = (dir_ / "does_not_exist.json").string();
  const InputError e = catch_input_error([&] { (void)read_json_file(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.pointer(), "");
  EXPECT_NE(e.message().find("cannot open"), std::string::npos) << e.what();
  EXPECT_EQ(std::string(e.what()), path + ": " + e.message());  // "FILE: MESSAGE"
}

TEST_F(JsonFiles, SyntaxErrorReportsLineAndColumnOfOffendingCharacter) {
  // The bad literal `x` is on line 3, column 8 (1-based), counted by hand:
  // line 3 is `  "B": x` — two spaces, "B" (3), ':' (6), space (7), x (8).
  const std::string path = write("bad.json", "{\n  \"A\": [[1, 2]],\n  \"B\": x\n}\n");
  const InputError e = catch_input_error([&] { (void)read_json_file(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_NE(e.message().find("line 3, column 8"), std::string::npos) << e.what();
}

TEST_F(JsonFiles, TrailingCommaReportsItsLineAndColumn) {
  // `{"a": 1,}` on line 2: the parser fails at `}` (column 9), where a key was expected.
  const std::string path = write("comma.json", "\n{\"a\": 1,}\n");
  const InputError e = catch_input_error([&] { (void)read_json_file(path); });
  EXPECT_NE(e.message().find("line 2, column 9"), std::string::npos) << e.what();
}

TEST_F(JsonFiles, EmptyFileIsInvalidJsonAtLineOneColumnOne) {
  const std::string path = write("empty.json", "");
  const InputError e = catch_input_error([&] { (void)read_json_file(path); });
  EXPECT_NE(e.message().find("line 1, column 1"), std::string::npos) << e.what();
}

TEST_F(JsonFiles, ValidFileParsesToItsValues) {
  const std::string path = write("ok.json", R"({"K_D": 20.5, "A": [[-2, 0.25]]})");
  const json j = read_json_file(path);
  EXPECT_EQ(j.at("K_D").get<double>(), 20.5);  // exact binary values
  EXPECT_EQ(j.at("A").at(0).at(1).get<double>(), 0.25);
}

TEST_F(JsonFiles, NumberTooLargeForDoubleIsInputError) {
  // 1e999 overflows a double; it must be reported as bad input naming the file and the line.
  const std::string path = write("big.json", R"({"A": [[1e999]]})");
  try {
    (void)read_json_file(path);
    ADD_FAILURE() << "no error for 1e999";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(e.message().find("line 1"), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
  }
}

// ---- ObjectReader ---------------------------------------------------------------------------

TEST(ObjectReader, NonObjectIsRejectedAtRootPointer) {
  const json doc = json::array({1, 2});
  const InputError e = catch_input_error([&] { ObjectReader r(doc, kFile, ""); });
  EXPECT_EQ(e.file(), kFile);
  EXPECT_EQ(e.pointer(), "/");
  EXPECT_NE(e.message().find("array"), std::string::npos) << e.what();
}

TEST(ObjectReader, MissingKeyNamesItsPointer) {
  const json doc = json::parse(R"({"B": 1})");
  ObjectReader r(doc, kFile, "");
  const InputError e = catch_input_error([&] { (void)r.number("A"); });
  EXPECT_EQ(e.pointer(), "/A");
  EXPECT_NE(e.message().find("missing"), std::string::npos) << e.what();
  EXPECT_EQ(std::string(e.what()), std::string(kFile) + ": /A: " + e.message());
}

TEST(ObjectReader, UnknownKeyIsRejectedListingAcceptedKeys) {
  const json doc = json::parse(R"({"A": [[1]], "gamma": 2, "K_D": 3})");
  ObjectReader r(doc, kFile, "");
  (void)r.matrix("A");
  (void)r.number("K_D");
  (void)r.optional_matrix("D");  // absent but accepted
  const InputError e = catch_input_error([&] { r.finish(); });
  EXPECT_EQ(e.pointer(), "/gamma");
  // The accepted keys are those asked for, sorted: A, D, K_D.
  EXPECT_NE(e.message().find("A, D, K_D"), std::string::npos) << e.what();
}

TEST(ObjectReader, FinishAcceptsWhenEveryKeyWasRead) {
  const json doc = json::parse(R"({"x": 1.5, "description": "text"})");
  ObjectReader r(doc, kFile, "");
  EXPECT_EQ(r.number("x"), 1.5);
  EXPECT_EQ(r.optional_string("description").value(), "text");
  EXPECT_NO_THROW(r.finish());
}

TEST(ObjectReader, NumberOfWrongTypeIsRejectedNamingTheType) {
  const json doc = json::parse(R"({"s": "1.0", "b": true, "a": [1], "n": null, "o": {}})");
  ObjectReader r(doc, kFile, "");
  for (auto [key, type] : {std::pair{"s", "string"}, std::pair{"b", "boolean"},
                           std::pair{"a", "array"}, std::pair{"n", "null"},
                           std::pair{"o", "object"}}) {
    const InputError e = catch_input_error([&, k = key] { (void)r.number(k); });
    EXPECT_EQ(e.pointer(), std::string("/") + key);
    EXPECT_NE(e.message().find(std::string("got ") + type), std::string::npos) << e.what();
  }
}

TEST(ObjectReader, NonFiniteNumberIsRejected) {
  // JSON text cannot hold inf (see NumberTooLargeForDoubleIsInputError), but a document built in
  // memory can; number() and matrix() must still reject it.
  json doc;
  doc["x"] = std::numeric_limits<double>::infinity();
  doc["M"] = json::array({json::array({1.0, std::numeric_limits<double>::quiet_NaN()})});
  ObjectReader r(doc, kFile, "");
  const InputError e1 = catch_input_error([&] { (void)r.number("x"); });
  EXPECT_EQ(e1.pointer(), "/x");
  EXPECT_NE(e1.message().find("finite"), std::string::npos) << e1.what();
  const InputError e2 = catch_input_error([&] { (void)r.matrix("M"); });
  EXPECT_EQ(e2.pointer(), "/M/0/1");
}

TEST(ObjectReader, MatrixEntriesAreReadRowMajor) {
  const json doc = json::parse(R"({"A": [[1, 2, 3], [4, 5, 6.5]]})");
  ObjectReader r(doc, kFile, "");
  const Eigen::MatrixXd A = r.matrix("A");
  ASSERT_EQ(A.rows(), 2);
  ASSERT_EQ(A.cols(), 3);
  Eigen::MatrixXd want(2, 3);
  want << 1, 2, 3, 4, 5, 6.5;
  EXPECT_EQ((A - want).cwiseAbs().maxCoeff(), 0.0);  // exact: small integers and 6.5
}

TEST(ObjectReader, EmptyArrayIsZeroByZeroMatrix) {
  const json doc = json::parse(R"({"A": []})");
  ObjectReader r(doc, kFile, "");
  const Eigen::MatrixXd A = r.matrix("A");
  EXPECT_EQ(A.rows(), 0);
  EXPECT_EQ(A.cols(), 0);
}

TEST(ObjectReader, MatrixOfWrongTypeIsRejectedAtItsKey) {
  const json doc = json::parse(R"({"A": 3, "B": {"x": 1}})");
  ObjectReader r(doc, kFile, "");
  const InputError e1 = catch_input_error([&] { (void)r.matrix("A"); });
  EXPECT_EQ(e1.pointer(), "/A");
  EXPECT_NE(e1.message().find("got number"), std::string::npos) << e1.what();
  const InputError e2 = catch_input_error([&] { (void)r.matrix("B"); });
  EXPECT_EQ(e2.pointer(), "/B");
  EXPECT_NE(e2.message().find("got object"), std::string::npos) << e2.what();
}

TEST(ObjectReader, FlatArrayIsRejectedAtItsFirstRow) {
  const json doc = json::parse(R"({"A": [1, 2]})");
  ObjectReader r(doc, kFile, "");
  const InputError e = catch_input_error([&] { (void)r.matrix("A"); });
  EXPECT_EQ(e.pointer(), "/A/0");
}

TEST(ObjectReader, RowThatIsNotAnArrayIsRejectedAtThatRow) {
  const json doc = json::parse(R"({"A": [[1], [2], 3]})");
  ObjectReader r(doc, kFile, "");
  EXPECT_EQ(catch_input_error([&] { (void)r.matrix("A"); }).pointer(), "/A/2");
}

TEST(ObjectReader, RaggedRowsArePointedAtByTheFirstBadRow) {
  const json doc = json::parse(R"({"A": [[1, 2], [3], [4, 5, 6]]})");
  ObjectReader r(doc, kFile, "");
  const InputError e = catch_input_error([&] { (void)r.matrix("A"); });
  EXPECT_EQ(e.pointer(), "/A/1");
  // The message gives both lengths: 1 entry found, 2 expected.
  EXPECT_NE(e.message().find("row has 1 entries, expected 2"), std::string::npos) << e.what();
}

TEST(ObjectReader, NonNumericEntryIsPointedAtByRowAndColumn) {
  const json doc = json::parse(R"({"A": [[1, "NaN"], [3, 4]]})");
  ObjectReader r(doc, kFile, "");
  const InputError e = catch_input_error([&] { (void)r.matrix("A"); });
  EXPECT_EQ(e.pointer(), "/A/0/1");
  EXPECT_NE(e.message().find("got string"), std::string::npos) << e.what();
}

TEST(ObjectReader, PointerEscapesTildeAndSlash) {
  // RFC 6901: '~' → "~0", '/' → "~1" (and "~1" must not be produced by escaping '~' second).
  const json doc = json::parse(R"({"a/b~c": "x", "~1": 1})");
  ObjectReader r(doc, kFile, "");
  EXPECT_EQ(r.pointer("a/b~c"), "/a~1b~0c");
  EXPECT_EQ(r.pointer("~1"), "/~01");
  const InputError e = catch_input_error([&] { (void)r.number("a/b~c"); });
  EXPECT_EQ(e.pointer(), "/a~1b~0c");
  // The escaped pointer resolves to the same member in nlohmann's own RFC 6901 implementation.
  EXPECT_EQ(doc.at(json::json_pointer(r.pointer("a/b~c"))), "x");
  EXPECT_EQ(doc.at(json::json_pointer(r.pointer("~1"))), 1);
}

TEST(ObjectReader, UnknownKeyWithSpecialCharactersIsEscapedInThePointer) {
  const json doc = json::parse(R"({"x/y": 1})");
  ObjectReader r(doc, kFile, "");
  EXPECT_EQ(catch_input_error([&] { r.finish(); }).pointer(), "/x~1y");
}

TEST(ObjectReader, NestedReaderPrefixesParentPointer) {
  const json doc = json::parse(R"({"filter": {"K": [[1, "x"]]}})");
  ObjectReader r(doc.at("filter"), kFile, "/filter");
  EXPECT_EQ(r.pointer("K"), "/filter/K");
  EXPECT_EQ(catch_input_error([&] { (void)r.matrix("K"); }).pointer(), "/filter/K/0/1");
}

TEST(ObjectReader, OptionalMatrixAbsentIsNullopt) {
  const json doc = json::parse(R"({})");
  ObjectReader r(doc, kFile, "");
  EXPECT_FALSE(r.optional_matrix("D").has_value());
  EXPECT_FALSE(r.has("D"));
}

TEST(ObjectReader, OptionalStringOfWrongTypeIsRejected) {
  const json doc = json::parse(R"({"description": 42})");
  ObjectReader r(doc, kFile, "");
  const InputError e = catch_input_error([&] { (void)r.optional_string("description"); });
  EXPECT_EQ(e.pointer(), "/description");
  EXPECT_NE(e.message().find("got number"), std::string::npos) << e.what();
}

// ---- read_state_space -------------------------------------------------------------------------

TEST(ReadStateSpace, AbsentDIsZeroOfOutputsByInputs) {
  const json doc = json::parse(R"({"A": [[-1, 0], [0, -2]], "B": [[1, 0, 2], [0, 1, 0]],
                                   "C": [[1, 1]], "description": "two modes"})");
  const lti::StateSpace sys = read_state_space(doc, kFile);
  EXPECT_EQ(sys.states(), 2);
  EXPECT_EQ(sys.inputs(), 3);
  EXPECT_EQ(sys.outputs(), 1);
  ASSERT_EQ(sys.D().rows(), 1);
  ASSERT_EQ(sys.D().cols(), 3);
  EXPECT_EQ(sys.D().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(sys.A()(1, 1), -2.0);
  EXPECT_EQ(sys.B()(0, 2), 2.0);
}

TEST(ReadStateSpace, PresentDIsKept) {
  const json doc = json::parse(R"({"A": [[-3]], "B": [[2]], "C": [[0.5]], "D": [[0.125]]})");
  const lti::StateSpace sys = read_state_space(doc, kFile);
  EXPECT_EQ(sys.D()(0, 0), 0.125);
  // H(0) = D − C A⁻¹ B = 0.125 + 0.5·2/3: one division and two roundings.
  EXPECT_NEAR(sys.evaluate(0.0)(0, 0).real(), 0.125 + 1.0 / 3.0, 4e-16);
}

TEST(ReadStateSpace, EmptyMatricesWithDAreAPureGain) {
  // `[]` for A, B, C: no states; B and C take their column/row counts from D.
  const json doc = json::parse(R"({"A": [], "B": [], "C": [], "D": [[2, -1]]})");
  const lti::StateSpace sys = read_state_space(doc, kFile);
  EXPECT_EQ(sys.states(), 0);
  EXPECT_EQ(sys.inputs(), 2);
  EXPECT_EQ(sys.outputs(), 1);
  EXPECT_EQ(sys.D()(0, 1), -1.0);
}

TEST(ReadStateSpace, DimensionErrorPointsAtTheMatrixKey) {
  const json doc = json::parse(R"({"A": [[-1, 0], [0, -2]], "B": [[1]], "C": [[1, 1]]})");
  const InputError e = catch_input_error([&] { (void)read_state_space(doc, kFile); });
  EXPECT_EQ(e.file(), kFile);
  EXPECT_EQ(e.pointer(), "/B");
  EXPECT_NE(e.message().find("1 rows, expected 2"), std::string::npos) << e.what();
}

TEST(ReadStateSpace, UnknownKeyIsRejected) {
  const json doc = json::parse(R"({"A": [[-1]], "B": [[1]], "C": [[1]], "E": [[1]]})");
  const InputError e = catch_input_error([&] { (void)read_state_space(doc, kFile); });
  EXPECT_EQ(e.pointer(), "/E");
  EXPECT_NE(e.message().find("A, B, C, D, description"), std::string::npos) << e.what();
}

// ---- read_l1_design_inputs --------------------------------------------------------------------

TEST(ReadL1DesignInputs, HappyPathReadsEveryField) {
  const json doc = json::parse(R"({
    "description": "scalar example",
    "A_m": [[-2]], "G": [[1.5]], "K_D": 20, "lambda_min": 0.5, "Gamma": 400,
    "Q": [[2]], "theta_b": 0.3, "sigma_b": 0.2, "d_theta": 0.1, "d_sigma": 0.5})");
  const analysis::L1DesignInputs in = read_l1_design_inputs(doc, kFile);
  // Decimal literals parse to the nearest double, the same as the C++ literals below.
  EXPECT_EQ(in.A_m(0, 0), -2.0);
  EXPECT_EQ(in.G(0, 0), 1.5);
  EXPECT_EQ(in.K_D, 20.0);
  EXPECT_EQ(in.lambda_min, 0.5);
  EXPECT_EQ(in.Gamma, 400.0);
  EXPECT_EQ(in.Q(0, 0), 2.0);
  EXPECT_EQ(in.theta_b, 0.3);
  EXPECT_EQ(in.sigma_b, 0.2);
  EXPECT_EQ(in.d_theta, 0.1);
  EXPECT_EQ(in.d_sigma, 0.5);
}

TEST(ReadL1DesignInputs, MissingKeyNamesIt) {
  const json doc = json::parse(R"({
    "A_m": [[-2]], "G": [[1.5]], "K_D": 20, "lambda_min": 0.5,
    "Q": [[2]], "theta_b": 0.3, "sigma_b": 0.2, "d_theta": 0.1, "d_sigma": 0.5})");
  EXPECT_EQ(catch_input_error([&] { (void)read_l1_design_inputs(doc, kFile); }).pointer(),
            "/Gamma");
}

TEST(RethrowAsInputError, SubjectBecomesTopLevelPointer) {
  const InputError e = catch_input_error(
      [] { rethrow_as_input_error(Error("K_D", "K_D must be > 0, got -1"), kFile); });
  EXPECT_EQ(e.file(), kFile);
  EXPECT_EQ(e.pointer(), "/K_D");
  EXPECT_EQ(e.message(), "K_D must be > 0, got -1");
}

TEST(RethrowAsInputError, ErrorWithoutSubjectHasNoPointer) {
  const InputError e =
      catch_input_error([] { rethrow_as_input_error(std::runtime_error("boom"), kFile); });
  EXPECT_EQ(e.pointer(), "");
  EXPECT_EQ(std::string(e.what()), std::string(kFile) + ": boom");
}

}  // namespace
}  // namespace l1andi::design
