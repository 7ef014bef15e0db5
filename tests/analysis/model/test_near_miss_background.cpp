// near_miss_embeddings over several encoders: each encoder's matrix is the one its own call gives,
// the near-misses' geometry made once for all of them.
#include <gtest/gtest.h>

#include <vector>

#include "analysis/model/near_miss_background.h"
#include "geometry/assembly.h"
#include "graph/encoder/grace_model.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

TEST(NearMissEmbeddings, SeveralEncodersGiveEachEncodersOwnRows) {
  const graph::GraceModel plain = graph::GraceModel::load(test::shipped_model() + "/encoder");
  graph::GraceModel spread = graph::GraceModel::load(test::shipped_model() + "/encoder");
  spread.set_embedding(graph::GraceEmbedding::surface_messages_spread);
  std::vector<geometry::Assembly> assemblies;
  for (const char* name : {"frame", "l_joint", "five_parts_buildable"}) assemblies.push_back(geometry::read_assembly(test::sample_design(name)));
  std::vector<const geometry::Assembly*> designs;
  for (const auto& a : assemblies) designs.push_back(&a);
  const std::vector<Eigen::MatrixXd> both = analysis::near_miss_embeddings({&plain, &spread}, designs, 3, 0.2);
  ASSERT_EQ(both.size(), 2u);
  EXPECT_GT(both[0].rows(), 0);
  EXPECT_EQ(both[1].cols(), 2 * both[0].cols());
  EXPECT_EQ(both[0], analysis::near_miss_embeddings(plain, designs, 3, 0.2));  // bit for bit
  EXPECT_EQ(both[1], analysis::near_miss_embeddings(spread, designs, 3, 0.2));
}

}  // namespace
}  // namespace feasiflow
