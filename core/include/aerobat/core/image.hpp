#pragma once
/// \file image.hpp
/// 8-bit grayscale image owned as one contiguous buffer. Mapping and estimation wrap it as a
/// cv::Mat without copying: cv::Mat(img.height, img.width, CV_8UC1, img.data(), img.stride).
/// Kept free of OpenCV so core depends on Eigen only.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace aerobat::core {

struct ImageU8 {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< row-major, stride == width

  ImageU8() = default;
  ImageU8(int w, int h, std::uint8_t fill = 0)
      : width(w), height(h), pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), fill) {}

  [[nodiscard]] std::size_t stride() const noexcept { return static_cast<std::size_t>(width); }
  [[nodiscard]] std::uint8_t* data() noexcept { return pixels.data(); }
  [[nodiscard]] const std::uint8_t* data() const noexcept { return pixels.data(); }
  std::uint8_t& at(int row, int col) noexcept { return pixels[static_cast<std::size_t>(row) * stride() + static_cast<std::size_t>(col)]; }
  [[nodiscard]] std::uint8_t at(int row, int col) const noexcept {
    return pixels[static_cast<std::size_t>(row) * stride() + static_cast<std::size_t>(col)];
  }
  [[nodiscard]] bool empty() const noexcept { return pixels.empty(); }
};

}  // namespace aerobat::core
