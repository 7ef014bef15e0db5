#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "analysis/explanations/diagnosis.h"
#include "analysis/explanations/gradient_map.h"

namespace feasiflow {
namespace {

TEST(Diagnosis, ReadsBothReasonFormsAndComparesWithTheMostBlamedPart) {
  const nlohmann::json label = nlohmann::json::parse(
      R"([[{"constraint": "gripper_collision", "part": "p1", "parts": ["p0"]}], [{"constraint": "x", "part": "p9"}]])");
  const nlohmann::json plan = {{"deepest_partial", {{"p0"}}}, {"blocked", label}};
  for (const auto& reasons : {label, plan}) {
    const auto r = analysis::blocking_reasons(reasons);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].part, "p1");
    EXPECT_EQ(r[0].constraint, graph::Constraint::gripper_collision);
    EXPECT_EQ(r[0].parts, std::vector<std::string>{"p0"});
  }
  EXPECT_TRUE(analysis::blocking_reasons(nlohmann::json()).empty());
  // Free-form entries that name no planner constraint are not reasons.
  const auto mixed = analysis::blocking_reasons(nlohmann::json::parse(R"([[{"constraint": "glue"}, "note", {"constraint": "not_connected", "part": "p2"}]])"));
  ASSERT_EQ(mixed.size(), 1u);
  EXPECT_EQ(mixed[0].part, "p2");
  analysis::GradientMap map;
  map.parts.resize(3);
  map.parts[0].id = "p0", map.parts[1].id = "p1", map.parts[2].id = "p2";
  map.parts[0].sensitivity = 1, map.parts[1].sensitivity = 3, map.parts[2].sensitivity = 2;
  // Without translation gradients the sensitivity decides; with them, the steepest translation.
  EXPECT_EQ(analysis::diagnose(map, analysis::blocking_reasons(label)).most_blamed, "p1");
  map.parts[0].score_per_mm = {0.5, 0.0}, map.parts[1].score_per_mm = {0.0, -0.3}, map.parts[2].score_per_mm = {0.2, 0.2};
  EXPECT_EQ(analysis::diagnose(map, analysis::blocking_reasons(label)).most_blamed, "p0");
  map.parts[1].score_per_mm = {0.0, -0.6};
  const analysis::Diagnosis d = analysis::diagnose(map, analysis::blocking_reasons(label));
  EXPECT_EQ(d.most_blamed, "p1");
  EXPECT_EQ(d.named, (std::set<std::string>{"p0", "p1"}));
  EXPECT_TRUE(d.agree);
}

}  // namespace
}  // namespace feasiflow
