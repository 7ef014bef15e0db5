// Fuzzes the near-miss ratio of a feasibility model (near_miss_ratio.json, read as
// FeasibilityModel::load reads it): the input is the file. A file it accepts must score and give
// the gradient of a vector of its dimension.
#include "analysis/model/gaussian_likelihood_ratio.h"
#include "common/json_file.h"
#include "fuzz_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace feasiflow;
  fuzz::load_file("model/near_miss_ratio.json", fuzz::as_text(data, size), [](const std::filesystem::path& file) {
    const analysis::GaussianLikelihoodRatio ratio =
        analysis::GaussianLikelihoodRatio::from_json(common::read_json_file(file, "the near-miss ratio of a feasibility model"), file.string());
    const Eigen::MatrixXd x = Eigen::MatrixXd::Zero(1, ratio.dimension());
    ratio.score(x);
    ratio.gradient(x);
  });
  return 0;
}
