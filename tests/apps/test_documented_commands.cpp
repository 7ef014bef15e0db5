// The commands that the documentation shows, run as it shows them: every `feasiflow …` line of a
// page's ```sh blocks, in order, from a scratch folder that holds the repository's examples/ and
// samples/. A line's comment "exit N" (or "exit N or M", "exit N, M or K") is its exit code (0
// when it names none); the lines under it that start with "#   " are what it prints (each piece
// between "…" in order, on stdout or stderr, runs of spaces counted as one).
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

struct DocumentedCommand {
  int line = 0;                      // in the page
  std::string text;                  // the line as written
  std::vector<std::string> args;     // after "feasiflow"
  std::set<int> exit_codes{0};
  std::vector<std::string> prints;   // the "#   " lines under it
};

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(' '), last = s.find_last_not_of(' ');
  return first == std::string::npos ? "" : s.substr(first, last - first + 1);
}

std::vector<DocumentedCommand> documented_commands(const std::filesystem::path& page) {
  std::ifstream in(page);
  std::vector<DocumentedCommand> commands;
  std::string line;
  bool in_sh = false;
  const std::regex exit_codes(R"(exit (\d+(?:, \d+)*(?: or \d+)?))"), digits(R"(\d+)");
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.rfind("```", 0) == 0) {
      in_sh = !in_sh && line == "```sh";
      continue;
    }
    if (!in_sh) continue;
    if (line.rfind("feasiflow ", 0) == 0) {
      DocumentedCommand c;
      c.line = number;
      c.text = line;
      const auto hash = line.find(" #");
      const std::string command = line.substr(0, hash), comment = hash == std::string::npos ? "" : line.substr(hash);
      std::istringstream words(command.substr(std::string("feasiflow ").size()));
      for (std::string w; words >> w;) c.args.push_back(w);
      std::smatch m;
      if (std::regex_search(comment, m, exit_codes)) {
        c.exit_codes.clear();
        const std::string codes = m[1].str();
        for (std::sregex_iterator it(codes.begin(), codes.end(), digits), end; it != end; ++it) c.exit_codes.insert(std::stoi(it->str()));
      }
      commands.push_back(c);
    } else if (line.rfind("#   ", 0) == 0 && !commands.empty()) {
      commands.back().prints.push_back(line.substr(4));
    }
  }
  return commands;
}

// text with each run of spaces made one.
std::string single_spaced(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c != ' ' || out.empty() || out.back() != ' ') out += c;
  }
  return out;
}

// Does output hold the pieces of printed (split at "…") in order?
bool prints(const std::string& output, const std::string& printed_spaced) {
  const std::string text = single_spaced(output), printed = single_spaced(printed_spaced);
  std::size_t at = 0;
  for (std::size_t start = 0; start <= printed.size();) {
    const std::size_t end = std::min(printed.find("…", start), printed.size());
    const std::string piece = trimmed(printed.substr(start, end - start));
    if (!piece.empty()) {
      at = text.find(piece, at);
      if (at == std::string::npos) return false;
      at += piece.size();
    }
    start = end + std::string("…").size();
  }
  return true;
}

// Runs a page's commands from a scratch folder; values of the options in smaller replace the
// page's (sizes for a test), and commands whose line holds a text of skipped are left out.
void run_page(const std::string& page, const std::map<std::string, std::string>& smaller = {}, const std::vector<std::string>& skipped = {}) {
  const std::vector<DocumentedCommand> commands = documented_commands(test::source_path(page));
  ASSERT_FALSE(commands.empty()) << page;
  const test::TemporaryFolder scratch;
  for (const std::string folder : {"examples", "samples"}) std::filesystem::create_directory_symlink(test::source_path(folder), scratch.path() / folder);
  const std::filesystem::path before = std::filesystem::current_path();
  std::filesystem::current_path(scratch.path());
  for (DocumentedCommand c : commands) {
    if (std::any_of(skipped.begin(), skipped.end(), [&](const std::string& s) { return c.text.find(s) != std::string::npos; })) continue;
    for (std::size_t i = 0; i + 1 < c.args.size(); ++i) {
      const auto it = smaller.find(c.args[i]);
      if (it != smaller.end()) c.args[i + 1] = it->second;
    }
    const test::CliResult r = test::run_cli(c.args);
    EXPECT_EQ(c.exit_codes.count(r.exit_code), 1u) << page << ":" << c.line << ": " << c.text << "\nexit " << r.exit_code << "\n" << r.err;
    for (const std::string& p : c.prints) EXPECT_TRUE(prints(r.out + r.err, p)) << page << ":" << c.line << " does not print: " << p << "\n" << r.out << r.err;
  }
  std::filesystem::current_path(before);
}

TEST(DocumentedCommands, ThePrintCheckFindsPiecesInOrder) {
  EXPECT_TRUE(prints("l_joint: 3 parts, 20 surfaces", "l_joint: … 20 surfaces"));
  EXPECT_FALSE(prints("20 surfaces, l_joint: 3 parts", "l_joint: … 20 surfaces"));
  EXPECT_FALSE(prints("l_joint: 3 parts", "l_joint: 4 parts"));
  EXPECT_TRUE(prints("gap  0.00 mm  area    968.0 mm²", "gap 0.00 mm area 968.0 mm²"));
}

// The how-to, own CAD parts to a report, with fewer designs and epochs.
TEST(DocumentedCommands, TheOwnPartsHowToRunsAsWritten) {
  run_page("docs/howto-own-parts.md", {{"--count", "40"}, {"--epochs", "2"}, {"--layers", "1"}});
}

// The README's tours; left out: the lines about the user's own designs and parts (placeholders)
// and the two that take minutes (a paper-size data set, an experiment).
TEST(DocumentedCommands, TheReadmesToursPrintWhatTheySay) {
  run_page("README.md", {}, {"my_design", "my_parts", "MODEL", "--count 6036", "experiment table1 --small --out"});
}

}  // namespace
}  // namespace feasiflow
