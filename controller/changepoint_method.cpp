#include "controller/changepoint_method.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <limits>

#include "controller/orthographic_method.hpp"

namespace sm7::controller {
namespace {

// A fit that ended at a minimum of (4): its residual (8) is the data's, and can be tested.
bool at_minimum(const vision::FitResult& f) {
  return f.status == vision::FitStatus::kConverged ||
         f.status == vision::FitStatus::kIllConditioned ||
         f.status == vision::FitStatus::kAmbiguous;
}

// J of (4) with W = I: n times the square of (8).
double cost_px2(const vision::FitResult& f) {
  return f.samples_used * f.rms_px * f.rms_px;
}

std::vector<vision::Sample> unweighted(const std::vector<MethodSample>& samples, size_t from,
                                       size_t to) {
  std::vector<vision::Sample> out;
  for (size_t i = from; i < to; ++i) out.push_back({samples[i].F_mm, samples[i].pixel_px, 1.0});
  return out;
}

}  // namespace

const char* to_string(CameraChange c) {
  switch (c) {
    case CameraChange::kConsistent:
      return "consistent";
    case CameraChange::kChanged:
      return "changed";
    case CameraChange::kUnexplained:
      return "unexplained";
  }
  return "unknown";
}

double chi_square_bound_px2(int dof, double sigma_px, double false_alarm) {
  const boost::math::chi_squared chi2(dof);
  return sigma_px * sigma_px * boost::math::quantile(boost::math::complement(chi2, false_alarm));
}

CameraChangeCheck check_camera_change(const std::vector<MethodSample>& samples,
                                      const vision::FitResult& all, const ChangePointRule& rule,
                                      const vision::FitOptions& fit) {
  CameraChangeCheck check;
  check.fit = all;
  const int n = static_cast<int>(samples.size());
  // Per axis: the detector's noise and the orthographic model's own error, independent.
  const double sigma_px = std::sqrt(fit.noise_floor_px * fit.noise_floor_px +
                                    rule.model_error_px * rule.model_error_px);
  // One C: 2n equations, 6 unknowns; the test needs a residual and a degree of freedom.
  if (!at_minimum(all) || all.samples_used != n || 2 * n - 6 <= 0) return check;
  check.cost_px2 = cost_px2(all);
  check.bound_px2 = chi_square_bound_px2(2 * n - 6, sigma_px, rule.false_alarm);
  if (check.cost_px2 <= check.bound_px2) return check;

  // Too large for one camera: the split (samples [0, i) and [i, n), in the order taken) whose two
  // fits (4)-(5) leave the least cost, each segment with at least min_segment samples.
  check.verdict = CameraChange::kUnexplained;
  check.fit.status = vision::FitStatus::kInconsistentSamples;
  double best = std::numeric_limits<double>::infinity();
  std::optional<vision::FitResult> best_before;
  int best_split = 0;
  for (int i = rule.min_segment; i + rule.min_segment <= n; ++i) {
    const auto before_samples = unweighted(samples, 0, static_cast<size_t>(i));
    const auto after_samples = unweighted(samples, static_cast<size_t>(i), samples.size());
    const vision::FitResult before = vision::fit_camera(before_samples, fit);
    const vision::FitResult after = vision::fit_camera(after_samples, fit);
    if (!at_minimum(before) || !at_minimum(after)) continue;
    const double J = cost_px2(before) + cost_px2(after);
    if (J < best) {
      best = J;
      best_before = before;
      best_split = i;
    }
  }
  if (!best_before) return check;
  // Two C's: 2n equations, 12 unknowns.
  const double bound = chi_square_bound_px2(2 * n - 12, sigma_px, rule.false_alarm);
  if (best > bound) return check;
  check.verdict = CameraChange::kChanged;
  check.change_step = samples[static_cast<size_t>(best_split)].look.index;  // a trajectory step
  check.before = *best_before;  // check.fit stays flagged: docs/methods.md says why
  check.cost_px2 = best;
  check.bound_px2 = bound;
  return check;
}

ChangePointMethod::ChangePointMethod(ChangePointRule rule) : rule_(rule) {}

MethodEstimate ChangePointMethod::estimate(const MethodInput& input,
                                           const EstimationContext& context) {
  // The paper's fits (4)-(5), W = I, every sample of each camera.
  std::vector<vision::FitResult> fits(input.samples.size());
  for (size_t q = 0; q < input.samples.size(); ++q) {
    const auto& s = input.samples[q];
    if (s.size() < static_cast<size_t>(vision::kMinFitSamples)) continue;
    fits[q] = vision::fit_camera(unweighted(s, 0, s.size()), context.fit);
    fits[q] = check_camera_change(s, fits[q], rule_, context.fit).fit;
  }
  return estimate_from_fits(std::move(fits), input, context);
}

}  // namespace sm7::controller
