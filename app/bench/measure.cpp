#include "app/bench/measure.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

#include "app/infra/stage_times.hpp"
#include "app/infra/stats.hpp"
#include "app/rig/trial.hpp"

namespace sm7::bench {

std::vector<std::string> bench_suite() {
  return {"no_obstacle", "A_type_3", "A_type_7", "A_type_11", "B_type_1", "B_type_2", "B_type_3"};
}

// The reference workload: fixed single-threaded work that shares no code with the project (a 3 x 3
// box filter over a 640 x 480 image, 280 passes, ~50 ms here), so a change to the project cannot
// move it and the suite's times divided by it compare across machines and loads.
double reference_workload_s() {
  constexpr int w = 640, h = 480;
  std::vector<std::uint16_t> a(w * h), b(w * h);
  std::uint64_t x = 0x9e3779b97f4a7c15ULL;
  for (auto& v : a)
    x = x * 6364136223846793005ULL + 1442695040888963407ULL,
    v = static_cast<std::uint16_t>(x >> 56);
  const auto start = std::chrono::steady_clock::now();
  for (int pass = 0; pass < 280; ++pass) {
    for (int r = 1; r < h - 1; ++r) {
      for (int c = 1; c < w - 1; ++c) {
        unsigned s = 0;
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) s += a[(r + dr) * w + c + dc];
        b[r * w + c] = static_cast<std::uint16_t>(s / 9 + (pass & 1));
      }
    }
    std::swap(a, b);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  volatile std::uint16_t sink = a[w * h / 2];
  (void)sink;
  return seconds;
}

namespace {

// {"mean", "max"} of the values (nulls when there are none).
Json mean_max(const app::Stats& s) {
  Json j;
  j["mean"] = s.n ? Json(s.mean) : Json(nullptr);
  j["max"] = s.n ? Json(s.max) : Json(nullptr);
  return j;
}

}  // namespace

Json measure_condition(const app::PaperCondition& cond, int trials,
                       std::unique_ptr<app::Cell>& cell_slot, const app::RunOptions& options) {
  app::Cell& cell = app::cell_for(cell_slot, cond.scenario, options);
  std::vector<double> placement, fit, centre;
  int detections = 0, truth_visible = 0;
  app::StageTimes t;
  Json method_failures = Json::array();
  for (int k = 0; k < trials; ++k) {
    const app::TrialResult r = app::run_trial(cell, k, &t);
    if (r.status == controller::LoopStatus::kMethodFailed) method_failures.push_back(r.message);
    if (r.placement) placement.push_back(r.placement->error_rms_mm);
    for (const auto& c : r.cameras) {
      if (c.fit_rms_px) fit.push_back(*c.fit_rms_px);
    }
    for (const auto& s : r.steps) {
      for (const auto& c : s.cameras) {
        if (c.truth_visible) ++truth_visible;
        if (!c.detected_px) continue;
        ++detections;
        if (c.truth_px) {
          const Eigen::Vector2d d = *c.detected_px - *c.truth_px;
          centre.push_back(std::hypot(d.x(), d.y()));
        }
      }
    }
  }
  const app::Stats centre_stats = app::stats_of(centre);
  Json r;
  r["condition"] = cond.name;
  r["trials"] = trials;
  r["trials_placed"] = static_cast<int>(placement.size());
  r["placement_error_rms_mm"] = mean_max(app::stats_of(placement));
  r["fit_rms_px"] = mean_max(app::stats_of(fit));
  Json ce = mean_max(centre_stats);
  ce["rms"] = centre_stats.n ? Json(centre_stats.rms) : Json(nullptr);
  r["detector_centre_error_px"] = ce;
  r["detections"] = detections;
  r["truth_visible"] = truth_visible;

  const double per = 1.0 / trials;
  Json time;
  time["total"] = t.trial_s * per;
  time["physics"] = t.physics_s * per;
  time["rendering"] = t.render_s * per;
  time["sensor_model"] = t.sensor_s * per;
  time["detection"] = t.detect_s * per;
  time["estimation"] = t.estimation_s() * per;
  time["ground_truth"] = t.truth_s() * per;
  time["other"] = (t.trial_s - t.loop_s) * per;
  r["time_per_trial_s"] = time;
  r["frames_per_trial"] = t.frames * per;
  r["detector_calls_per_trial"] = t.detections * per;
  r["full_frame_detector_calls_per_trial"] = t.full_frame_detections * per;
  r["frames_per_second"] = t.frames / t.trial_s;
  r["render_frames_per_second"] = t.frames / t.render_s;
  if (!method_failures.empty()) r["method_failures"] = method_failures;
  return r;
}

Json crashed_condition(const app::PaperCondition& cond, int trials, const std::string& message) {
  Json r;
  r["condition"] = cond.name;
  r["trials"] = trials;
  r["trials_placed"] = 0;
  r["placement_error_rms_mm"] = mean_max({});
  r["fit_rms_px"] = mean_max({});
  Json ce = mean_max({});
  ce["rms"] = nullptr;
  r["detector_centre_error_px"] = ce;
  r["detections"] = nullptr;
  r["truth_visible"] = nullptr;
  Json time;
  for (const char* k : {"total", "physics", "rendering", "sensor_model", "detection", "estimation",
                        "ground_truth", "other"})
    time[k] = nullptr;
  r["time_per_trial_s"] = time;
  for (const char* k :
       {"frames_per_trial", "detector_calls_per_trial", "full_frame_detector_calls_per_trial",
        "frames_per_second", "render_frames_per_second"})
    r[k] = nullptr;
  r["method_failures"] = Json::array({message});
  return r;
}

}  // namespace sm7::bench
