// Colours readable by colour-blind readers: the Okabe–Ito palette for classes and part types,
// viridis for magnitudes, and a blue–white–orange diverging map for signed values.
#pragma once

#include "reports/image.h"

namespace feasiflow::reports {

// Okabe–Ito, in order: blue, orange, bluish green, vermillion, sky blue, reddish purple, yellow, black.
Colour palette(int index);
constexpr int kFeasibleColour = 0;    // blue
constexpr int kInfeasibleColour = 3;  // vermillion

// t in [0, 1] → viridis.
Colour viridis(double t);
// t in [−1, 1] → blue (−1), white (0), orange (+1).
Colour diverging(double t);

}  // namespace feasiflow::reports
