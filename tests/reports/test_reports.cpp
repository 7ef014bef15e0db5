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

geometry::AssemblyGeometry sample_geometry(const std::string& name) {
  return geometry::derive_assembly_geometry(geometry::read_assembly(test::source_path("samples/data/assemblies/" + name)), {}, nullptr);
}

// Fraction of pixels that are not the background white.
double ink(const reports::Image& image) {
  std::size_t coloured = 0;
  for (std::size_t p = 0; p + 2 < image.rgb.size(); p += 3) coloured += !(image.rgb[p] == 255 && image.rgb[p + 1] == 255 && image.rgb[p + 2] == 255);
  return static_cast<double>(coloured) / (image.width * image.height);
}

TEST(Render, DeterministicShadedViews) {
  const auto geometry = sample_geometry("l_joint");
  const reports::Image a = reports::render_assembly(geometry), b = reports::render_assembly(geometry);
  EXPECT_EQ(a.width, 480);
  EXPECT_EQ(a.rgb, b.rgb);  // the same pixels for the same scene
  EXPECT_GT(ink(a), 0.2);
  reports::RenderOptions top;
  top.view = reports::RenderOptions::View::top;
  EXPECT_NE(reports::render_assembly(geometry, top).rgb, a.rgb);
  // Colour by value: the parts take the colours given.
  reports::RenderOptions red;
  red.part_colours.assign(geometry.parts.size(), reports::Colour{255, 0, 0});
  red.highlight_contacts = false;
  const reports::Image r = reports::render_assembly(geometry, red);
  std::size_t reddish = 0;
  for (std::size_t p = 0; p + 2 < r.rgb.size(); p += 3) reddish += r.rgb[p] > 60 && r.rgb[p + 1] < 30 && r.rgb[p + 2] < 30;
  EXPECT_GT(reddish, r.rgb.size() / 3 / 50);
}

TEST(Plots, EveryKindDrawsSomething) {
  const reports::Series a{"feasible", {1, 2, 2, 3, 3, 3}, {}, reports::kFeasibleColour},
      b{"infeasible", {3, 4, 4, 5}, {}, reports::kInfeasibleColour};
  EXPECT_GT(ink(reports::histogram_plot({a, b}, {"t", "x", "y"}, 10, 2.5, "δ")), 0.05);
  EXPECT_GT(ink(reports::roc_plot({{"nf (0.9)", {0, 0.8, 1}, {0, 0.2, 1}, 0}}, {"roc", "fpr", "tpr"})), 0.02);
  EXPECT_GT(ink(reports::scatter_plot({{"g", {1, 2, 3}, {3, 1, 2}, 0}}, {"s", "x", "y"})), 0.02);
  EXPECT_GT(ink(reports::heatmap_plot(Eigen::MatrixXd::Identity(5, 5), {"h", "samples", "cos"}, -1, 1, 2)), 0.3);
  EXPECT_GT(ink(reports::colour_bar({-1, 2}, "value", 300)), 0.05);
}

TEST(Colours, PaletteAndMaps) {
  EXPECT_EQ(reports::palette(0).b, 178);
  EXPECT_EQ(reports::viridis(0).r, 68);
  EXPECT_EQ(reports::viridis(1).g, 231);
  EXPECT_EQ(reports::diverging(0).r, 247);
  EXPECT_GT(reports::diverging(1).r, reports::diverging(-1).r);
}

TEST(ReportCommand, ExitCodesForCi) {
  test::TemporaryFolder folder;
  const std::string model = test::source_path("samples/data/model").string();
  const auto all = test::run_cli({"report", test::source_path("samples/data/assemblies/l_joint").string(),
                                  test::source_path("samples/data/assemblies/frame").string(), "--model", model, "--out",
                                  (folder.path() / "a").string(), "--no-counterfactuals", "--quiet"});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  const auto summary = nlohmann::json::parse(test::read_text(folder.path() / "a" / "summary.json"));
  const bool any_infeasible = summary["predicted_infeasible"].get<int>() > 0;
  const auto gated = test::run_cli({"report", test::source_path("samples/data/assemblies/l_joint").string(),
                                    test::source_path("samples/data/assemblies/frame").string(), "--model", model, "--out",
                                    (folder.path() / "b").string(), "--no-counterfactuals", "--fail-on-infeasible", "--quiet"});
  EXPECT_EQ(gated.exit_code, any_infeasible ? 3 : 0) << gated.err;
  test::expect_one_line_error(test::run_cli({"report", "--model", model, "--out", (folder.path() / "c").string()}), "report");
  EXPECT_FALSE(std::filesystem::exists(folder.path() / "c" / "index.html"));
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
  for (const std::string& a : std::vector<std::string>{"--model", test::source_path("samples/data/model").string(), "--out",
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
                                test::source_path("samples/data/model").string(), "--out", out.string(), "--quiet"});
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
