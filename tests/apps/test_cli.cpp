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
  expect_one_line_error(run_cli({"generate", "--count", "-5", "--out", "unused"}), "--count: must be a whole number ≥ 1, not -5");
}

// Numbers refused in words a person reads (never a range with hundreds of digits), whole numbers
// as decimal digits that fit; a mistyped command answered with the nearest; help and the version.
TEST(Cli, NumbersCommandsHelpAndVersionForPeople) {
  const std::string design = test::sample_design("l_joint");
  expect_one_line_error(run_cli({"plan", design, "--budget", "0"}), "--budget: must be a whole number ≥ 1, not 0");
  expect_one_line_error(run_cli({"plan", design, "--budget", "99999999999999999999999"}), "--budget: 99999999999999999999999 is too large");
  for (const char* count : {"5abc", "0x10", "1e3", "+5", ""}) {
    const auto r = run_cli({"generate", "--parts", "5", "--count", count, "--out", "unused"});
    EXPECT_EQ(r.exit_code, 2) << count;
    EXPECT_NE(r.err.find("--count"), std::string::npos) << r.err;
  }
  expect_one_line_error(run_cli({"plan", design, "--max-gap-mm", "-1"}), "--max-gap-mm: must be a number from 0 to 100, not -1");
  expect_one_line_error(run_cli({"train-flow", "--data", ".", "--encoder", ".", "--out", "unused", "--lr", "0"}), "--lr: must be a number > 0, not 0");
  for (const auto& r : {run_cli({"plan", design, "--budget", "0"}), run_cli({"generate", "--count", "-5", "--out", "unused"})}) {
    EXPECT_EQ(r.err.find("0000000000"), std::string::npos) << r.err;
  }

  expect_one_line_error(run_cli({"grpah", design}), "no command grpah (did you mean graph?)");
  expect_one_line_error(run_cli({"--quiet", "explian", design}), "did you mean explain?");
  expect_one_line_error(run_cli({"frobnicate"}), "no command frobnicate ('feasiflow help' lists them)");
  const auto help = run_cli({"help"});
  EXPECT_EQ(help.exit_code, 0);
  for (const char* command : {"plan", "score", "report", "experiment"}) EXPECT_NE(help.out.find(command), std::string::npos) << command;
  const auto plan_help = run_cli({"help", "plan"});
  EXPECT_EQ(plan_help.exit_code, 0);
  EXPECT_NE(plan_help.out.find("--budget"), std::string::npos) << plan_help.out;
  EXPECT_EQ(plan_help.out, run_cli({"plan", "--help"}).out);
  expect_one_line_error(run_cli({"help", "nope"}), "help: no command nope");
  const auto version = run_cli({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("feasiflow 0.", 0), 0u) << version.out;
  EXPECT_NE(version.out.find("commit "), std::string::npos) << version.out;
  EXPECT_NE(version.out.find("MPI "), std::string::npos) << version.out;
}

// --help tells the truth: an on/off setting as --x and --no-x, the default named (never CLI11's
// "{false}" beside a setting that is on), the preset's defaults given, the values of a --split.
TEST(Cli, HelpNamesDefaultsAndValues) {
  for (const std::vector<std::string>& command : {std::vector<std::string>{"experiment", "table1", "--help"}, {"train-grace", "--help"},
                                                 {"train-flow", "--help"}, {"generate", "--help"}, {"analyse", "--help"}, {"report", "--help"}}) {
    const auto r = run_cli(command);
    EXPECT_EQ(r.exit_code, 0) << command[0];
    EXPECT_EQ(r.out.find("{false}"), std::string::npos) << command[0] << ":\n" << r.out;
  }
  const auto table1 = run_cli({"experiment", "table1", "--help"}).out;
  for (const char* text : {"(the default)", "--no-edge-messages", "designs per part count (default 6036,2865", "most GRACE epochs (default"}) {
    EXPECT_NE(table1.find(text), std::string::npos) << text;
  }
  EXPECT_NE(run_cli({"analyse", "--help"}).out.find("{train,val,test,all}"), std::string::npos);
  expect_one_line_error(run_cli({"analyse", "--data", test::source_path("samples/data").string(), "--model", test::shipped_model(), "--out", "unused",
                                 "--split", "tset"}),
                        "--split");
  expect_one_line_error(run_cli({"report", "--data", test::source_path("samples/data").string(), "--model", test::shipped_model(), "--out", "unused",
                                 "--split", "all"}),
                        "--split");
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


// What a library says of bad input, said in the project's words: the file, the field, the reason,
// no exception ids, no file named twice, no internal staging paths.
TEST(Cli, LibraryErrorsAreSaidInOwnWords) {
  test::TemporaryFolder folder;
  const std::filesystem::path design = folder.path() / "design";
  std::filesystem::copy(test::sample_design("l_joint"), design);
  test::write_text(design / "assembly.json", "{\"name\": \"x\",\n");
  expect_one_line_error(run_cli({"graph", design.string()}), "assembly.json: invalid JSON at line 2, column 1: syntax error");
  EXPECT_EQ(run_cli({"graph", design.string()}).err.find("json.exception"), std::string::npos);
  test::write_text(folder.path() / "noise.stl", std::string(3000, '\x1e'));
  const auto stl = run_cli({"import-scene", (folder.path() / "noise.stl").string(), "--out", (folder.path() / "out").string()});
  expect_one_line_error(stl, "noise.stl: cannot read it as a mesh (stl): ");
  EXPECT_EQ(stl.err.find("noise.stl"), stl.err.rfind("noise.stl")) << stl.err;  // named once
  expect_one_line_error(run_cli({"plan", test::sample_design("l_joint"), "--robot", "bogus"}),
                        "bogus: --robot: no such file: give paper, general or a robot.json");
  expect_one_line_error(run_cli({"plan", test::sample_design("l_joint"), "--robot", folder.path().string()}), "--robot: is a folder: give paper");
  const std::string under_a_file = (folder.path() / "noise.stl" / "report").string();
  const auto report = run_cli({"report", test::sample_design("l_joint"), "--model", test::shipped_model(), "--out", under_a_file});
  expect_one_line_error(report, "report: --out: lies under " + (folder.path() / "noise.stl").string() + ", a file");
  EXPECT_EQ(report.err.find(".partial"), std::string::npos) << report.err;
}

// The trainings check --out before they start: a folder of other files is refused at once (exit 2),
// not after the training, and left as it was.
TEST(Cli, TrainingsRefuseAnOutOfOtherFilesBeforeTraining) {
  test::TemporaryFolder folder;
  const std::filesystem::path taken = folder.path() / "taken";
  test::write_text(taken / "notes.txt", "mine");
  const std::string data = test::source_path("samples/data/assemblies").string(), model = test::shipped_model();
  for (const std::vector<std::string>& command :
       {std::vector<std::string>{"train-grace", "--data", data}, std::vector<std::string>{"train-flow", "--data", data, "--encoder", model + "/encoder"},
        std::vector<std::string>{"ensemble", "--data", data, "--model", model, "--model", model}}) {
    auto args = command;
    args.insert(args.end(), {"--out", taken.string()});
    expect_one_line_error(run_cli(args), "taken: --out: holds files that are no");
  }
  EXPECT_EQ(test::files_of(taken), (std::map<std::string, std::string>{{"notes.txt", "mine"}}));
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
  // Widths that would allocate without bound, refused as a saved model's are (at most 4096).
  expect_one_line_error(run_cli({"train-grace", "--data", ".", "--out", "unused", "--hidden", "1000000"}), "--hidden");
  expect_one_line_error(run_cli({"train-flow", "--data", ".", "--encoder", ".", "--out", "unused", "--hidden", "5000"}), "--hidden");
}

// The limits refuse with exit 2 before the work starts, and --limit raises one for a run: a PLY
// header claiming more faces than mesh_triangles is refused before assimp reads it.
TEST(Cli, LimitsRefuseAndLimitRaises) {
  test::TemporaryFolder folder;
  expect_one_line_error(run_cli({"generate", "--count", "2000000000", "--out", (folder.path() / "g").string()}),
                        "--count: the designs asked for 4000000000 is over the limit of 10000000 (raise it with --limit designs=4000000000)");
  EXPECT_FALSE(std::filesystem::exists(folder.path() / "g"));
  const std::string design = test::sample_design("l_joint");
  expect_one_line_error(run_cli({"--limit", "mesh_triangles=10", "graph", design}), "the mesh's triangle count");
  expect_one_line_error(run_cli({"--limit", "design_parts=1", "graph", design}), "--limit design_parts=3");
  EXPECT_EQ(run_cli({"--limit", "design_parts=3", "graph", design}).exit_code, 0);
  expect_one_line_error(run_cli({"--limit", "parts=2", "graph", design}), "--limit: parts: no such limit");
  test::write_text(folder.path() / "claims.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                                 "element face 50\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n" +
                                                     std::string(50 * 8, ' ') + "\n");
  test::write_text(folder.path() / "d/assembly.json",
                   "{\"name\": \"d\", \"parts\": [{\"id\": \"p0\", \"mesh\": \"../claims.ply\", \"pose\": "
                   "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}]}");
  expect_one_line_error(run_cli({"--limit", "mesh_triangles=20", "graph", (folder.path() / "d").string()}),
                        "element face: the header's face count 50 is over the limit of 20");
}

}  // namespace
}  // namespace feasiflow
