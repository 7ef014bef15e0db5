#include "common/readable_number.h"

#include <fmt/format.h>

#include <cmath>

namespace feasiflow::common {

std::string readable_number(double value, int decimals) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  const double magnitude = std::abs(value);
  if (value == 0.0 || (magnitude < 1e6 && magnitude >= std::pow(10.0, -decimals))) return fmt::format("{:.{}f}", value, decimals);
  return fmt::format("{:.2e}", value);
}

}  // namespace feasiflow::common
