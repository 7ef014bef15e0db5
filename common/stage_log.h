// StageLog: the stage log that `--verbose` shows — one line per stage of work (reading and
// segmenting a mesh, contacts, the planner's search, embedding…) saying what it did and how long it
// took, at the log's debug level. Stages that run once per design or probe (contacts, a plan, a
// score) give a minimum duration, so that the thousands of quick derivations of a gradient map or a
// counterfactual search do not flood the log while the slow ones still show.
#pragma once

#include <chrono>
#include <string>

namespace feasiflow::common {

class StageLog {
 public:
  explicit StageLog(std::string stage, double minimum_ms = 0.0);
  ~StageLog();  // logs "<stage>[: <result>] (<ms> ms)" when it took minimum_ms or more

  static constexpr double kPerDesignMinimumMs = 50.0;  // the minimum for per-design stages
  StageLog(const StageLog&) = delete;
  StageLog& operator=(const StageLog&) = delete;

  // What the stage found, written on its line (e.g. "6 surfaces").
  void set_result(std::string result) { result_ = std::move(result); }

 private:
  std::string stage_, result_;
  double minimum_ms_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace feasiflow::common
