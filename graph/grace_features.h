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
  std::vector<std::string> part_types;  // each part's catalog type ("" none); one-hot in the encoder
  Eigen::MatrixXd surface_features;  // #S × surface_feature_names().size(): geometry only
  Eigen::MatrixXd part_features;     // #P × part_feature_names().size(): geometry only
  // Directed surface–surface edges (each undirected edge both ways): between parts and within one
  // part. #E × 2 (source, target) and #E × grace_edge_feature_names().size().
  Eigen::MatrixX2i surface_edges;
  Eigen::MatrixXd edge_features;
  std::vector<int> surface_part;     // membership: surface i → part surface_part[i]
};

// The encoder's input columns for a catalog's type names: the geometric features, then one-hot
// "type_<name>" per type and "type_unknown" (the surface's part's type, or the part's). Part inputs
// end with the "placed" flag of the sequencing state, not named here.
std::vector<std::string> grace_surface_feature_names(const std::vector<std::string>& types);
std::vector<std::string> grace_part_feature_names(const std::vector<std::string>& types);
std::vector<std::string> grace_edge_feature_names();
// The type names a list of encoder columns was made with (the inverse of the two above).
std::vector<std::string> part_types_of_feature_names(const std::vector<std::string>& names);
// One row per part of graph: its type one-hot against types [#P × (types.size() + 1)], the last
// column for a type not among them.
Eigen::MatrixXd part_type_one_hot(const GraceGraph& graph, const std::vector<std::string>& types);

GraceGraph make_grace_graph(const AssemblyGraph& graph);
// The whole way from a design: geometry (meshes and options through the cache), graph, GRACE input.
GraceGraph grace_graph_of_assembly(const geometry::Assembly& assembly, geometry::SegmentedMeshCache& cache);

// Per-column standardisation of the geometric features; edge flag columns keep mean 0, std 1.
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
