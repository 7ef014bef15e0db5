#include <gtest/gtest.h>

#include <cstdlib>
#include <regex>

#include "geometry/assembly_geometry.h"
#include "reports/colours.h"
#include "reports/plots.h"
#include "reports/render.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

// Fraction of pixels that are not the background white.
double ink(const reports::Image& image) {
  std::size_t coloured = 0;
  for (std::size_t p = 0; p + 2 < image.rgb.size(); p += 3) coloured += !(image.rgb[p] == 255 && image.rgb[p + 1] == 255 && image.rgb[p + 2] == 255);
  return static_cast<double>(coloured) / (image.width * image.height);
}

// The CI gate on a known verdict: the shipped model with δ below every log q calls every design
// feasible (exit 0 with --fail-on-infeasible), with δ above every log q none (exit 3); without the
// flag the exit is 0 either way.
TEST(ReportCommand, ExitCodesForCi) {
  test::TemporaryFolder folder;
  auto model_with_delta = [&](const std::string& name, double delta) {
    const auto copy = folder.path() / name;
    std::filesystem::copy(test::shipped_model(), copy, std::filesystem::copy_options::recursive);
    auto doc = nlohmann::json::parse(test::read_text(copy / "model.json"));
    doc["delta"] = delta;
    test::write_text(copy / "model.json", doc.dump());
    return copy.string();
  };
  const std::string accepting = model_with_delta("accepting", -1e9), rejecting = model_with_delta("rejecting", 1e9);
  auto report = [&](const std::string& model, const std::string& out, bool gate) {
    std::vector<std::string> args{"report", test::sample_design("l_joint"), test::sample_design("frame"), "--model", model, "--out",
                                  (folder.path() / out).string(), "--no-counterfactuals", "--quiet"};
    if (gate) args.push_back("--fail-on-infeasible");
    return test::run_cli(args);
  };
  EXPECT_EQ(report(accepting, "a", true).exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(test::read_text(folder.path() / "a" / "summary.json"))["predicted_feasible"], 2);
  const auto gated = report(rejecting, "b", true);
  EXPECT_EQ(gated.exit_code, 3) << gated.err;
  EXPECT_EQ(nlohmann::json::parse(test::read_text(folder.path() / "b" / "summary.json"))["predicted_infeasible"], 2);
  EXPECT_EQ(report(rejecting, "c", false).exit_code, 0);
  test::expect_one_line_error(test::run_cli({"report", "--model", accepting, "--out", (folder.path() / "d").string()}), "report");
  EXPECT_FALSE(std::filesystem::exists(folder.path() / "d" / "index.html"));
}

// Labelled designs without a data set: the flow's own ROC and Table 1 row.
TEST(ReportCommand, LabelledDesignsGetTheFlowsRocAndRow) {
  test::TemporaryFolder folder;
  const std::string data = (folder.path() / "data").string();
  ASSERT_EQ(test::run_cli({"generate", "--parts", "5", "--count", "12", "--seed", "9", "--out", data, "--quiet"}).exit_code, 0);
  std::vector<std::string> args{"report"};
  for (const auto& entry : std::filesystem::directory_iterator(data)) {
    if (std::filesystem::exists(entry.path() / "assembly.json")) args.push_back(entry.path().string());
  }
  for (const std::string& a : std::vector<std::string>{"--model", test::shipped_model(), "--out",
                                                       (folder.path() / "r").string(), "--no-counterfactuals", "--quiet"}) {
    args.push_back(a);
  }
  const auto r = test::run_cli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(test::read_text(folder.path() / "r" / "summary.json"));
  ASSERT_EQ(summary["evaluation"].size(), 1u);
  EXPECT_EQ(summary["evaluation"][0]["column"], "nf_gaussian");
  EXPECT_TRUE(std::filesystem::exists(folder.path() / "r" / "roc.png"));
  EXPECT_NE(test::read_text(folder.path() / "r" / "index.html").find("<table>"), std::string::npos);
}

// The report in a real browser: headless Chromium loads index.html from disk; the page's own check
// finds every image loaded, and a screenshot of it is not blank.
TEST(ReportCommand, EveryImageLoadsInChromium) {
  test::TemporaryFolder folder;
  const std::filesystem::path out = folder.path() / "report";
  const auto r = test::run_cli({"report", test::source_path("samples/data/assemblies/l_joint").string(),
                                test::source_path("samples/data/assemblies/frame").string(),
                                test::source_path("samples/data/assemblies/floating_part").string(), "--model",
                                test::shipped_model(), "--out", out.string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string chromium = "chromium --headless=new --no-sandbox --disable-gpu --hide-scrollbars ";
  const std::string url = "file://" + std::filesystem::absolute(out / "index.html").string();
  const std::string dom = (folder.path() / "dom.html").string(), shot = (folder.path() / "shot.png").string();
  ASSERT_EQ(std::system((chromium + "--virtual-time-budget=5000 --dump-dom '" + url + "' > '" + dom + "' 2>/dev/null").c_str()), 0);
  const std::string page = test::read_text(dom);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(page, m, std::regex("data-images=\"(\\d+)\" data-broken=\"(\\d+)\""))) << page.substr(0, 400);
  EXPECT_GE(std::stoi(m[1]), 9);  // 3 summary histograms + 2 per design at least
  EXPECT_EQ(std::stoi(m[2]), 0);
  ASSERT_EQ(std::system((chromium + "--window-size=1280,1600 --screenshot='" + shot + "' '" + url + "' > /dev/null 2>&1").c_str()), 0);
  const reports::Image screenshot = reports::read_png(shot);
  EXPECT_EQ(screenshot.width, 1280);
  EXPECT_GT(ink(screenshot), 0.05);
}

}  // namespace
}  // namespace feasiflow
