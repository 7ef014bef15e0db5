// The model's domain: fitted from hand-built training graphs and embeddings with known ranges, each
// rule firing on a design that breaks it and none on a design inside, and the JSON round trip.
#include <gtest/gtest.h>

#include "analysis/model/model_domain.h"
#include "common/input_error.h"

namespace feasiflow {
namespace {

// A graph of n parts of the given type ("": untyped), each `length_mm` long.
graph::GraceGraph parts_graph(int n, const std::string& type, double length_mm) {
  graph::GraceGraph g;
  g.part_features = Eigen::MatrixXd::Zero(n, static_cast<Eigen::Index>(graph::part_feature_names().size()));
  for (int p = 0; p < n; ++p) {
    g.part_ids.push_back("p" + std::to_string(p));
    g.part_types.push_back(type);
    g.part_features(p, 0) = length_mm;
  }
  return g;
}

const std::string kType = "profile_200";

struct Fitted {
  analysis::ModelDomain domain;
  graph::GraceGraph inside = parts_graph(5, kType, 200);
};

// Training: 5- and 6-part designs of type 0, parts 100–300 mm; embeddings on ±1 in two values;
// validation log q from 10 (median 40) and embeddings within the training spread.
Fitted fitted() {
  std::vector<graph::GraceGraph> train{parts_graph(5, kType, 100), parts_graph(6, kType, 300), parts_graph(5, kType, 200)};
  Eigen::MatrixXd train_embeddings(4, 2), val_embeddings(3, 2);
  train_embeddings << -1, -1, 1, 1, -1, 1, 1, -1;
  val_embeddings << 0, 0, 0.5, -0.5, 1, 1;
  Eigen::VectorXd val_log_q(3);
  val_log_q << 10, 40, 70;
  return {analysis::fit_model_domain(train, train_embeddings, val_embeddings, val_log_q)};
}

TEST(ModelDomain, RecordsWhatTheModelWasTrainedOn) {
  const analysis::ModelDomain d = fitted().domain;
  EXPECT_EQ(d.part_types, std::vector<std::string>{kType});
  EXPECT_EQ(d.min_parts, 5);
  EXPECT_EQ(d.max_parts, 6);
  EXPECT_DOUBLE_EQ(d.min_part_length_mm, 100);
  EXPECT_DOUBLE_EQ(d.max_part_length_mm, 300);
  EXPECT_DOUBLE_EQ(d.val_log_q_min, 10);
  EXPECT_DOUBLE_EQ(d.val_log_q_median, 40);
  // Training values ±1 have mean 0 and (population) standard deviation 1, the one standardisation
  // rule; the farthest validation design (1, 1) is at RMS z-score 1.
  EXPECT_NEAR(d.embedding_mean(0), 0.0, 1e-12);
  EXPECT_NEAR(d.embedding_std(0), 1.0, 1e-12);
  EXPECT_NEAR(d.val_embedding_distance_max, 1.0, 1e-12);
}

TEST(ModelDomain, EachRuleNamesWhatIsOutside) {
  const Fitted f = fitted();
  const Eigen::RowVectorXd centre = Eigen::RowVectorXd::Zero(2);
  EXPECT_TRUE(analysis::out_of_domain_reasons(f.domain, f.inside, centre, 20).empty());
  const auto one = [&](const graph::GraceGraph& g, const Eigen::RowVectorXd& e, double log_q) {
    const auto reasons = analysis::out_of_domain_reasons(f.domain, g, e, log_q);
    EXPECT_EQ(reasons.size(), 1u);
    return reasons.empty() ? std::string() : reasons[0];
  };
  EXPECT_EQ(one(parts_graph(3, kType, 200), centre, 20), "3 parts, trained on 5–6");
  EXPECT_EQ(one(parts_graph(5, "", 200), centre, 20).rfind("part 'p0' is of no catalog type, trained on ", 0), 0u);
  EXPECT_EQ(one(parts_graph(5, "bolt", 200), centre, 20), "part 'p0' is of type bolt, trained on profile_200");
  EXPECT_EQ(one(parts_graph(5, kType, 2400), centre, 20), "part 'p0' is 2400 mm long, trained on 100–300 mm");
  EXPECT_TRUE(analysis::out_of_domain_reasons(f.domain, parts_graph(5, kType, 370), centre, 20).empty());  // within 25 %
  Eigen::RowVectorXd far(2);
  far << 3, 3;
  EXPECT_EQ(one(f.inside, far, 20).rfind("embedding ", 0), 0u);
  // The floor is the lowest validation log q minus 3× the median's distance above it: 10 − 90 = −80.
  EXPECT_TRUE(analysis::out_of_domain_reasons(f.domain, f.inside, centre, -79.9).empty());
  EXPECT_EQ(one(f.inside, centre, -80.1).rfind("log q -80.1 far below", 0), 0u);
  EXPECT_EQ(analysis::out_of_domain_reasons(f.domain, f.inside, centre, std::nan("")).size(), 1u);
}

TEST(ModelDomain, RoundTripsThroughJsonAndNamesABadField) {
  const analysis::ModelDomain d = fitted().domain;
  const analysis::ModelDomain back = analysis::model_domain_from_json(analysis::to_json(d), "model.json");
  EXPECT_EQ(analysis::to_json(back), analysis::to_json(d));
  nlohmann::json bad = analysis::to_json(d);
  bad["parts"] = 5;
  try {
    analysis::model_domain_from_json(bad, "model.json");
    FAIL() << "accepted a malformed domain";
  } catch (const common::InputError& e) {
    EXPECT_EQ(e.file(), "model.json");
    EXPECT_EQ(e.field(), "domain.parts");
  }
  bad = analysis::to_json(d);
  bad["embedding"]["std"] = {1.0, -1.0};
  EXPECT_THROW(analysis::model_domain_from_json(bad, "model.json"), common::InputError);
}

}  // namespace
}  // namespace feasiflow
