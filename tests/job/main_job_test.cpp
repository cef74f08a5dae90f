// The main job on a shortened shipped design (scenarios cut to 4 s, 3 campaign runs, no tuning):
// report.json against docs/report.schema.json, report.html self-contained and consistent with the
// JSON, a failing condition (16) reported as FAIL, and SHA-256 against the FIPS 180-4 vectors.
#include "l1andi/job/main_job.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include "l1andi/design/json_input.hpp"
#include "support/cli.hpp"

namespace l1andi::job {
namespace {

namespace fs = std::filesystem;

using l1andi::testing::slurp;

TEST(Sha256, FipsTestVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

class MainJob : public l1andi::testing::TempDirTest {
 protected:
  nlohmann::json run(const std::vector<design::Override>& extra = {}) {
    MainJobOptions o;
    o.design_path = (fs::path(L1ANDI_SOURCE_DIR) / "designs" / "rcam_cruise.json").string();
    for (const char* s : {"cg_shift_wings_level", "rate_commands", "attitude_commands",
                          "rate_commands_saturating"}) {
      o.overrides.push_back(
          design::parse_override(std::string("/scenarios/") + s + "/duration_s=4"));
      o.overrides.push_back(
          design::parse_override(std::string("/scenarios/") + s + "/cg_shift/time_s=2"));
      o.overrides.push_back(
          design::parse_override(std::string("/scenarios/") + s + "/metrics_event_s=2"));
      o.overrides.push_back(
          design::parse_override(std::string("/scenarios/") + s + "/commands=[]"));
    }
    o.overrides.push_back(design::parse_override(
        "/campaign/dispersions/shift_time_s={\"uniform\":{\"min\":1,\"max\":2}}"));
    for (const design::Override& e : extra) o.overrides.push_back(e);
    o.out_dir = (dir_ / "report").string();
    o.runs = 3;
    o.skip_tune = true;
    o.threads = 2;
    o.command_line = "main_job_test";
    return run_main_job(o);
  }
};

TEST_F(MainJob, ReportValidatesAgainstItsSchemaAndTheHtmlIsSelfContainedAndConsistent) {
  const nlohmann::json r = run();
  const nlohmann::json on_disk = nlohmann::json::parse(slurp(dir_ / "report" / "report.json"));
  EXPECT_EQ(on_disk, r);

  const nlohmann::json schema_doc =
      nlohmann::json::parse(slurp(fs::path(L1ANDI_SOURCE_DIR) / "docs" / "report.schema.json"));
  valijson::Schema schema;
  valijson::SchemaParser parser;
  valijson::adapters::NlohmannJsonAdapter schema_adapter(schema_doc);
  parser.populateSchema(schema_adapter, schema);
  valijson::Validator validator;
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter target(on_disk);
  const bool valid = validator.validate(schema, target, &results);
  std::string why;
  valijson::ValidationResults::Error e;
  while (results.popError(e)) why += e.description + "; ";
  EXPECT_TRUE(valid) << why;

  const std::string html = slurp(dir_ / "report" / "report.html");
  // Nothing external: a CSP forbidding loads, no scripts, stylesheets, images, frames or imports,
  // and no URL other than the SVG namespace.
  EXPECT_NE(html.find("Content-Security-Policy' content=\"default-src 'none';"), std::string::npos);
  for (const char* bad : {"<script", "<link", "<img", "<iframe", "<object", "@import", "url("}) {
    EXPECT_EQ(html.find(bad), std::string::npos) << bad;
  }
  const std::regex url(R"(https?://[^'" <]+)");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), url); it != std::sregex_iterator();
       ++it) {
    EXPECT_EQ(it->str(), "http://www.w3.org/2000/svg");
  }
  // Numbers in the HTML are the JSON's: the verdict line and one row per requirement.
  const nlohmann::json& v = r.at("verdict");
  const std::string line = "Overall verdict: <span class='" + v.at("overall").get<std::string>() +
                           "'>" + v.at("overall").get<std::string>() + "</span> — " +
                           std::to_string(v.at("pass").get<long>()) + " pass, " +
                           std::to_string(v.at("fail").get<long>()) + " fail, " +
                           std::to_string(v.at("inconclusive").get<long>()) + " inconclusive.";
  EXPECT_NE(html.find(line), std::string::npos) << line;
  for (const nlohmann::json& q : r.at("requirements")) {
    const std::string id = q.at("id").get<std::string>(), verdict = q.at("verdict");
    const std::string row = "<tr id='" + id + "'><td>" + id + "</td>";
    const std::size_t at = html.find(row);
    ASSERT_NE(at, std::string::npos) << id;
    EXPECT_NE(html.find("<td class='" + verdict + "'>" + verdict + "</td>", at), std::string::npos)
        << id;
  }
  // Each bound next to the simulated quantity it bounds: (35) against ‖x̂ − x‖∞ for every adaptive
  // run, (42) against the reference system for L1-ANDI in scenario (a); both hold (ratio < 1).
  const nlohmann::json& a = r.at("scenarios").at("cg_shift_wings_level").at("runs");
  bool checked42 = false;
  for (const nlohmann::json& run : a) {
    if (run.at("controller") == "ndi") continue;
    EXPECT_LT(run.at("bound35_ratio").get<double>(), 1.0) << run.at("controller");
    if (run.at("controller") == "l1andi") {
      EXPECT_LT(run.at("bound42_ratio").get<double>(), 1.0);
      checked42 = true;
    }
  }
  EXPECT_TRUE(checked42);
  // One plot per series group of each scenario, plus the bound-(35) plots.
  EXPECT_GE(std::count(html.begin(), html.end(), '\n'), 50);
  std::size_t svgs = 0;
  for (std::size_t at = html.find("<svg"); at != std::string::npos;
       at = html.find("<svg", at + 1)) {
    ++svgs;
  }
  EXPECT_GE(svgs, 4u * 4u);
}

// θ_b so large that ‖H1‖θ_b > 1 − margin: the report says FAIL for REQ-L1-16 (and overall), and
// the job still completes.
TEST_F(MainJob, FailingConditionIsAFailNotACrash) {
  const nlohmann::json r = run({design::parse_override(
      "/tuning/uncertainty={\"method\":\"given\",\"theta_b\":100,\"sigma_b\":0.1,"
      "\"d_theta\":0,\"d_sigma\":0}")});
  EXPECT_EQ(r.at("verdict").at("overall"), "FAIL");
  bool found = false;
  for (const nlohmann::json& q : r.at("requirements")) {
    if (q.at("id") != "REQ-L1-16") continue;
    found = true;
    EXPECT_EQ(q.at("verdict"), "FAIL");
    EXPECT_GT(q.at("evidence").at("condition_value_upper").get<double>(), 0.9);
  }
  EXPECT_TRUE(found);
  EXPECT_TRUE(fs::exists(dir_ / "report" / "report.html"));
}

// The page renders: headless Chromium (installed by scripts/setup) prints report.html to PDF, and
// pdftoppm finds pages whose first one is not blank (some pixel darker than near-white).
TEST_F(MainJob, HeadlessChromiumPrintsTheReportToANonBlankPdf) {
  run();
  const fs::path html = dir_ / "report" / "report.html", pdf = dir_ / "report.pdf";
  ASSERT_EQ(std::system("command -v chromium >/dev/null"), 0)
      << "chromium is missing: run scripts/setup (it installs chromium and poppler-utils)";
  const std::string print =
      "timeout 180 chromium --headless=new --no-sandbox --disable-gpu "
      "--no-pdf-header-footer --user-data-dir=" +
      (dir_ / "chromium").string() + " --print-to-pdf=" + pdf.string() + " file://" +
      html.string() + " >/dev/null 2>&1";
  ASSERT_EQ(std::system(print.c_str()), 0);
  ASSERT_TRUE(fs::exists(pdf));
  const std::string info = "pdfinfo " + pdf.string() + " > " + (dir_ / "info.txt").string();
  ASSERT_EQ(std::system(info.c_str()), 0);
  const std::string text = slurp(dir_ / "info.txt");
  const std::size_t at = text.find("Pages:");
  ASSERT_NE(at, std::string::npos) << text;
  EXPECT_GT(std::stoi(text.substr(at + 6)), 1);  // more than one page: the whole report
  // Page 1 as a binary greyscale PGM (P5): header "P5\n<w> <h>\n255\n", then the pixels.
  const std::string raster =
      "pdftoppm -f 1 -l 1 -r 40 -gray " + pdf.string() + " " + (dir_ / "page").string();
  ASSERT_EQ(std::system(raster.c_str()), 0);
  fs::path pgm;
  for (const auto& e : fs::directory_iterator(dir_)) {
    if (e.path().extension() == ".pgm") pgm = e.path();
  }
  ASSERT_FALSE(pgm.empty());
  std::ifstream in(pgm, std::ios::binary);
  std::string magic;
  int w = 0, h = 0, maxv = 0;
  in >> magic >> w >> h >> maxv;
  in.get();
  ASSERT_EQ(magic, "P5");
  std::string pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), '\0');
  in.read(pixels.data(), static_cast<std::streamsize>(pixels.size()));
  const long dark = std::count_if(pixels.begin(), pixels.end(),
                                  [](char c) { return static_cast<unsigned char>(c) < 128; });
  EXPECT_GT(dark, static_cast<long>(pixels.size()) / 200) << "page 1 looks blank";
}

}  // namespace
}  // namespace l1andi::job
