#include "analysis/model/model_domain.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "common/column_standardiser.h"
#include "common/input_error.h"

namespace feasiflow::analysis {

namespace {

// The type of each part of a graph ("untyped" for a part without one).
std::vector<std::string> part_types_of(const graph::GraceGraph& g) {
  std::vector<std::string> types;
  for (const std::string& t : g.part_types) types.push_back(t.empty() ? "untyped" : t);
  return types;
}

double median(Eigen::VectorXd v) {
  std::sort(v.data(), v.data() + v.size());
  const Eigen::Index n = v.size();
  return n % 2 == 1 ? v(n / 2) : 0.5 * (v(n / 2 - 1) + v(n / 2));
}

}  // namespace

ModelDomain fit_model_domain(const std::vector<graph::GraceGraph>& train_graphs, const Eigen::MatrixXd& train_embeddings,
                             const Eigen::MatrixXd& val_embeddings, const Eigen::VectorXd& val_log_q) {
  if (train_graphs.empty() || train_embeddings.rows() < 2) throw std::invalid_argument("model domain: no training designs");
  if (val_embeddings.rows() == 0 || val_log_q.size() != val_embeddings.rows()) throw std::invalid_argument("model domain: no validation designs");
  ModelDomain d;
  std::set<std::string> types;
  d.min_parts = d.max_parts = static_cast<int>(train_graphs[0].part_features.rows());
  d.min_part_length_mm = INFINITY;
  d.max_part_length_mm = 0.0;
  for (const graph::GraceGraph& g : train_graphs) {
    const int n = static_cast<int>(g.part_features.rows());
    d.min_parts = std::min(d.min_parts, n);
    d.max_parts = std::max(d.max_parts, n);
    for (const std::string& t : part_types_of(g)) types.insert(t);
    for (Eigen::Index p = 0; p < g.part_features.rows(); ++p) {
      d.min_part_length_mm = std::min(d.min_part_length_mm, g.part_features(p, 0));
      d.max_part_length_mm = std::max(d.max_part_length_mm, g.part_features(p, 0));
    }
  }
  d.part_types.assign(types.begin(), types.end());
  d.val_log_q_min = val_log_q.minCoeff();
  d.val_log_q_median = median(val_log_q);
  const common::ColumnStandardiser standardiser = common::ColumnStandardiser::fit(train_embeddings);
  d.embedding_mean = standardiser.mean;
  d.embedding_std = standardiser.std_dev;
  for (Eigen::Index i = 0; i < val_embeddings.rows(); ++i) {
    d.val_embedding_distance_max = std::max(d.val_embedding_distance_max, embedding_distance(d, val_embeddings.row(i)));
  }
  return d;
}

double embedding_distance(const ModelDomain& domain, const Eigen::RowVectorXd& embedding) {
  if (embedding.size() != domain.embedding_mean.size()) throw std::invalid_argument("model domain: embedding size differs");
  return std::sqrt(((embedding - domain.embedding_mean).array() / domain.embedding_std.array()).square().mean());
}

std::vector<std::string> out_of_domain_reasons(const ModelDomain& domain, const graph::GraceGraph& graph,
                                               const Eigen::RowVectorXd& embedding, double log_q) {
  std::vector<std::string> reasons;
  const int n = static_cast<int>(graph.part_features.rows());
  if (n < domain.min_parts || n > domain.max_parts) {
    reasons.push_back(domain.min_parts == domain.max_parts ? fmt::format("{} parts, trained on {}", n, domain.min_parts)
                                                           : fmt::format("{} parts, trained on {}–{}", n, domain.min_parts, domain.max_parts));
  }
  const std::vector<std::string> types = part_types_of(graph);
  std::set<std::string> unknown;
  for (const std::string& t : types) {
    if (std::find(domain.part_types.begin(), domain.part_types.end(), t) == domain.part_types.end()) unknown.insert(t);
  }
  for (const std::string& t : unknown) {
    const auto p = static_cast<std::size_t>(std::find(types.begin(), types.end(), t) - types.begin());
    const std::string id = p < graph.part_ids.size() ? graph.part_ids[p] : std::to_string(p);
    reasons.push_back(fmt::format("part '{}' is {}, trained on {}", id, t == "untyped" ? "of no catalog type" : "of type " + t,
                                  fmt::join(domain.part_types, ", ")));
  }
  for (Eigen::Index p = 0; p < graph.part_features.rows(); ++p) {
    const double length = graph.part_features(p, 0);
    if (length <= domain.max_part_length_mm * kPartLengthTolerance && length >= domain.min_part_length_mm / kPartLengthTolerance) continue;
    const std::string id = static_cast<std::size_t>(p) < graph.part_ids.size() ? graph.part_ids[static_cast<std::size_t>(p)] : std::to_string(p);
    reasons.push_back(fmt::format("part '{}' is {:.0f} mm long, trained on {:.0f}–{:.0f} mm", id, length, domain.min_part_length_mm,
                                  domain.max_part_length_mm));
    break;  // one part says it; the others would repeat it
  }
  const double distance = embedding_distance(domain, embedding);
  if (!(distance <= kEmbeddingDistanceTolerance * domain.val_embedding_distance_max)) {
    reasons.push_back(fmt::format("embedding {:.3g} from the training centre, validation designs at most {:.3g}", distance,
                                  domain.val_embedding_distance_max));
  }
  const double floor = domain.val_log_q_min - kLogQSpreadTolerance * std::max(0.0, domain.val_log_q_median - domain.val_log_q_min);
  if (!(log_q >= floor)) {
    reasons.push_back(fmt::format("log q {:.4g} far below every validation design's (lowest {:.4g})", log_q, domain.val_log_q_min));
  }
  return reasons;
}

nlohmann::json to_json(const ModelDomain& d) {
  const auto row = [](const Eigen::RowVectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  return {{"part_types", d.part_types},
          {"parts", {d.min_parts, d.max_parts}},
          {"part_length_mm", {d.min_part_length_mm, d.max_part_length_mm}},
          {"val_log_q", {{"min", d.val_log_q_min}, {"median", d.val_log_q_median}}},
          {"embedding", {{"mean", row(d.embedding_mean)}, {"std", row(d.embedding_std)}, {"val_distance_max", d.val_embedding_distance_max}}}};
}

ModelDomain model_domain_from_json(const nlohmann::json& doc, const std::string& file) {
  const auto fail = [&](const std::string& field, const std::string& what) { return common::InputError(file, "domain." + field, what); };
  const auto number_pair = [&](const char* field) {
    if (!doc.contains(field) || !doc[field].is_array() || doc[field].size() != 2 || !doc[field][0].is_number() || !doc[field][1].is_number()) {
      throw fail(field, "must be [low, high]");
    }
    return std::make_pair(doc[field][0].get<double>(), doc[field][1].get<double>());
  };
  if (!doc.is_object()) throw fail("", "must be an object");
  ModelDomain d;
  if (!doc.contains("part_types") || !doc["part_types"].is_array()) throw fail("part_types", "must be a list of type names");
  for (const auto& t : doc["part_types"]) {
    if (!t.is_string()) throw fail("part_types", "must be a list of type names");
    d.part_types.push_back(t.get<std::string>());
  }
  const auto [min_parts, max_parts] = number_pair("parts");
  d.min_parts = static_cast<int>(min_parts);
  d.max_parts = static_cast<int>(max_parts);
  std::tie(d.min_part_length_mm, d.max_part_length_mm) = number_pair("part_length_mm");
  const nlohmann::json& q = doc.value("val_log_q", nlohmann::json());
  if (!q.is_object() || !q.contains("min") || !q["min"].is_number() || !q.contains("median") || !q["median"].is_number()) {
    throw fail("val_log_q", "must hold numbers min and median");
  }
  d.val_log_q_min = q["min"].get<double>();
  d.val_log_q_median = q["median"].get<double>();
  const nlohmann::json& e = doc.value("embedding", nlohmann::json());
  const auto vector = [&](const char* field) {
    if (!e.is_object() || !e.contains(field) || !e[field].is_array()) throw fail(std::string("embedding.") + field, "must be a list of numbers");
    Eigen::RowVectorXd v(static_cast<Eigen::Index>(e[field].size()));
    for (std::size_t i = 0; i < e[field].size(); ++i) {
      if (!e[field][i].is_number()) throw fail(std::string("embedding.") + field, "must be a list of numbers");
      v(static_cast<Eigen::Index>(i)) = e[field][i].get<double>();
    }
    return v;
  };
  d.embedding_mean = vector("mean");
  d.embedding_std = vector("std");
  if (d.embedding_mean.size() != d.embedding_std.size() || (d.embedding_std.array() <= 0.0).any()) {
    throw fail("embedding.std", "must be positive, one per mean");
  }
  if (!e.contains("val_distance_max") || !e["val_distance_max"].is_number()) throw fail("embedding.val_distance_max", "must be a number");
  d.val_embedding_distance_max = e["val_distance_max"].get<double>();
  return d;
}

}  // namespace feasiflow::analysis
