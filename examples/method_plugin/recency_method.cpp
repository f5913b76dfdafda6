// A method plug-in (controller/method_plugin.hpp): two methods built outside the testbed from its
// installed headers.
//   mylab_recency  the paper's fit (4)-(5) with recency weights: sample i of a camera's n samples
//                  weighs w_i = 2^(-(n - 1 - i) / half_life_samples), so the latest samples, taken
//                  nearest the target, count most; then (6)-(7) as the paper.
//   mylab_paper    the paper's method (W = I) made from the installed class: the same numbers as
//                  the built-in `paper` on the same observations.
// Each sees only the samples, the target's pixels and what the user states of the cameras.
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "controller/method_plugin.hpp"
#include "controller/orthographic_method.hpp"
#include "vision/parameter_estimator.hpp"

namespace {

using namespace sm7::controller;

class RecencyMethod : public EstimationMethod {
 public:
  explicit RecencyMethod(double half_life_samples) : half_life_(half_life_samples) {}

  MethodEstimate estimate(const MethodInput& input, const EstimationContext& context) override {
    std::vector<sm7::vision::FitResult> fits(input.samples.size());
    for (std::size_t q = 0; q < input.samples.size(); ++q) {
      const std::vector<MethodSample>& samples = input.samples[q];
      if (samples.size() < static_cast<std::size_t>(sm7::vision::kMinFitSamples)) continue;
      // W's diagonal in (4)-(5): halved every half_life_samples samples back from the latest.
      std::vector<sm7::vision::Sample> weighted;
      const double n = static_cast<double>(samples.size());
      for (std::size_t i = 0; i < samples.size(); ++i) {
        const double age = n - 1.0 - static_cast<double>(i);
        weighted.push_back({samples[i].F_mm, samples[i].pixel_px, std::exp2(-age / half_life_)});
      }
      fits[q] = sm7::vision::fit_camera(weighted, context.fit);
    }
    return estimate_from_fits(std::move(fits), input, context);  // (6)-(7)
  }

 private:
  double half_life_;
};

// Neither method needs anything the user states of the cameras: `missing` is left empty.
void methods(std::vector<MethodSpec>& out) {
  MethodSpec recency;
  recency.name = "mylab_recency";
  recency.summary = "the paper's fit with the latest samples weighted most (recency, W in (4)-(5))";
  recency.parameters = {{"half_life_samples", 0.5, 1000.0, false, 4.0,
                         "a sample's weight halves with every this many samples taken after it"}};
  recency.make = [](const MethodValues& values, const std::vector<CameraKnowledge>&) {
    return std::make_unique<RecencyMethod>(values.at("half_life_samples"));
  };
  out.push_back(std::move(recency));

  MethodSpec paper;
  paper.name = "mylab_paper";
  paper.summary = "the paper's method (W = I) built from the installed headers";
  paper.make = [](const MethodValues&, const std::vector<CameraKnowledge>& cameras) {
    return std::make_unique<OrthographicMethod>(OrthographicMethodOptions{}, cameras);
  };
  out.push_back(std::move(paper));
}

}  // namespace

SM7_METHOD_PLUGIN(methods)
