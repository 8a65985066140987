#pragma once
// Internal: a uniform grid over the image holding keypoint indices, for the fixed-radius
// window queries of projection search (ORB-SLAM2 Frame::AssignFeaturesToGrid and
// Frame::GetFeaturesInArea; FRAME_GRID_COLS 64 × FRAME_GRID_ROWS 48 in Frame.h).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace vantage::slam_internal {

class FeatureGrid {
 public:
  static constexpr int kCols = 64;  // FRAME_GRID_COLS
  static constexpr int kRows = 48;  // FRAME_GRID_ROWS

  FeatureGrid() = default;
  // pixels[i], octaves[i]: keypoint i. Keypoints outside [0, width) × [0, height) are not
  // indexed (ORB-SLAM2 PosInGrid drops them too).
  void Build(int width, int height, const std::vector<Eigen::Vector2d>& pixels,
             const std::vector<int>& octaves) {
    width_ = width;
    height_ = height;
    cell_w_ = static_cast<double>(width) / kCols;
    cell_h_ = static_cast<double>(height) / kRows;
    octaves_ = octaves;
    pixels_ = pixels;
    for (auto& c : cells_) c.clear();
    for (int i = 0; i < static_cast<int>(pixels.size()); ++i) {
      const int cx = static_cast<int>(std::floor(pixels[i].x() / cell_w_));
      const int cy = static_cast<int>(std::floor(pixels[i].y() / cell_h_));
      if (cx < 0 || cy < 0 || cx >= kCols || cy >= kRows) continue;
      cells_[cy * kCols + cx].push_back(i);
    }
  }

  // Keypoints with |u − x| < r, |v − y| < r and min_level <= octave <= max_level (a bound
  // < 0 is not checked), in ascending index order (deterministic).
  void FeaturesInArea(double x, double y, double r, int min_level, int max_level,
                      std::vector<int>* out) const {
    out->clear();
    const int x0 = std::max(0, static_cast<int>(std::floor((x - r) / cell_w_)));
    const int x1 = std::min(kCols - 1, static_cast<int>(std::floor((x + r) / cell_w_)));
    const int y0 = std::max(0, static_cast<int>(std::floor((y - r) / cell_h_)));
    const int y1 = std::min(kRows - 1, static_cast<int>(std::floor((y + r) / cell_h_)));
    if (x0 > x1 || y0 > y1) return;
    for (int cy = y0; cy <= y1; ++cy) {
      for (int cx = x0; cx <= x1; ++cx) {
        for (int i : cells_[cy * kCols + cx]) {
          const int o = octaves_[i];
          if (min_level >= 0 && o < min_level) continue;
          if (max_level >= 0 && o > max_level) continue;
          if (std::abs(pixels_[i].x() - x) < r && std::abs(pixels_[i].y() - y) < r) {
            out->push_back(i);
          }
        }
      }
    }
    std::sort(out->begin(), out->end());
  }

 private:
  int width_ = 0;
  int height_ = 0;
  double cell_w_ = 1.0;
  double cell_h_ = 1.0;
  std::vector<int> octaves_;
  std::vector<Eigen::Vector2d> pixels_;
  std::vector<std::vector<int>> cells_ = std::vector<std::vector<int>>(kCols * kRows);
};

}  // namespace vantage::slam_internal
