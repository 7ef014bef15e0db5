#include "reports/colours.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace feasiflow::reports {

namespace {

Colour mix(const Colour& a, const Colour& b, double t) {
  auto c = [t](std::uint8_t x, std::uint8_t y) { return static_cast<std::uint8_t>(std::lround(x + (y - x) * t)); };
  return {c(a.r, b.r), c(a.g, b.g), c(a.b, b.b)};
}

}  // namespace

Colour palette(int index) {
  static const std::array<Colour, 8> colours{{{0, 114, 178}, {230, 159, 0}, {0, 158, 115}, {213, 94, 0},
                                             {86, 180, 233}, {204, 121, 167}, {240, 228, 66}, {0, 0, 0}}};
  return colours[static_cast<std::size_t>(((index % 8) + 8) % 8)];
}

Colour viridis(double t) {
  // Viridis sampled at nine evenly spaced points, linearly interpolated.
  static const std::array<Colour, 9> stops{{{68, 1, 84}, {71, 44, 122}, {59, 81, 139}, {44, 113, 142}, {33, 144, 141},
                                           {39, 173, 129}, {92, 200, 99}, {170, 220, 50}, {253, 231, 37}}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * (stops.size() - 1);
  const auto i = std::min<std::size_t>(static_cast<std::size_t>(t), stops.size() - 2);
  return mix(stops[i], stops[i + 1], t - static_cast<double>(i));
}

Colour diverging(double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, -1.0, 1.0);
  const Colour blue{33, 102, 172}, white{247, 247, 247}, orange{230, 97, 1};
  return t < 0 ? mix(white, blue, -t) : mix(white, orange, t);
}

}  // namespace feasiflow::reports
