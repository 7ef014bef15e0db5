#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using test::expect_one_line_error;
using test::run_cli;


TEST(Cli, HelpListsEveryCommand) {
  const auto r = run_cli({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* command : {"graph", "parts", "import-grace", "--verbose", "--quiet"}) {
    EXPECT_NE(r.out.find(command), std::string::npos) << command;
  }
  const auto g = run_cli({"graph", "--help"});
  EXPECT_EQ(g.exit_code, 0);
  EXPECT_NE(g.out.find("--format"), std::string::npos);
  EXPECT_NE(g.out.find("--max-gap-mm"), std::string::npos);
}

TEST(Cli, BadInputIsOneLineAndExitCodeTwo) {
  test::TemporaryFolder folder;
  expect_one_line_error(run_cli({"graph", (folder.path() / "none").string()}), "none: no such assembly folder");
  test::write_text(folder.path() / "a/assembly.json",
                   "{\"name\": \"x\", \"parts\": [{\"id\": \"p0\", \"mesh\": \"missing.obj\", \"pose\": "
                   "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}]}");
  expect_one_line_error(run_cli({"graph", (folder.path() / "a").string()}), "missing.obj: mesh of part 'p0'");
  test::write_text(folder.path() / "b/assembly.json", "{\"name\": \"x\", \"parts\": 3}");
  expect_one_line_error(run_cli({"graph", (folder.path() / "b").string()}), "parts: expected array");
  // CLI11's own refusals are one line too, naming the option.
  expect_one_line_error(run_cli({"graph", test::sample_design("l_joint"), "--format", "svg"}), "--format");
  expect_one_line_error(run_cli({"generate", "--count", "-5", "--out", "unused"}), "--count: Value -5 not in range");
}

// An --out that is empty, a file, or a place the file system refuses: exit 2 naming it, for a
// command writing a folder (report) and one writing a file in it (explain).
TEST(Cli, UnusableOutIsBadInput) {
  test::TemporaryFolder folder;
  test::write_text(folder.path() / "a_file", "x");
  const std::string design = test::sample_design("l_joint"), model = test::shipped_model();
  for (const std::vector<std::string>& command : {std::vector<std::string>{"report", design, "--model", model, "--no-counterfactuals"},
                                                 std::vector<std::string>{"explain", design, "--model", model}}) {
    auto with_out = [&](const std::string& out) {
      auto args = command;
      args.insert(args.end(), {"--out", out});
      return run_cli(args);
    };
    expect_one_line_error(with_out(""), "--out: is empty");
    expect_one_line_error(with_out((folder.path() / "a_file").string()), "a_file");
    expect_one_line_error(with_out("/proc/no_such_folder/out"), "/proc/no_such_folder");
  }
}

// A range check lets NaN through (it compares false): every option refuses a non-finite number.
TEST(Cli, RefusesNonFiniteNumbersForEveryOption) {
  expect_one_line_error(run_cli({"graph", test::sample_design("l_joint"), "--spacing-mm", "nan"}), "--spacing-mm: nan is not a finite number");
  EXPECT_EQ(run_cli({"plan", test::sample_design("l_joint"), "--max-gap-mm", "inf"}).exit_code, 2);  // CLI11's range refuses it
  expect_one_line_error(run_cli({"explain", test::sample_design("l_joint"), "--model", test::shipped_model(), "--out", "unused",
                                 "--max-displacement", "nan"}),
                        "--max-displacement: nan is not a finite number");
  expect_one_line_error(run_cli({"score", test::sample_design("l_joint"), "--model", test::shipped_model(), "--radius-mm", "-NaN"}),
                        "--radius-mm");
  EXPECT_EQ(run_cli({"graph", test::sample_design("l_joint"), "--spacing-mm", "5", "--format", "text"}).exit_code, 0);
  // Out-of-range numbers that a type would wrap or accept: a negative seed, a probability of 5.
  EXPECT_EQ(run_cli({"generate", "--parts", "5", "--count", "2", "--seed", "-1", "--out", "unused"}).exit_code, 2);
  EXPECT_EQ(run_cli({"sequence", test::sample_design("l_joint"), "--model", test::shipped_model() + "/encoder", "--threshold", "5"}).exit_code, 2);
}

}  // namespace
}  // namespace feasiflow
