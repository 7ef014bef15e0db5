// Progress: a one-line progress counter on a terminal's stderr; silent when stderr is not a
// terminal or when logging is quieter than info (--quiet).
#pragma once

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "samples/dataset/dataset_reading.h"

namespace feasiflow::apps {

class Progress {
 public:
  Progress(std::string label, std::size_t total)
      : label_(std::move(label)),
        total_(total),
        shown_(isatty(fileno(stderr)) && spdlog::get_level() <= spdlog::level::info) {}
  ~Progress() {
    if (shown_ && done_ > 0) std::fprintf(stderr, "\n");
  }
  void step() {
    ++done_;
    if (shown_) std::fprintf(stderr, "\r%s %zu/%zu", label_.c_str(), done_, total_);
  }

 private:
  std::string label_;
  std::size_t total_;
  std::size_t done_ = 0;
  bool shown_;
};

// A data set split (all splits when split is empty), with a progress counter on a terminal.
inline std::vector<samples::LoadedAssembly> load_split(const std::string& data, const std::string& split, bool feasible_only,
                                                        const geometry::GeometryOptions& options = {}) {
  std::unique_ptr<Progress> progress;
  return samples::load_assemblies(
      data, split, feasible_only,
      [&](std::size_t, std::size_t total) {
        if (!progress) progress = std::make_unique<Progress>("loading " + (split.empty() ? std::string("assemblies") : split), total);
        progress->step();
      },
      options);
}

}  // namespace feasiflow::apps
