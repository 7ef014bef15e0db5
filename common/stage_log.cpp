#include "common/stage_log.h"

#include <spdlog/spdlog.h>

namespace feasiflow::common {

StageLog::StageLog(std::string stage, double minimum_ms)
    : stage_(std::move(stage)), minimum_ms_(minimum_ms), start_(std::chrono::steady_clock::now()) {}

StageLog::~StageLog() {
  if (!spdlog::should_log(spdlog::level::debug)) return;
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
  if (ms < minimum_ms_) return;
  spdlog::debug("{}{} ({:.0f} ms)", stage_, result_.empty() ? "" : ": " + result_, ms);
}

}  // namespace feasiflow::common
