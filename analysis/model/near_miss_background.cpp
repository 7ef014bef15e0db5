#include "analysis/model/near_miss_background.h"

#include <algorithm>

#include "samples/dataset/perturbed_designs.h"

namespace feasiflow::analysis {

Eigen::MatrixXd near_miss_embeddings(const graph::GraceModel& encoder, const std::vector<const geometry::Assembly*>& designs, int variants,
                                     double touch_tolerance_mm, const geometry::GeometryOptions& geometry) {
  samples::PerturbationOptions perturbation;
  perturbation.variants = variants;
  perturbation.touch_tolerance_mm = touch_tolerance_mm;
  perturbation.geometry = geometry;
  std::vector<Eigen::MatrixXd> groups;
  Eigen::Index rows = 0;
  for (std::size_t begin = 0; begin < designs.size(); begin += graph::kEmbeddingBatchDesigns) {
    const std::size_t end = std::min(designs.size(), begin + graph::kEmbeddingBatchDesigns);
    const std::vector<const geometry::Assembly*> group(designs.begin() + static_cast<std::ptrdiff_t>(begin),
                                                       designs.begin() + static_cast<std::ptrdiff_t>(end));
    const std::vector<graph::GraceGraph> graphs = samples::perturbed_designs(group, perturbation);
    if (graphs.empty()) continue;
    groups.push_back(encoder.embed(graphs));
    rows += groups.back().rows();
  }
  Eigen::MatrixXd out(rows, groups.empty() ? 0 : groups.front().cols());
  Eigen::Index at = 0;
  for (const Eigen::MatrixXd& g : groups) {
    out.middleRows(at, g.rows()) = g;
    at += g.rows();
  }
  return out;
}

}  // namespace feasiflow::analysis
