// AssemblyGraph: the heterogeneous graph of an assembly (docs/reference/grace-original.md, built from geometry):
// surface nodes, part nodes, surface–surface edges between parts (distance, contact), edges between
// the surfaces of one part, and surface→part membership edges.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "geometry/assembly_geometry.h"

namespace feasiflow::graph {

struct PartNode {
  std::string id;
  std::string type;                 // catalog type as assembly.json names it, empty when none
  Eigen::Vector3d extents_mm;       // part-frame bounding box, largest first
  double volume_mm3 = 0.0;
  double area_mm2 = 0.0;
  Eigen::Vector3d position_mm;      // world position of the part frame's origin
  std::vector<int> surfaces;        // its surface nodes
};

struct SurfaceNode {
  int part = -1;                    // membership edge: this surface → parts[part]
  bool curved = false;              // a curved patch (normal and extents those of its mean plane)
  double area_mm2 = 0.0;
  Eigen::Vector2d extents_mm;       // in-plane bounding rectangle, longer side first
  Eigen::Vector3d normal_in_part;   // unit outward normal in the part frame
  Eigen::Vector3d normal;           // unit outward normal in the world frame
  Eigen::Vector3d centroid_mm;      // world frame
};

// An undirected surface–surface edge between surfaces of different parts (a < b).
struct SurfaceEdge {
  int a = -1, b = -1;
  double min_distance_mm = 0.0;
  double mean_distance_mm = 0.0;
  bool contact = false;
  double contact_gap_mm = 0.0;      // 0 when no contact
  double contact_area_mm2 = 0.0;    // 0 when no contact
  double normal_alignment = 0.0;    // normal_a · normal_b (−1: facing each other)
};

struct AssemblyGraph {
  std::string name;
  std::vector<PartNode> parts;
  std::vector<SurfaceNode> surfaces;
  std::vector<SurfaceEdge> surface_edges;            // between parts
  std::vector<std::pair<int, int>> same_part_edges;  // all pairs of surfaces of one part, a < b
};

// Builds the graph from derived geometry: one surface–surface edge for every pair of surfaces
// within the distance radius or in contact.
AssemblyGraph build_assembly_graph(const geometry::AssemblyGeometry& geometry);

// Feature matrices (one row per node or edge, columns as named by the *_feature_names functions):
// purely geometric, so meshes from anywhere work. Part types are not among them: they are names,
// made one-hot by the encoder against the catalog it was trained with (grace_features.h).
Eigen::MatrixXd part_features(const AssemblyGraph& graph);
Eigen::MatrixXd surface_features(const AssemblyGraph& graph);
Eigen::MatrixXd surface_edge_features(const AssemblyGraph& graph);
std::vector<std::string> part_feature_names();
std::vector<std::string> surface_feature_names();
std::vector<std::string> surface_edge_feature_names();

}  // namespace feasiflow::graph
