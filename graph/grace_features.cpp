#include "graph/grace_features.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/column_standardiser.h"

namespace feasiflow::graph {

namespace {

// Which columns are continuous (normalised).
std::vector<bool> continuous(const std::vector<std::string>& names) {
  std::vector<bool> out;
  for (const auto& n : names) out.push_back(n != "contact" && n != "same_part");
  return out;
}

std::vector<std::string> with_types(std::vector<std::string> names, const std::vector<std::string>& types) {
  for (const std::string& t : types) names.push_back("type_" + t);
  names.push_back("type_unknown");
  return names;
}

// The continuous columns standardised by common::ColumnStandardiser's rule; the others (one-hot
// types, flags) kept as they are (mean 0, deviation 1).
void fit(const std::vector<Eigen::MatrixXd>& blocks, const std::vector<bool>& is_continuous, Eigen::RowVectorXd& mean,
         Eigen::RowVectorXd& std) {
  const auto cols = static_cast<Eigen::Index>(is_continuous.size());
  const common::ColumnStandardiser fitted = common::ColumnStandardiser::fit(blocks, cols);
  mean = Eigen::RowVectorXd::Zero(cols);
  std = Eigen::RowVectorXd::Ones(cols);
  for (Eigen::Index c = 0; c < cols; ++c) {
    if (!is_continuous[static_cast<std::size_t>(c)]) continue;
    mean[c] = fitted.mean[c];
    std[c] = fitted.std_dev[c];
  }
}

nlohmann::json row(const Eigen::RowVectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
Eigen::RowVectorXd row(const nlohmann::json& j) {
  const auto v = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::RowVectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace

std::vector<std::string> grace_surface_feature_names(const std::vector<std::string>& types) {
  return with_types(surface_feature_names(), types);
}

std::vector<std::string> grace_part_feature_names(const std::vector<std::string>& types) {
  return with_types(part_feature_names(), types);
}

std::vector<std::string> part_types_of_feature_names(const std::vector<std::string>& names) {
  std::vector<std::string> types;
  for (const std::string& n : names) {
    if (n.rfind("type_", 0) == 0 && n != "type_unknown") types.push_back(n.substr(5));
  }
  return types;
}

Eigen::MatrixXd part_type_one_hot(const GraceGraph& graph, const std::vector<std::string>& types) {
  const auto n_types = static_cast<Eigen::Index>(types.size());
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(graph.part_types.size()), n_types + 1);
  for (std::size_t p = 0; p < graph.part_types.size(); ++p) {
    const auto it = std::find(types.begin(), types.end(), graph.part_types[p]);
    f(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(it - types.begin())) = 1.0;
  }
  return f;
}

std::vector<std::string> grace_edge_feature_names() {
  std::vector<std::string> names = surface_edge_feature_names();
  names.push_back("same_part");
  return names;
}

GraceGraph make_grace_graph(const AssemblyGraph& graph) {
  GraceGraph g;
  for (const auto& p : graph.parts) {
    g.part_ids.push_back(p.id);
    g.part_types.push_back(p.type);
  }
  g.surface_features = surface_features(graph);
  for (const SurfaceNode& s : graph.surfaces) g.surface_part.push_back(s.part);
  g.part_features = part_features(graph);

  const Eigen::MatrixXd between = surface_edge_features(graph);
  const auto n_between = static_cast<Eigen::Index>(graph.surface_edges.size());
  const auto n_within = static_cast<Eigen::Index>(graph.same_part_edges.size());
  const auto cols = static_cast<Eigen::Index>(grace_edge_feature_names().size());
  g.surface_edges.resize(2 * (n_between + n_within), 2);
  g.edge_features = Eigen::MatrixXd::Zero(2 * (n_between + n_within), cols);
  Eigen::Index e = 0;
  auto add_both_ways = [&](int a, int b, const Eigen::RowVectorXd& features) {
    g.surface_edges.row(e) << a, b;
    g.edge_features.row(e++) = features;
    g.surface_edges.row(e) << b, a;
    g.edge_features.row(e++) = features;
  };
  for (Eigen::Index i = 0; i < n_between; ++i) {
    Eigen::RowVectorXd f = Eigen::RowVectorXd::Zero(cols);
    f.head(between.cols()) = between.row(i);
    add_both_ways(graph.surface_edges[static_cast<std::size_t>(i)].a, graph.surface_edges[static_cast<std::size_t>(i)].b, f);
  }
  for (const auto& [a, b] : graph.same_part_edges) {
    // Within a part: the distance between centroids stands for both distances.
    const double d = (graph.surfaces[a].centroid_mm - graph.surfaces[b].centroid_mm).norm();
    Eigen::RowVectorXd f = Eigen::RowVectorXd::Zero(cols);
    f << d, d, 0.0, 0.0, graph.surfaces[a].normal.dot(graph.surfaces[b].normal), 1.0;
    add_both_ways(a, b, f);
  }
  return g;
}

FeatureNormalisation fit_normalisation(const std::vector<GraceGraph>& graphs) {
  std::vector<Eigen::MatrixXd> surfaces, parts, edges;
  for (const auto& g : graphs) {
    surfaces.push_back(g.surface_features);
    parts.push_back(g.part_features);
    edges.push_back(g.edge_features);
  }
  FeatureNormalisation n;
  fit(surfaces, continuous(surface_feature_names()), n.surface_mean, n.surface_std);
  fit(parts, continuous(part_feature_names()), n.part_mean, n.part_std);
  fit(edges, continuous(grace_edge_feature_names()), n.edge_mean, n.edge_std);
  return n;
}

GraceGraph normalised(const GraceGraph& graph, const FeatureNormalisation& n) {
  GraceGraph g = graph;
  g.surface_features = ((g.surface_features.rowwise() - n.surface_mean).array().rowwise() / n.surface_std.array()).matrix();
  g.part_features = ((g.part_features.rowwise() - n.part_mean).array().rowwise() / n.part_std.array()).matrix();
  g.edge_features = ((g.edge_features.rowwise() - n.edge_mean).array().rowwise() / n.edge_std.array()).matrix();
  return g;
}

nlohmann::json normalisation_to_json(const FeatureNormalisation& n) {
  return {{"surface", {{"mean", row(n.surface_mean)}, {"std", row(n.surface_std)}}},
          {"part", {{"mean", row(n.part_mean)}, {"std", row(n.part_std)}}},
          {"edge", {{"mean", row(n.edge_mean)}, {"std", row(n.edge_std)}}}};
}

FeatureNormalisation normalisation_from_json(const nlohmann::json& doc) {
  FeatureNormalisation n;
  n.surface_mean = row(doc.at("surface").at("mean"));
  n.surface_std = row(doc.at("surface").at("std"));
  n.part_mean = row(doc.at("part").at("mean"));
  n.part_std = row(doc.at("part").at("std"));
  n.edge_mean = row(doc.at("edge").at("mean"));
  n.edge_std = row(doc.at("edge").at("std"));
  // Models made before catalogs standardised their one-hot type columns too, by mean 0 and std 1:
  // those trailing entries change nothing and are dropped.
  const auto drop_type_columns = [](Eigen::RowVectorXd& mean, Eigen::RowVectorXd& std, Eigen::Index columns) {
    if (mean.size() <= columns || std.size() != mean.size()) return;
    const Eigen::Index tail = mean.size() - columns;
    if ((mean.tail(tail).array() == 0.0).all() && (std.tail(tail).array() == 1.0).all()) {
      mean.conservativeResize(columns);
      std.conservativeResize(columns);
    }
  };
  drop_type_columns(n.surface_mean, n.surface_std, static_cast<Eigen::Index>(surface_feature_names().size()));
  drop_type_columns(n.part_mean, n.part_std, static_cast<Eigen::Index>(part_feature_names().size()));
  // One finite mean and one positive standard deviation per feature column, else the features
  // would be standardised against garbage (or read past the vectors).
  const auto check = [](const Eigen::RowVectorXd& mean, const Eigen::RowVectorXd& std, std::size_t columns, const char* kind) {
    if (static_cast<std::size_t>(mean.size()) != columns || static_cast<std::size_t>(std.size()) != columns) {
      throw std::invalid_argument(std::string(kind) + ": expected " + std::to_string(columns) + " means and standard deviations");
    }
    if (!mean.allFinite() || !std.allFinite() || (std.array() <= 0.0).any()) {
      throw std::invalid_argument(std::string(kind) + ": means must be finite and standard deviations positive");
    }
  };
  check(n.surface_mean, n.surface_std, surface_feature_names().size(), "surface");
  check(n.part_mean, n.part_std, part_feature_names().size(), "part");
  check(n.edge_mean, n.edge_std, grace_edge_feature_names().size(), "edge");
  return n;
}

GraceGraph grace_graph_of_assembly(const geometry::Assembly& assembly, geometry::SegmentedMeshCache& cache) {
  return make_grace_graph(build_assembly_graph(geometry::derive_assembly_geometry(assembly, cache)));
}

}  // namespace feasiflow::graph
