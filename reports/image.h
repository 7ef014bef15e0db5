// Image: an 8-bit RGB raster, row-major from the top-left, the reports' exchange type (keeps OpenCV
// and OpenGL types out of the headers). write_png writes one atomically.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace feasiflow::reports {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // width · height · 3
};

struct Colour {
  std::uint8_t r = 0, g = 0, b = 0;
};

void write_png(const Image& image, const std::filesystem::path& file);
// Reads a PNG (or any format OpenCV decodes); throws InputError when it cannot.
Image read_png(const std::filesystem::path& file);

// Images side by side (heights padded with white to the tallest).
Image side_by_side(const std::vector<Image>& images);

}  // namespace feasiflow::reports
