#pragma once
// `changepoint` (docs/methods.md): the paper's method for a camera that may have moved during the
// trajectory (a knocked tripod at some step K: from K on its six parameters C differ). Nothing tells
// the method; per camera it tests whether one C explains all the samples (4)-(5) within the noise
// (a chi-square bound), and if not, finds the step K that best splits the samples into two segments
// each explained by its own C. Such a camera is flagged (vision::FitStatus::kInconsistentSamples)
// and the estimate (6)-(7) uses the others: its pose from K on has no target pixel (the loop's target
// look is made before the trajectory: controller/vision_control_loop.hpp), and its model before K
// rests on the samples farthest from the target (docs/methods.md has the measurements). When every
// camera's samples pass the test the estimate is the paper's, bit for bit.
#include <optional>
#include <vector>

#include "controller/estimation_method.hpp"

namespace sm7::controller {

struct ChangePointRule {
  // The orthographic model's own error on a real (perspective) camera, px per axis: added to the
  // detector's noise (FitOptions::noise_floor_px) in the noise the test assumes,
  // σ² = noise_floor_px² + model_error_px². docs/methods.md says why 0.3 px.
  double model_error_px = 0.3;
  // Samples a segment needs: six parameters, two equations per sample; 6 leave 6 degrees of
  // freedom for its own chi-square test.
  int min_segment = 6;
  // The false-alarm probability of each test: a camera that did not move is taken for one that
  // did at this rate, were the noise Gaussian with the stated σ.
  double false_alarm = 1e-3;
};

enum class CameraChange {
  kConsistent,   // one C explains every sample (or too few samples to test): the paper's fit
  kChanged,      // a split at change_step explains the samples: flagged
  kUnexplained,  // too far apart for one C, and no split explains them: flagged
};
const char* to_string(CameraChange c);

struct CameraChangeCheck {
  CameraChange verdict = CameraChange::kConsistent;
  std::optional<int> change_step;  // kChanged: K, the step of the first sample after the change
  std::optional<vision::FitResult> before;  // kChanged: the fit of the samples before K
  vision::FitResult fit;   // the fit the estimate (6)-(7) is to use: the paper's, or flagged
  double cost_px2 = 0.0;   // J of (4) of the chosen explanation (one C, or both segments)
  double bound_px2 = 0.0;  // the chi-square bound it was held against, σ² χ²_{1−α}(dof)
};

// The upper 1 − false_alarm quantile of χ² with `dof` degrees of freedom times σ²: the largest
// cost J (4) that n samples of a correct model leave with probability 1 − false_alarm.
double chi_square_bound_px2(int dof, double sigma_px, double false_alarm);

// The test of one camera. `all` is the fit of every sample (W = I), as the paper makes it.
CameraChangeCheck check_camera_change(const std::vector<MethodSample>& samples,
                                      const vision::FitResult& all, const ChangePointRule& rule,
                                      const vision::FitOptions& fit);

class ChangePointMethod : public EstimationMethod {
 public:
  explicit ChangePointMethod(ChangePointRule rule);
  MethodEstimate estimate(const MethodInput& input, const EstimationContext& context) override;

 private:
  ChangePointRule rule_;
};

}  // namespace sm7::controller
