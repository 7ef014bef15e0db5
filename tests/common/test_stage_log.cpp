// The stage log: one debug line for a stage, with its result and time; nothing for a per-design
// stage quicker than its minimum, nothing below the debug level.
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <sstream>
#include <thread>

#include "common/stage_log.h"

namespace feasiflow {
namespace {

struct CapturedLog {
  std::ostringstream text;
  std::shared_ptr<spdlog::logger> previous = spdlog::default_logger();
  explicit CapturedLog(spdlog::level::level_enum level) {
    auto logger = std::make_shared<spdlog::logger>("captured", std::make_shared<spdlog::sinks::ostream_sink_mt>(text));
    logger->set_pattern("%l: %v");
    spdlog::set_default_logger(logger);
    spdlog::set_level(level);
  }
  ~CapturedLog() { spdlog::set_default_logger(previous); }
};

void slow_stage() {
  common::StageLog stage("mesh bar.obj: read and segmented", common::StageLog::kPerDesignMinimumMs);
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  stage.set_result("6 surfaces");
}

TEST(StageLog, ASlowStageIsOneDebugLineWithItsResultAndTime) {
  CapturedLog log(spdlog::level::debug);
  slow_stage();
  const std::string line = log.text.str();
  EXPECT_EQ(line.rfind("debug: mesh bar.obj: read and segmented: 6 surfaces (", 0), 0u) << line;
  EXPECT_NE(line.find(" ms)\n"), std::string::npos) << line;
  EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1);
}

TEST(StageLog, AQuickPerDesignStageAndTheInfoLevelStaySilent) {
  CapturedLog debug(spdlog::level::debug);
  { common::StageLog quick("contacts", common::StageLog::kPerDesignMinimumMs); }
  EXPECT_EQ(debug.text.str(), "");
  { common::StageLog always("model loaded"); }
  EXPECT_EQ(debug.text.str().rfind("debug: model loaded (", 0), 0u) << debug.text.str();
  CapturedLog info(spdlog::level::info);
  { common::StageLog always("model loaded"); }
  slow_stage();
  EXPECT_EQ(info.text.str(), "");
}

}  // namespace
}  // namespace feasiflow
