// Gradient maps: ∂score/∂(input geometry) of a design — any scorer's score: log q, the near-miss
// ratio or an ensemble's (FeasibilityScorer::score_feature_gradient) — through the GRACE encoder down to the
// graph's continuous features, aggregated per surface, per contact (part pair) and per part; and
// ∂score/∂(part translation in the table plane), the features being functions of the part poses.
// A positive derivative says that increasing the quantity raises the score, i.e. makes the design
// look more like the feasible ones.
//
// Sensitivities are unit-free: Σ_features |∂score/∂f| · σ_f, the change of the score per one
// training-set standard deviation σ_f of each feature. The pose derivative chains the autograd
// gradient with the features' derivatives by central differences of the geometry (contacts and
// distances are computed by CGAL and FLANN, not by differentiable code): ∂f/∂t ≈ (f(t + h) −
// f(t − h)) / 2h over the edges present at both; each probe measures again only the distances of
// the part it moves (geometry::derive_moved_geometry).
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/model/feasibility_scorer.h"
#include "geometry/assembly.h"
#include "geometry/assembly_geometry.h"

namespace feasiflow::analysis {

struct FeatureDerivative {
  std::string feature;
  double per_unit = 0.0;  // ∂score/∂f (per mm, per mm², …)
  double per_std = 0.0;   // ∂score/∂f · σ_f
};

struct SurfaceAttribution {
  int surface = 0;  // index in the graph (surfaces grouped by part)
  int part = 0;
  double sensitivity = 0.0;
  std::vector<FeatureDerivative> features;  // its own surface features
};

// The surface–surface edges between two parts (or within one part, a == b), summed.
struct ContactAttribution {
  int part_a = 0, part_b = 0;
  bool in_contact = false;
  double sensitivity = 0.0;
  std::vector<FeatureDerivative> features;
};

struct PartAttribution {
  int part = 0;
  std::string id;
  // Its part features, its surfaces and its share (half) of the edges it takes part in.
  double sensitivity = 0.0;
  Eigen::Vector2d score_per_mm = Eigen::Vector2d::Zero();  // ∂score/∂(x, y) of its translation
};

struct GradientMap {
  FeasibilityScore score;
  ScoreKind score_kind = ScoreKind::log_q;
  std::string score_name;  // what the score is: "log q", "near-miss ratio", … (FeasibilityScorer::score_name)
  double delta = 0.0;
  std::vector<SurfaceAttribution> surfaces;
  std::vector<ContactAttribution> contacts;
  std::vector<PartAttribution> parts;
};

struct GradientMapOptions {
  bool translations = true;    // also ∂score/∂(part translation)
  double step_mm = 0.5;        // h of the central differences
};

GradientMap gradient_map(const FeasibilityScorer& model, const geometry::Assembly& assembly, geometry::SegmentedMeshCache& cache,
                         const GradientMapOptions& options = {});

// Part indices by decreasing sensitivity: the parts the map blames most first.
std::vector<int> parts_by_sensitivity(const GradientMap& map);

nlohmann::json to_json(const GradientMap& map);

}  // namespace feasiflow::analysis
