#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using test::expect_one_line_error;
using test::run_cli;


TEST(Cli, PartsWritesTheCatalog) {
  test::TemporaryFolder folder;
  const auto r = run_cli({"parts", "--out", (folder.path() / "parts").string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"profile_200.obj", "profile_300.obj", "angle_bracket.obj"}) {
    EXPECT_EQ(test::read_text(folder.path() / "parts" / name), test::read_text(test::source_path("samples/data/parts") / name));
  }
}

}  // namespace
}  // namespace feasiflow
