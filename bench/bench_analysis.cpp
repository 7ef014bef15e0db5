// Benchmark: counterfactuals and diagnosis on the infeasible test assemblies of a data set.
//  - the fraction for which a planner-verified counterfactual is found by the gradient search and
//    by the random baseline with the same budget (planner runs, moves, total displacement; its
//    rate is the mean over several seeds, one draw being noisy), the median total displacement of
//    the verified ones, and the time per assembly;
//  - diagnosis: how often the part the gradient map blames most is one the planner names in its
//    blocking reasons (the blocked part or the parts involved), against the rate of a part drawn
//    at random.
// Usage: bench_analysis [MODEL DATA [MAX_ASSEMBLIES]]   (default: samples/model on a data set of
// 200 + 100 designs generated here, at most 40 assemblies)
#include <algorithm>
#include <cstdio>
#include <string>

#include "analysis/counterfactual.h"
#include "analysis/diagnosis.h"
#include "analysis/gradient_map.h"
#include "graph/grace_model.h"
#include "samples/generator/dataset_generation.h"
#include "samples/generator/dataset_reading.h"

namespace {

using namespace feasiflow;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  graph::configure_process_for_torch();
  const std::filesystem::path model_folder = argc > 2 ? argv[1] : FEASIFLOW_SOURCE_DIR "/samples/model";
  std::filesystem::path data;
  if (argc > 2) {
    data = argv[2];
  } else {
    data = std::filesystem::temp_directory_path() / "feasiflow-bench-analysis";
    samples::DatasetOptions options;
    options.counts = {200, 100};
    options.seed = 5;
    samples::generate_dataset(options, data);
  }
  const std::size_t max_assemblies = argc > 3 ? std::stoul(argv[3]) : 40;
  const analysis::FeasibilityModel model = analysis::FeasibilityModel::load(model_folder);
  std::vector<samples::LoadedAssembly> infeasible;
  for (auto& a : samples::load_assemblies(data, "test", false)) {
    if (a.row.feasible == "false" && infeasible.size() < max_assemblies) infeasible.push_back(std::move(a));
  }
  std::printf("model %s, %zu infeasible test assemblies of %s\n", model_folder.c_str(), infeasible.size(), data.c_str());

  geometry::SegmentedMeshCache cache;
  constexpr int random_seeds = 5;
  int verified[2] = {0, 0}, agree = 0, diagnosed = 0;
  double chance = 0.0;
  std::vector<double> displacement[2], seconds[2];
  for (const auto& a : infeasible) {
    for (int run = 0; run <= random_seeds; ++run) {
      analysis::CounterfactualOptions options;
      options.seed = static_cast<std::uint64_t>(run);
      const int method = run == 0 ? 0 : 1;
      const analysis::Counterfactual c = method == 0 ? analysis::search_counterfactual(model, a.assembly, cache, options)
                                                     : analysis::random_counterfactual(model, a.assembly, cache, options);
      seconds[method].push_back(c.seconds);
      if (c.verified) {
        ++verified[method];
        displacement[method].push_back(c.total_mm);
      }
    }
    const auto reasons = analysis::blocking_reasons(a.assembly.label->reasons);
    if (!reasons.empty()) {
      const analysis::Diagnosis d = analysis::diagnose(analysis::gradient_map(model, a.assembly, cache, {false, 0.5}), reasons);
      agree += d.agree;
      chance += static_cast<double>(d.named.size()) / static_cast<double>(a.assembly.parts.size());
      ++diagnosed;
    }
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, infeasible.size()));
  std::printf("| search | verified counterfactuals | median displacement | time per assembly |\n| --- | --- | --- | --- |\n");
  const std::string names[2] = {"gradient-guided", "random moves, same budget (mean of " + std::to_string(random_seeds) + " seeds)"};
  for (int m = 0; m < 2; ++m) {
    const double found = m == 0 ? verified[0] : static_cast<double>(verified[1]) / random_seeds;
    std::printf("| %s | %.1f of %zu (%.0f %%) | %.0f mm | %.2f s |\n", names[m].c_str(), found, infeasible.size(), 100.0 * found / n,
                median(displacement[m]), median(seconds[m]));
  }
  std::printf("diagnosis: the most blamed part is named by the planner in %d of %d designs (%.0f %%; a random part: %.0f %%)\n", agree,
              diagnosed, diagnosed ? 100.0 * agree / diagnosed : 0.0, diagnosed ? 100.0 * chance / diagnosed : 0.0);
  return 0;
}
