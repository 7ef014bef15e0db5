// readable_number: a number for people (text output and HTML pages); JSON keeps full precision.
#pragma once

#include <string>

namespace feasiflow::common {

// Input: any double and the decimals to show at an ordinary magnitude. Output: fixed notation
// ("248.00", "-15.57") when 10^-decimals ≤ |value| < 10^6 or value is 0, else three significant
// digits in scientific notation ("-2.08e+32", "3.10e-05"); "nan", "inf", "-inf" as such.
std::string readable_number(double value, int decimals = 2);

}  // namespace feasiflow::common
