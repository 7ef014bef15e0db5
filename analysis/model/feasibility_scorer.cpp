#include "analysis/model/feasibility_scorer.h"

#include "analysis/model/ensemble_model.h"
#include "analysis/model/feasibility_model.h"

namespace feasiflow::analysis {

std::unique_ptr<FeasibilityScorer> load_feasibility_scorer(const std::filesystem::path& folder) {
  if (EnsembleModel::is_ensemble(folder)) return std::make_unique<EnsembleModel>(EnsembleModel::load(folder));
  return std::make_unique<FeasibilityModel>(FeasibilityModel::load(folder));
}

}  // namespace feasiflow::analysis
