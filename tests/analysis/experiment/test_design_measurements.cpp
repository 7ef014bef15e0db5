#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis/experiment/design_measurements.h"

namespace feasiflow {
namespace {

analysis::DesignMeasurements block(const std::string& prefix, int designs, bool full) {
  analysis::DesignMeasurements m;
  for (int i = 0; i < designs; ++i) m.rows.push_back({prefix + std::to_string(i), 5 + i % 2, i % 2 ? "true" : "false", i, "val"});
  m.embeddings = Eigen::MatrixXd::Random(designs, 3);
  m.background = Eigen::MatrixXd::Random(2 * designs, 3);
  m.statistics.resize(designs, 0);
  if (full) {
    m.model_scores = {std::vector<double>(static_cast<std::size_t>(designs), -1.0 / 3.0), std::vector<double>(static_cast<std::size_t>(designs), 1e300)};
    for (int i = 0; i < designs; ++i) m.sequencing.push_back(std::nextafter(0.5, 1.0) * i);
    m.statistics = Eigen::MatrixXd::Random(designs, 4);
    if (designs > 0) m.statistics(0, 0) = std::numeric_limits<double>::denorm_min();
  }
  return m;
}

void expect_same(const analysis::DesignMeasurements& a, const analysis::DesignMeasurements& b) {
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    EXPECT_EQ(a.rows[i].id, b.rows[i].id);
    EXPECT_EQ(a.rows[i].n_parts, b.rows[i].n_parts);
    EXPECT_EQ(a.rows[i].feasible, b.rows[i].feasible);
    EXPECT_EQ(a.rows[i].n_sequences, b.rows[i].n_sequences);
    EXPECT_EQ(a.rows[i].split, b.rows[i].split);
  }
  EXPECT_EQ(a.embeddings, b.embeddings);  // bit for bit
  EXPECT_EQ(a.background, b.background);
  EXPECT_EQ(a.model_scores, b.model_scores);
  EXPECT_EQ(a.sequencing, b.sequencing);
  EXPECT_EQ(a.statistics.rows(), b.statistics.rows());
  EXPECT_EQ(a.statistics.cols(), b.statistics.cols());
  EXPECT_EQ(a.statistics, b.statistics);
}

// A block survives the trip through bytes bit for bit (denormals, 1e300, non-terminating
// fractions), measured in full or as embeddings alone.
TEST(DesignMeasurements, BytesRoundTripBitForBit) {
  for (const bool full : {true, false}) {
    const analysis::DesignMeasurements m = block("a", 5, full);
    expect_same(analysis::measurements_from_bytes(analysis::measurements_to_bytes(m)), m);
  }
}

// Blocks joined in order are the split: rows, every matrix's rows and every model's scores
// stacked; an empty block (a rank with no designs of a split) adds nothing.
TEST(DesignMeasurements, JoinedBlocksAreTheWholeSplit) {
  const analysis::DesignMeasurements a = block("a", 3, true), none = block("n", 0, true), b = block("b", 2, true);
  const analysis::DesignMeasurements joined = analysis::join_measurements({a, none, b});
  ASSERT_EQ(joined.rows.size(), 5u);
  EXPECT_EQ(joined.rows[3].id, "b0");
  ASSERT_EQ(joined.embeddings.rows(), 5);
  EXPECT_EQ(joined.embeddings.topRows(3), a.embeddings);
  EXPECT_EQ(joined.embeddings.bottomRows(2), b.embeddings);
  ASSERT_EQ(joined.background.rows(), 10);
  EXPECT_EQ(joined.background.bottomRows(4), b.background);
  EXPECT_EQ(joined.statistics.bottomRows(2), b.statistics);
  ASSERT_EQ(joined.model_scores.size(), 2u);
  EXPECT_EQ(joined.model_scores[1].size(), 5u);
  EXPECT_EQ(joined.sequencing.size(), 5u);
  EXPECT_EQ(joined.sequencing[4], b.sequencing[1]);
}

// Bytes that are no block: a clear error, not a crash or a silently short block.
TEST(DesignMeasurements, BytesThatAreNoBlockAreRefused) {
  EXPECT_THROW(analysis::measurements_from_bytes("not cbor"), std::runtime_error);
  EXPECT_THROW(analysis::measurements_from_bytes(""), std::runtime_error);
  std::string bytes = analysis::measurements_to_bytes(block("a", 4, true));
  bytes.resize(bytes.size() / 2);
  EXPECT_THROW(analysis::measurements_from_bytes(bytes), std::runtime_error);
}

}  // namespace
}  // namespace feasiflow
