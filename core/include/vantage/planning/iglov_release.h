#pragma once
// IGLOV as released by its authors (github HITSZ-NRSL/IGLOV,
// src/view_path_planner/view_planning/src/igo_planner.cpp and infomation_cal.cpp), selectable
// as the presets `release` and `release_fixed` of the iglov planner (docs/planning.md lists
// every item against the file and line it follows). Per planning cycle:
//
//  1. Sampling (Generate_TP_, Rectangle_Sampling): num_lines = 10 lines across the motion
//     direction d, at 1.8, 2.2, .., 5.4 m ahead of the camera χ; on line l the 21 points
//     A_l + i·0.4·n, i = −10..10 (n = d rotated +90° about z). Every point is ahead of χ
//     (forward distance ≥ 1.8 m), so |yaw| ≤ atan(4/1.8) ≈ 1.15 rad.
//  2. Gain (Get_Neighbor_Info, Rectangle_Sampling): S = Σ of the map layer over a vertical
//     column of 5 voxels, z + {+1, 0, −1, −2, −3}·res at the point (at the camera height);
//     g = S·(1 − |i|/10) if S > min_information (3), else 0 — λ_d = S/10 per sample.
//  3. Best sample of each line (Adjust_AP_Body_polyfit): argmax of g·(1 − 0.06|i|), the last
//     of equal values; its value is the line's score.
//  4. Fit (Adjust_AP_Body_polyfit, FitterLeastSquareMethod): the line's gains scaled to sum to
//     100 (when |Σ| > 0.001), a degree-6 polynomial in the index i by the normal equations.
//  5. Steps (MPC_planning): for t = 0..4 the line of the best score among lines t..t+4; the
//     sequence is [previous point, best sample of each step's line] (6 points).
//  6. Refinement (MPC_Optimize_Gradient), from the third cycle on, 10 iterations of
//       smoothness (Eq. 25 form): for k = 1..4, p_k += 0.06·4·(p_{k−1} − 2p_k + p_{k+1});
//       information: for each position k, c ← clamp(c_line, ±20), f′ = poly_line′(c),
//                    c_line += 0.4·f′ (the persistent index of the line slot, never reset),
//                    p_k += 0.4·0.4·f′·n.
//     `release`: position k takes the line of step k (k = 0..4) — the stored sequence has the
//     previous point in front, so position k's gradient is that of position k + 1 and the
//     fixed previous point moves; `release_fixed`: position k (k = 1..5) takes step k − 1's.
//  7. The landing point is position 1 of the refined sequence (on the terrain, see below).
//
// Deviations, all forced by this framework (docs/planning.md): the motion direction is the
// planners' common ψ (the release averages the last 5 body directions); the landing point's
// height is the terrain under it (the release's points stay at the camera height, a gimbal
// controller outside the file does the rest); the map layer is this map's I (Eq. 9), only
// occupied voxels contribute; fits are in double precision; the first cycle (no previous
// point) puts the best sample of step 1 in front. The previous point is the planner's own
// last position 1 (at the camera height, as the release's last_bp), so
// PlanningInput::previous_landing_point is not used.
//
// Usage:
//   vantage::IglovOptions o;  o.preset = vantage::IglovPreset::kRelease;
//   auto planner = vantage::CreateIglovPlanner(o, std::move(solver));  // solver unused

#include <Eigen/Core>
#include <array>
#include <span>
#include <string>
#include <vector>

#include "vantage/common/enum_names.h"
#include "vantage/planning/polynomial.h"
#include "vantage/common/options.h"

namespace vantage {

enum class IglovPreset { kPaper, kRelease, kReleaseFixed };
constexpr std::array<EnumName<IglovPreset>, 3> EnumNames(IglovPreset) {
  return {{{IglovPreset::kPaper, "paper"},
           {IglovPreset::kRelease, "release"},
           {IglovPreset::kReleaseFixed, "release_fixed"}}};
}

struct ReleaseOptions {
  int num_lines = 10;                 // Anchor_size (igo_planner.cpp:37)
  double line_start = 1.8;            // Trajector_Grow_Start [m] (igo_planner.cpp:40)
  double line_step = 0.4;             // Anchor_step_size [m] (igo_planner.cpp:38)
  int lateral_half_count = 10;        // Horizon_search_range (igo_planner.cpp:42): i = −10..10
  double lateral_step = 0.4;          // Octomap_Resolution_ [m] (infomation_cal.cpp:18; :226)
  int column_above = 1;               // Z_depth/2 = 1 voxel above (infomation_cal.cpp:530-538)
  int column_below = 3;               // 4 more below, one of them at the point (:541-545)
  double min_information = 3.0;       // S threshold (igo_planner.cpp:235)
  double line_gain_sum = 100.0;       // per-line scaling (igo_planner.cpp:303)
  double min_line_sum = 0.001;        // no scaling below this |Σ g| (igo_planner.cpp:299)
  double best_sample_penalty = 0.06;  // 0.6/Horizon_search_range (igo_planner.cpp:279)
  int degree = 6;                     // poly_order (igo_planner.cpp:54)
  double w_info = 0.4;                // wInfo_gradient_ (igo_planner.cpp:57)
  double w_smooth = 0.06;             // wSmoothness_ (igo_planner.cpp:58)
  double smooth_gradient = 4.0;       // the Eq. 25 factor −4 (igo_planner.cpp:347)
  int iterations = 10;                // max_iterator_ (igo_planner.cpp:62)
  int predict_steps = 5;              // Predict_step (igo_planner.cpp:65)
  int step_window = 5;                // N_ap (igo_planner.cpp:64, :484)
  double index_clamp = 20.0;          // (igo_planner.cpp:359-366)
  int warmup_cycles = 2;              // refine only when Anchor_index >= 2 (igo_planner.cpp:495)
  // Position k takes step k's gradient (the release, igo_planner.cpp:429-434) instead of
  // step k − 1's.
  bool off_by_one = true;
  // The keys release.* (the preset sets off_by_one); IsValid checks the same declarations.
  static const OptionSchema<ReleaseOptions>& Schema();
  bool IsValid(std::string* error) const { return Schema().Check(*this, error); }
};

// Lateral index of sample s (0..2·lateral_half_count): i = s − lateral_half_count.
inline int ReleaseLateralIndex(const ReleaseOptions& o, int sample) {
  return sample - o.lateral_half_count;
}

// The sample points of one cycle: [line·(2h+1) + sample], camera height.
std::vector<Eigen::Vector3d> ReleaseSamplePoints(const ReleaseOptions& o,
                                                 const Eigen::Vector3d& camera, double motion_yaw);

// Gains of one line from its column sums S (step 2): S·(1 − |i|/h) if S > min_information.
std::vector<double> ReleaseLineGains(const ReleaseOptions& o, std::span<const double> sums);
// Step 3: index (0..2h) of the best sample of a line and its score −g·(1 − 0.06|i|) (≤ 0,
// lower is better, as the release's AP_info).
int ReleaseBestSample(const ReleaseOptions& o, std::span<const double> gains, double* score);
// Step 4's scaling (a copy).
std::vector<double> ReleaseScaleLine(const ReleaseOptions& o, std::span<const double> gains);
// Step 5: the line of each of the predict_steps steps (argmin score over the window, first on
// ties).
std::vector<int> ReleaseStepLines(const ReleaseOptions& o, std::span<const double> scores);

// Step 6 on `sequence` (predict_steps + 1 points: previous point first) in place, with
// `step_lines[t]` the line of step t, `lines[l]` the fitted polynomial of line l in the index,
// `lateral` the unit lateral direction n and `line_index` the persistent index per line slot
// (num_lines entries, updated).
void ReleaseRefine(const ReleaseOptions& o, std::span<const Polynomial1d> lines,
                   std::span<const int> step_lines, const Eigen::Vector3d& lateral,
                   std::vector<Eigen::Vector3d>* sequence, std::vector<double>* line_index);

}  // namespace vantage
