#include <gtest/gtest.h>

#include <cstdlib>
#include <regex>
#include <set>
#include <sstream>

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

// The CI gate on a known verdict: the shipped model without its domain and with δ below every log q
// calls every design feasible (exit 0 with --fail-on-infeasible), with δ above every log q none
// (exit 3); without the flag the exit is 0 either way. With its domain the two sample designs (3 and
// 8 parts) are outside it: no verdict, exit 5.
TEST(ReportCommand, ExitCodesForCi) {
  test::TemporaryFolder folder;
  auto model_with_delta = [&](const std::string& name, double delta) {
    const auto copy = folder.path() / name;
    std::filesystem::copy(test::shipped_model(), copy, std::filesystem::copy_options::recursive);
    auto doc = nlohmann::json::parse(test::read_text(copy / "model.json"));
    doc["delta"] = delta;
    doc.erase("domain");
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
  const auto outside = report(test::shipped_model(), "e", true);
  EXPECT_EQ(outside.exit_code, 5) << outside.err;
  const auto summary = nlohmann::json::parse(test::read_text(folder.path() / "e" / "summary.json"));
  EXPECT_EQ(summary["outside_domain"], 2);
  EXPECT_EQ(summary["designs"][0]["status"], "out_of_domain");
  EXPECT_NE(test::read_text(folder.path() / "e" / "index.html").find("outside the model's domain: 3 parts, trained on 5–6"), std::string::npos);
  test::expect_one_line_error(test::run_cli({"report", "--model", accepting, "--out", (folder.path() / "d").string()}), "report");
  EXPECT_FALSE(std::filesystem::exists(folder.path() / "d" / "index.html"));
}

// Design names are no paths: two designs named "../../x" write their images under the report's
// designs/ folder, each its own, and nothing outside the report folder.
TEST(ReportCommand, DesignNamesNeverLeaveTheReportFolder) {
  test::TemporaryFolder folder;
  std::filesystem::copy(test::source_path("samples/data/parts"), folder.path() / "parts", std::filesystem::copy_options::recursive);
  std::vector<std::string> args{"report"};
  for (const char* copy : {"one", "two"}) {
    const auto design = folder.path() / "a" / copy;
    std::filesystem::create_directories(design);
    auto doc = nlohmann::json::parse(test::read_text(test::source_path("samples/data/assemblies/l_joint/assembly.json")));
    doc["name"] = "..";
    test::write_text(design / "assembly.json", doc.dump());
    args.push_back(design.string());
  }
  const auto out = folder.path() / "a" / "b" / "report";
  // A name with a path separator is refused when the design is read.
  auto climbing = nlohmann::json::parse(test::read_text(folder.path() / "a" / "one" / "assembly.json"));
  climbing["name"] = "../../x";
  test::write_text(folder.path() / "climbing" / "assembly.json", climbing.dump());
  test::expect_one_line_error(test::run_cli({"report", (folder.path() / "climbing").string(), "--model", test::shipped_model(), "--out", out.string()}),
                              "name: the design's name holds '/'");
  args.insert(args.end(), {"--model", test::shipped_model(), "--out", out.string(), "--no-counterfactuals", "--quiet"});
  const auto r = test::run_cli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::set<std::string> images;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder.path())) {
    if (entry.path().extension() != ".png") continue;
    EXPECT_EQ(entry.path().string().rfind(out.string(), 0), 0u) << entry.path();
    images.insert(std::filesystem::relative(entry.path(), out).string());
  }
  // The two designs named ".." get an image each, inside the report's designs/ folder.
  std::size_t design_images = 0;
  for (const std::string& image : images) design_images += image.rfind("designs/", 0) == 0 && image.find("gradient") == std::string::npos ? 1 : 0;
  EXPECT_EQ(design_images, 2u) << images.size();
}

// The histograms show the designs inside the model's domain: those outside (log q down to −10¹⁰)
// are counted beside them, never stretching the axis; with none inside there is no histogram.
TEST(ReportCommand, HistogramsLeaveOutTheDesignsOutsideTheDomain) {
  test::TemporaryFolder folder;
  const auto report = [&](const std::vector<std::string>& designs, const std::string& out) {
    std::vector<std::string> args{"report"};
    for (const auto& d : designs) args.push_back(test::sample_design(d));
    args.insert(args.end(), {"--model", test::shipped_model(), "--out", (folder.path() / out).string(), "--no-counterfactuals", "--quiet"});
    const auto r = test::run_cli(args);
    EXPECT_TRUE(r.exit_code == 0) << r.err;
    return test::read_text(folder.path() / out / "index.html");
  };
  const std::string mixed = report({"five_parts_buildable", "five_parts_blocked", "l_joint", "frame"}, "mixed");
  EXPECT_NE(mixed.find("2 of 4 designs lie outside the model's domain: the histograms leave them out."), std::string::npos) << mixed;
  EXPECT_TRUE(std::filesystem::exists(folder.path() / "mixed" / "log_q.png"));
  const std::string outside = report({"l_joint", "frame"}, "outside");
  EXPECT_NE(outside.find("2 of 2 designs lie outside"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(folder.path() / "outside" / "log_q.png"));
  const std::string inside = report({"five_parts_buildable"}, "inside");
  EXPECT_EQ(inside.find("outside the model's domain: the histograms"), std::string::npos);
}

// A test split of one class (a hand-edited manifest, a tiny data set): report leaves out what
// compares the classes (Table 1, ROC), analyse refuses by name, evaluate gives no AUROC — never an
// internal error.
TEST(ReportCommand, ATestSplitOfOneClassIsNoInternalError) {
  test::TemporaryFolder folder;
  const std::string data = (folder.path() / "data").string();
  ASSERT_EQ(test::run_cli({"generate", "--parts", "5", "--count", "30", "--seed", "4", "--out", data, "--quiet"}).exit_code, 0);
  std::istringstream in(test::read_text(data + "/manifest.csv"));
  std::string line, edited;
  while (std::getline(in, line)) {
    const bool infeasible_test = line.find(",false,") != std::string::npos && line.size() > 5 && line.substr(line.size() - 5) == ",test";
    edited += (infeasible_test ? line.substr(0, line.size() - 5) + ",unused" : line) + "\n";
  }
  test::write_text(data + "/manifest.csv", edited);
  const auto report = test::run_cli({"report", "--data", data, "--model", test::shipped_model(), "--out", (folder.path() / "r").string(),
                                     "--no-counterfactuals"});
  EXPECT_EQ(report.exit_code, 0) << report.err;
  EXPECT_NE(report.err.find("one class only"), std::string::npos) << report.err;
  EXPECT_FALSE(std::filesystem::exists(folder.path() / "r" / "roc.png"));
  test::expect_one_line_error(test::run_cli({"analyse", "--data", data, "--model", test::shipped_model(), "--out", (folder.path() / "a").string()}),
                              "split: the test split holds feasible designs only");
  EXPECT_FALSE(std::filesystem::exists(folder.path() / "a"));
  EXPECT_EQ(test::run_cli({"evaluate", "--data", data, "--model", test::shipped_model(), "--near-misses", "0", "--out", (folder.path() / "e").string(),
                           "--quiet"}).exit_code, 0);
}

// A report replaces an earlier one whole (no stale image survives) and refuses an --out that is a
// file or a folder of other files before any work.
TEST(ReportCommand, ReplacesAnEarlierReportAndRefusesOtherFolders) {
  test::TemporaryFolder folder;
  const auto out = folder.path() / "report";
  const auto report = [&](const std::filesystem::path& where) {
    return test::run_cli({"report", test::sample_design("l_joint"), "--model", test::shipped_model(), "--out", where.string(),
                          "--no-counterfactuals", "--quiet"});
  };
  ASSERT_EQ(report(out).exit_code, 0);
  test::write_text(out / "designs" / "stale.png", "an image of an earlier run");
  ASSERT_EQ(report(out).exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(out / "designs" / "stale.png"));
  EXPECT_TRUE(std::filesystem::exists(out / "index.html"));
  EXPECT_FALSE(std::filesystem::exists(folder.path() / ".report.partial"));
  test::write_text(folder.path() / "a_file", "x");
  test::expect_one_line_error(report(folder.path() / "a_file"), "a_file: --out: is a file");
  test::write_text(folder.path() / "mine" / "notes.txt", "my own files");
  test::expect_one_line_error(report(folder.path() / "mine"), "mine: --out: holds files that are no feasiflow report");
  EXPECT_TRUE(std::filesystem::exists(folder.path() / "mine" / "notes.txt"));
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
  EXPECT_EQ(summary["evaluation"][0]["column"], "nf_resampled");
  EXPECT_TRUE(std::filesystem::exists(folder.path() / "r" / "roc.png"));
  EXPECT_TRUE(std::filesystem::exists(folder.path() / "r" / "precision_recall.png"));
  EXPECT_NE(test::read_text(folder.path() / "r" / "index.html").find("<table>"), std::string::npos);
}

// The report in a real browser: headless Chromium loads index.html from disk; the page's own check
// finds every image loaded, and a screenshot of it is not blank.
// Under mpirun the ranks explain and draw their blocks of the designs into one staging folder and
// rank 0 finishes the report: every file, the counterfactuals of the two blocked designs (found
// on different ranks) included, is byte for byte that of one process, and a run twice is the same.
TEST(ReportCommand, OnTwoRanksWritesTheReportOfOneProcess) {
#ifndef FEASIFLOW_WITH_MPI
  GTEST_SKIP() << "built without MPI (FEASIFLOW_MPI=OFF)";
#endif
  test::TemporaryFolder folder;
  std::vector<std::string> args{"report", "--model", test::shipped_model()};
  for (const char* name : {"five_parts_blocked", "five_parts_buildable", "six_parts_blocked", "six_parts_buildable", "l_joint"}) {
    args.push_back(test::sample_design(name));
  }
  auto with_out = [&](const std::string& out) {
    auto a = args;
    a.insert(a.end(), {"--out", (folder.path() / out).string()});
    return a;
  };
  const auto one = test::run_cli(with_out("one")), two = test::run_cli_on_ranks(2, with_out("two"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const auto a = test::files_of(folder.path() / "one"), b = test::files_of(folder.path() / "two");
  EXPECT_TRUE(a.count("designs/six_parts_blocked-counterfactual.png")) << "no counterfactual drawn";
  EXPECT_EQ(a.size(), b.size());
  for (const auto& [file, bytes] : a) EXPECT_TRUE(b.count(file) && b.at(file) == bytes) << file << " differs on two ranks";
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder.path()), {}), 2) << "a staging folder stayed";
}

TEST(ReportCommand, EveryImageLoadsInChromium) {
  test::TemporaryFolder folder;
  const std::filesystem::path out = folder.path() / "report";
  const auto r = test::run_cli({"report", test::source_path("samples/data/assemblies/l_joint").string(),
                                test::source_path("samples/data/assemblies/frame").string(),
                                test::source_path("samples/data/assemblies/floating_part").string(),
                                test::source_path("samples/data/assemblies/five_parts_buildable").string(),
                                test::source_path("samples/data/assemblies/five_parts_blocked").string(),
                                test::source_path("samples/data/assemblies/six_parts_buildable").string(), "--model",
                                test::shipped_model(), "--out", out.string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string chromium = "chromium --headless=new --no-sandbox --disable-gpu --hide-scrollbars ";
  const std::string url = "file://" + std::filesystem::absolute(out / "index.html").string();
  const std::string dom = (folder.path() / "dom.html").string(), shot = (folder.path() / "shot.png").string();
  ASSERT_EQ(std::system((chromium + "--virtual-time-budget=5000 --dump-dom '" + url + "' > '" + dom + "' 2>/dev/null").c_str()), 0);
  const std::string page = test::read_text(dom);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(page, m, std::regex("data-images=\"(\\d+)\" data-broken=\"(\\d+)\""))) << page.substr(0, 400);
  EXPECT_GE(std::stoi(m[1]), 11);  // 3 summary histograms (of the design inside the domain) + 2 per design at least
  EXPECT_EQ(std::stoi(m[2]), 0);
  ASSERT_EQ(std::system((chromium + "--window-size=1280,1600 --screenshot='" + shot + "' '" + url + "' > /dev/null 2>&1").c_str()), 0);
  const reports::Image screenshot = reports::read_png(shot);
  EXPECT_EQ(screenshot.width, 1280);
  EXPECT_GT(ink(screenshot), 0.05);
}

}  // namespace
}  // namespace feasiflow
