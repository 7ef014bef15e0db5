// ModelDomain: what a feasibility model was trained on, and whether a design lies within it. A
// one-class density gives a confident number on anything; a design unlike every training design
// (another part count, a part type or size never seen, an embedding or log q far from every
// validation design's) gets no verdict but the status "outside the model's domain", with reasons.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "graph/grace_features.h"

namespace feasiflow::analysis {

struct ModelDomain {
  std::vector<std::string> part_types;  // catalog types of the training parts ("untyped": none)
  int min_parts = 0, max_parts = 0;     // part counts of the training designs
  double min_part_length_mm = 0.0;      // range of the training parts' longest bounding-box side
  double max_part_length_mm = 0.0;
  // log q of the validation designs (nats), feasible and infeasible: the lowest and the median. A
  // design far below the lowest — by more than kLogQSpreadTolerance times the median's distance
  // above it — is outside; a low log q within that is the infeasibility the model is there to see.
  double val_log_q_min = 0.0, val_log_q_median = 0.0;
  // The embedding's distance to the training embeddings' centre: root mean square of its z-scores
  // against their per-value mean and standard deviation; outside beyond 1.5× the largest among
  // the validation designs.
  Eigen::RowVectorXd embedding_mean, embedding_std;
  double val_embedding_distance_max = 0.0;
};

// A part longer or shorter than the training range by more than this factor is outside.
constexpr double kPartLengthTolerance = 1.25;
constexpr double kEmbeddingDistanceTolerance = 1.5;
constexpr double kLogQSpreadTolerance = 3.0;

// Inputs: the training designs' graphs (raw features, as make_grace_graph gives them) and
// embeddings (#train × d), the validation designs' embeddings (#val × d) and their log q (#val).
ModelDomain fit_model_domain(const std::vector<graph::GraceGraph>& train_graphs, const Eigen::MatrixXd& train_embeddings,
                             const Eigen::MatrixXd& val_embeddings, const Eigen::VectorXd& val_log_q);

// The embedding's distance to the training centre (see ModelDomain).
double embedding_distance(const ModelDomain& domain, const Eigen::RowVectorXd& embedding);

// Why a design is outside the domain, one short reason each ("3 parts, trained on 5–6"; "part
// 'bolt_1' has type bolt, trained on profile_200, profile_300, angle_bracket"; "log q -4145 far
// below every validation design's (lowest 84)"); empty when it is inside.
std::vector<std::string> out_of_domain_reasons(const ModelDomain& domain, const graph::GraceGraph& graph,
                                               const Eigen::RowVectorXd& embedding, double log_q);

nlohmann::json to_json(const ModelDomain& domain);
// Throws common::InputError naming file and the field that is missing or malformed.
ModelDomain model_domain_from_json(const nlohmann::json& doc, const std::string& file);

}  // namespace feasiflow::analysis
