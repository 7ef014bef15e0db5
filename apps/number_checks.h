// Number checks for CLI options: a value outside its range, or text that is not a number of the
// option's kind, is refused with a message a person reads ("--budget: must be a whole number ≥ 1,
// not 0"), never CLI11's range with 309 digits. A whole number is decimal digits only (no sign
// unless negatives are allowed, no hex, no trailing text) and fits the option's type.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <limits>

namespace feasiflow::apps {

// Whole numbers from min to max (max defaults to the largest the option's type holds).
CLI::Validator whole_number(std::int64_t min, std::int64_t max = std::numeric_limits<std::int64_t>::max());
// Whole numbers that an int option holds, from min.
CLI::Validator whole_int(std::int64_t min, std::int64_t max = std::numeric_limits<int>::max());
// Finite real numbers in [min, max]; above_min: min itself excluded.
CLI::Validator real_number(double min, double max = std::numeric_limits<double>::max(), bool above_min = false);
// Finite real numbers above 0.
CLI::Validator positive_real();

}  // namespace feasiflow::apps
