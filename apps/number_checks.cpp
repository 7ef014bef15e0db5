#include "apps/number_checks.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <system_error>

namespace feasiflow::apps {

namespace {

// "a whole number ≥ 1", "a whole number from 1 to 12": the upper end only where it is a real limit
// of the option, not the largest value its type holds.
std::string range_text(const std::string& kind, const std::string& min, const std::string& max, bool above_min, bool max_is_real) {
  if (max_is_real) return fmt::format("{} from {} to {}", kind, min, max);
  return fmt::format("{} {} {}", kind, above_min ? ">" : "≥", min);
}

}  // namespace

CLI::Validator whole_number(std::int64_t min, std::int64_t max) {
  const bool max_is_real = max != std::numeric_limits<std::int64_t>::max() && max != std::numeric_limits<int>::max();
  const std::string description = range_text("a whole number", std::to_string(min), std::to_string(max), false, max_is_real);
  return CLI::Validator(
      [min, max, description](std::string& text) -> std::string {
        const std::size_t sign = min < 0 && !text.empty() && text[0] == '-' ? 1 : 0;
        const bool digits = text.size() > sign && text.find_first_not_of("0123456789", sign) == std::string::npos;
        std::int64_t value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (!digits || end != text.data() + text.size()) return fmt::format("must be {}, not {}", description, text);
        if (error == std::errc::result_out_of_range || value > max) return fmt::format("{} is too large (at most {})", text, max);
        if (error != std::errc() || value < min) return fmt::format("must be {}, not {}", description, text);
        return {};
      },
      description);
}

CLI::Validator whole_int(std::int64_t min, std::int64_t max) { return whole_number(min, max); }

CLI::Validator real_number(double min, double max, bool above_min) {
  const bool max_is_real = max != std::numeric_limits<double>::max();
  const std::string description =
      range_text("a number", fmt::format("{}", min), fmt::format("{}", max), above_min, max_is_real);
  return CLI::Validator(
      [min, max, above_min, description](std::string& text) -> std::string {
        double value = 0.0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        const bool parsed = !text.empty() && error == std::errc() && end == text.data() + text.size();
        if (parsed && !std::isfinite(value)) return text + " is not a finite number";
        if (!parsed || value > max || (above_min ? value <= min : value < min)) return fmt::format("must be {}, not {}", description, text);
        return {};
      },
      description);
}

CLI::Validator positive_real() { return real_number(0.0, std::numeric_limits<double>::max(), true); }

}  // namespace feasiflow::apps
