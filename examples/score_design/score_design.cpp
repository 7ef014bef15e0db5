// score_design MODEL ASSEMBLY...: scores assembly designs with a feasibility model through
// feasiflow's library API, as `feasiflow score` does: each design's meshes and poses become its
// geometry and GRACE graph, the model embeds and scores them, and a design is predicted feasible
// when its score ≥ δ (the score: log q, or the model's near-miss ratio). Prints one line per design; exit 0 when all are predicted feasible, 3 when any
// is not, 2 for bad input.
#include <feasiflow/analysis/model/feasibility_model.h>
#include <feasiflow/common/input_error.h>
#include <feasiflow/geometry/assembly.h>
#include <feasiflow/geometry/assembly_geometry.h>
#include <feasiflow/graph/grace_features.h>

#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  using namespace feasiflow;
  if (argc < 3) {
    std::fprintf(stderr, "usage: score_design MODEL ASSEMBLY...\n");
    return 2;
  }
  try {
    const analysis::FeasibilityModel model = analysis::FeasibilityModel::load(argv[1]);
    geometry::SegmentedMeshCache cache;  // meshes shared by several designs are read once
    std::vector<graph::GraceGraph> graphs;
    std::vector<std::string> names;
    for (int i = 2; i < argc; ++i) {
      const geometry::Assembly design = geometry::read_assembly(argv[i]);
      graphs.push_back(graph::grace_graph_of_assembly(design, cache));
      names.push_back(design.name);
    }
    const std::vector<analysis::FeasibilityScore> scores = model.score(graphs, names);
    bool all_feasible = true;
    for (std::size_t i = 0; i < scores.size(); ++i) {
      std::printf("%s %s %.6f delta %.6f %s\n", names[i].c_str(), model.near_miss_ratio ? "near_miss_ratio" : "log_q", scores[i].score,
                  model.delta, scores[i].feasible ? "feasible" : "infeasible");
      all_feasible = all_feasible && scores[i].feasible;
    }
    return all_feasible ? 0 : 3;
  } catch (const common::InputError& e) {
    std::fprintf(stderr, "score_design: %s\n", e.what());
    return 2;
  }
}
