// GraceGraph: the GRACE network's input built from an AssemblyGraph — node and edge feature
// matrices and index lists, without the "placed" flags (those depend on the assembly state).
// FeatureNormalisation: per-column mean and standard deviation from a training set.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "graph/assembly_graph.h"

namespace feasiflow::graph {

struct GraceGraph {
  std::vector<std::string> part_ids;
  Eigen::MatrixXd surface_features;  // #S × grace_surface_feature_names().size()
  Eigen::MatrixXd part_features;     // #P × grace_part_feature_names().size() (no placed flag)
  // Directed surface–surface edges (each undirected edge both ways): between parts and within one
  // part. #E × 2 (source, target) and #E × grace_edge_feature_names().size().
  Eigen::MatrixX2i surface_edges;
  Eigen::MatrixXd edge_features;
  std::vector<int> surface_part;     // membership: surface i → part surface_part[i]
};

std::vector<std::string> grace_surface_feature_names();
std::vector<std::string> grace_part_feature_names();
std::vector<std::string> grace_edge_feature_names();

GraceGraph make_grace_graph(const AssemblyGraph& graph);
// The whole way from a design: geometry (meshes and options through the cache), graph, GRACE input.
GraceGraph grace_graph_of_assembly(const geometry::Assembly& assembly, geometry::SegmentedMeshCache& cache);

// Columns that are normalised (continuous ones); one-hot and flag columns keep mean 0, std 1.
struct FeatureNormalisation {
  Eigen::RowVectorXd surface_mean, surface_std, part_mean, part_std, edge_mean, edge_std;
};

// Mean and standard deviation of each continuous column over every node and edge of graphs.
FeatureNormalisation fit_normalisation(const std::vector<GraceGraph>& graphs);
// Returns graph with every feature column standardised.
GraceGraph normalised(const GraceGraph& graph, const FeatureNormalisation& normalisation);

nlohmann::json normalisation_to_json(const FeatureNormalisation& n);
FeatureNormalisation normalisation_from_json(const nlohmann::json& doc);

}  // namespace feasiflow::graph
