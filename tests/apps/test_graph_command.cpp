#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using test::expect_one_line_error;
using test::run_cli;


TEST(Cli, GraphJsonOfTheLJoint) {
  const auto r = run_cli({"graph", test::sample_design("l_joint")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["parts"].size(), 3u);
  EXPECT_EQ(doc["contacts"].size(), 3u);
}

TEST(Cli, GraphDotAndText) {
  const auto dot = run_cli({"graph", test::sample_design("frame"), "--format", "dot"});
  ASSERT_EQ(dot.exit_code, 0);
  EXPECT_EQ(dot.out.rfind("graph \"frame\"", 0), 0u);
  const auto text = run_cli({"graph", test::sample_design("frame"), "--format", "text", "--quiet"});
  ASSERT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("8 parts, 56 surfaces, 12 contacts"), std::string::npos) << text.out;
}

}  // namespace
}  // namespace feasiflow
