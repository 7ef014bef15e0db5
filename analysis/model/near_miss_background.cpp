#include "analysis/model/near_miss_background.h"

#include <algorithm>

#include "samples/dataset/perturbed_designs.h"

namespace feasiflow::analysis {

Eigen::MatrixXd near_miss_embeddings(const graph::GraceModel& encoder, const std::vector<const geometry::Assembly*>& designs, int variants,
                                     double touch_tolerance_mm, const geometry::GeometryOptions& geometry) {
  return std::move(near_miss_embeddings(std::vector<const graph::GraceModel*>{&encoder}, designs, variants, touch_tolerance_mm, geometry).front());
}

std::vector<Eigen::MatrixXd> near_miss_embeddings(const std::vector<const graph::GraceModel*>& encoders,
                                                  const std::vector<const geometry::Assembly*>& designs, int variants, double touch_tolerance_mm,
                                                  const geometry::GeometryOptions& geometry) {
  samples::PerturbationOptions perturbation;
  perturbation.variants = variants;
  perturbation.touch_tolerance_mm = touch_tolerance_mm;
  perturbation.geometry = geometry;
  // groups[e]: encoder e's embeddings of each group's near-misses; only one group's graphs are held
  // at a time, which bounds the memory at the paper's size.
  std::vector<std::vector<Eigen::MatrixXd>> groups(encoders.size());
  Eigen::Index rows = 0;
  for (std::size_t begin = 0; begin < designs.size(); begin += graph::kEmbeddingBatchDesigns) {
    const std::size_t end = std::min(designs.size(), begin + graph::kEmbeddingBatchDesigns);
    const std::vector<const geometry::Assembly*> group(designs.begin() + static_cast<std::ptrdiff_t>(begin),
                                                       designs.begin() + static_cast<std::ptrdiff_t>(end));
    const std::vector<graph::GraceGraph> graphs = samples::perturbed_designs(group, perturbation);
    if (graphs.empty()) continue;
    for (std::size_t e = 0; e < encoders.size(); ++e) groups[e].push_back(encoders[e]->embed(graphs));
    rows += static_cast<Eigen::Index>(graphs.size());
  }
  std::vector<Eigen::MatrixXd> out;
  for (std::size_t e = 0; e < encoders.size(); ++e) {
    Eigen::MatrixXd embeddings(rows, encoders[e]->embedding_dim());
    Eigen::Index at = 0;
    for (const Eigen::MatrixXd& g : groups[e]) {
      embeddings.middleRows(at, g.rows()) = g;
      at += g.rows();
    }
    out.push_back(std::move(embeddings));
  }
  return out;
}

}  // namespace feasiflow::analysis
