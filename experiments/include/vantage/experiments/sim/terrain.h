#pragma once
// Terrain height field h(x, y) of a simulated world.
//
//   h(x, y) = base_height
//           + amplitude * sqrt(2 / K) * sum_k sin(w_k . (x, y) + phi_k)        (rough only)
//           + sum_j H_j * exp(-|(x, y) - c_j|^2 / (2 R_j^2))                    (hills)
//
// The K sinusoids have seeded directions (uniform in [0, pi)), phases (uniform in [0, 2 pi))
// and wavelengths (uniform in [0.5, 1.5] * wavelength), so `amplitude` is the RMS height of the
// rough part (each sin has variance 1/2). Hills are explicit Gaussian bumps (used for hand-made
// occlusion cases). The gradient is analytic.
//
//   TerrainOptions o;  o.kind = TerrainKind::kRough;  o.amplitude = 0.15;
//   StatusOr<HeightField> h = HeightField::Create(o, /*seed=*/7);
//   double z = h->Height(1.0, 2.0);

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "vantage/common/enum_names.h"
#include "vantage/common/options.h"
#include "vantage/common/status.h"

namespace vantage::sim {

enum class TerrainKind { kFlat, kRough };
// The names world files give it (vantage/common/enum_names.h).
constexpr std::array<EnumName<TerrainKind>, 2> EnumNames(TerrainKind) {
  return {{{TerrainKind::kFlat, "flat"}, {TerrainKind::kRough, "rough"}}};
}

struct Hill {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // [m]
  double height = 1.0;                               // [m], may be negative (a dip)
  double radius = 1.0;                               // Gaussian sigma [m], > 0
};

struct TerrainOptions {
  TerrainKind kind = TerrainKind::kFlat;
  double base_height = 0.0;  // [m]
  // Rough terrain only: RMS height of the sinusoid sum [m]. 0.1 m: the bumpiness of a field a
  // small wheeled robot still drives over.
  double amplitude = 0.1;
  // Rough terrain only: mean wavelength [m]; 8 m gives RMS slopes of ~ 2 pi A / lambda ~ 4-5°
  // (base pitch/roll swings of a few degrees, the paper's motivation for a stabilised gimbal).
  double wavelength = 8.0;
  // Rough terrain only: number of sinusoids; 6 breaks visible periodicity yet stays cheap.
  int components = 6;
  std::vector<Hill> hills;

  // The keys of the world file's terrain block (type, base_height, ...; the hills are its
  // list); IsValid checks the same declarations.
  static const OptionSchema<TerrainOptions>& Schema();
  bool IsValid(std::string* error) const { return Schema().Check(*this, error); }
};

class HeightField {
 public:
  HeightField() = default;  // flat at height 0
  static StatusOr<HeightField> Create(const TerrainOptions& options, std::uint64_t seed);

  double Height(double x, double y) const;
  // (dh/dx, dh/dy).
  Eigen::Vector2d Gradient(double x, double y) const;
  // Upward unit normal (-h_x, -h_y, 1) / norm.
  Eigen::Vector3d Normal(double x, double y) const;
  // Height(x, y), with Normal(x, y) in *normal, at the cost of about one of them.
  double HeightAndNormal(double x, double y, Eigen::Vector3d* normal) const;
  const TerrainOptions& options() const { return options_; }
  // Global bounds used by the occlusion march: h in [MinHeight, MaxHeight] everywhere and
  // |grad h| <= MaxSlope (sum of the components' bounds: A_k |k| per sinusoid,
  // |H| / (R sqrt(e)) per Gaussian hill).
  double MinHeight() const { return min_height_; }
  double MaxHeight() const { return max_height_; }
  double MaxSlope() const { return max_slope_; }

 private:
  struct Wave {
    Eigen::Vector2d k;  // wave vector [rad/m]
    double phase;
  };
  TerrainOptions options_;
  double wave_scale_ = 0.0;  // amplitude * sqrt(2 / K)
  double min_height_ = 0.0, max_height_ = 0.0, max_slope_ = 0.0;
  std::vector<Wave> waves_;
};

}  // namespace vantage::sim
