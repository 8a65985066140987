#include "vantage/experiments/sim/terrain.h"

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "random.h"

namespace vantage::sim {
namespace {
constexpr double kMinWavelengthFactor = 0.5;  // component wavelengths in [0.5, 1.5] * mean
constexpr double kMaxWavelengthFactor = 1.5;
constexpr int kMaxComponents = 64;  // cost guard: Height() is called per occlusion sample
}  // namespace

const OptionSchema<TerrainOptions>& TerrainOptions::Schema() {
  using O = TerrainOptions;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Add({.key = "type", .doc = "flat, or rough (a sum of sinusoids)"}, &O::kind)
          .Add({.key = "base_height", .unit = "m", .doc = "height of the ground plane"},
               &O::base_height)
          .Add({.key = "amplitude", .unit = "m", .doc = "RMS height (rough)", .lo = 0.0},
               &O::amplitude)
          .Add({.key = "wavelength", .unit = "m", .doc = "mean wavelength (rough)", .lo = 0.0,
                .lo_open = true},
               &O::wavelength)
          .Add({.key = "components", .doc = "number of sinusoids (rough)", .lo = 1,
                .hi = kMaxComponents},
               &O::components)
          .Require({"hills"}, "each hill needs a finite center and height and a radius > 0",
                   [](const O& o) {
                     for (const Hill& h : o.hills) {
                       if (!h.center.allFinite() || !std::isfinite(h.height) ||
                           !(h.radius > 0.0) || !std::isfinite(h.radius)) {
                         return false;
                       }
                     }
                     return true;
                   });
  return s;
}

StatusOr<HeightField> HeightField::Create(const TerrainOptions& options, std::uint64_t seed) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument("terrain: " + error);
  HeightField h;
  h.options_ = options;
  if (options.kind == TerrainKind::kRough && options.amplitude > 0.0) {
    std::mt19937_64 rng(internal::MixSeed(seed, internal::kTerrainStream));
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    h.wave_scale_ = options.amplitude * std::sqrt(2.0 / options.components);
    for (int k = 0; k < options.components; ++k) {
      const double direction = std::numbers::pi * unit(rng);
      const double lambda =
          options.wavelength *
          (kMinWavelengthFactor + (kMaxWavelengthFactor - kMinWavelengthFactor) * unit(rng));
      const double wavenumber = 2.0 * std::numbers::pi / lambda;
      const double phase = 2.0 * std::numbers::pi * unit(rng);
      h.waves_.push_back(
          {wavenumber * Eigen::Vector2d(std::cos(direction), std::sin(direction)), phase});
    }
  }
  h.min_height_ = h.max_height_ = options.base_height;
  const double wave_extent = h.wave_scale_ * static_cast<double>(h.waves_.size());
  h.min_height_ -= wave_extent;
  h.max_height_ += wave_extent;
  for (const Wave& w : h.waves_) h.max_slope_ += h.wave_scale_ * w.k.norm();
  for (const Hill& hill : options.hills) {
    (hill.height > 0.0 ? h.max_height_ : h.min_height_) += hill.height;
    // max |d/dr H exp(-r^2 / 2R^2)| = |H| / (R sqrt(e)) at r = R.
    h.max_slope_ += std::abs(hill.height) / (hill.radius * std::sqrt(M_E));
  }
  return h;
}

double HeightField::Height(double x, double y) const {
  double z = options_.base_height;
  for (const Wave& w : waves_) z += wave_scale_ * std::sin(w.k.x() * x + w.k.y() * y + w.phase);
  for (const Hill& h : options_.hills) {
    const double dx = x - h.center.x(), dy = y - h.center.y();
    z += h.height * std::exp(-(dx * dx + dy * dy) / (2.0 * h.radius * h.radius));
  }
  return z;
}

Eigen::Vector2d HeightField::Gradient(double x, double y) const {
  Eigen::Vector2d g = Eigen::Vector2d::Zero();
  for (const Wave& w : waves_)
    g += wave_scale_ * std::cos(w.k.x() * x + w.k.y() * y + w.phase) * w.k;
  for (const Hill& h : options_.hills) {
    const double dx = x - h.center.x(), dy = y - h.center.y();
    const double s2 = h.radius * h.radius;
    const double bump = h.height * std::exp(-(dx * dx + dy * dy) / (2.0 * s2));
    g += bump * Eigen::Vector2d(-dx / s2, -dy / s2);
  }
  return g;
}

double HeightField::HeightAndNormal(double x, double y, Eigen::Vector3d* normal) const {
  // Height and Gradient in one pass: sin and cos of one argument (the compiler fuses them).
  double z = options_.base_height;
  Eigen::Vector2d g = Eigen::Vector2d::Zero();
  for (const Wave& w : waves_) {
    const double arg = w.k.x() * x + w.k.y() * y + w.phase;
    z += wave_scale_ * std::sin(arg);
    g += wave_scale_ * std::cos(arg) * w.k;
  }
  for (const Hill& h : options_.hills) {
    const double dx = x - h.center.x(), dy = y - h.center.y();
    const double s2 = h.radius * h.radius;
    const double bump = h.height * std::exp(-(dx * dx + dy * dy) / (2.0 * s2));
    z += bump;
    g += bump * Eigen::Vector2d(-dx / s2, -dy / s2);
  }
  *normal = Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized();
  return z;
}

Eigen::Vector3d HeightField::Normal(double x, double y) const {
  const Eigen::Vector2d g = Gradient(x, y);
  return Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized();
}

}  // namespace vantage::sim
