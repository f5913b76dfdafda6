// The estimation methods (controller/orthographic_method.hpp) and their registry
// (controller/method_registry.hpp) on synthetic cameras with known answers: exact orthographic and
// pinhole perspective cameras, optional seeded pixel noise, no rendering.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

#include "controller/changepoint_method.hpp"
#include "controller/method_registry.hpp"
#include "controller/orthographic_method.hpp"
#include "controller/pinhole_method.hpp"
#include "controller/trajectory.hpp"
#include "controller/vision_control_loop.hpp"
#include "core/random.hpp"
#include "support_synthetic_rig.hpp"

namespace sm7::controller {
namespace {

using testing::kTargetMm;

const Eigen::Vector3d kStartMm(350.0, 100.0, 250.0);
// The last step stops 3.5 mm before the target, as in test_vision_control_loop.cpp.
const Eigen::Vector3d kApproachMm = kTargetMm + 0.1 * Eigen::Vector3d(-15.0, 20.0, 25.0);

std::vector<JointSet> trajectory() {
  const Trajectory t = make_trajectory(testing::ik_or_die(kStartMm, 0.4), kApproachMm);
  EXPECT_TRUE(t.ok()) << t.message;
  return t.steps;
}

// The same joint-space line with d3 30 mm deeper at every other step: the tool points span 3-D
// well, so the orthographic fit's rotation (and with it the viewing direction flattening uses) is
// determined by the samples; on the line alone they are nearly coplanar and one camera's fit takes
// the mirrored rotation of the planar two-fold ambiguity.
std::vector<JointSet> zigzag_trajectory() {
  std::vector<JointSet> steps = trajectory();
  for (size_t i = 1; i + 1 < steps.size(); i += 2) steps[i].d3_mm += 30.0;
  return steps;
}

// What a user of the synthetic pinhole cameras knows: image centre and nominal focal length.
std::vector<CameraKnowledge> knowledge(const std::vector<testing::PinholeCamera>& cams) {
  std::vector<CameraKnowledge> k;
  for (const auto& c : cams) k.push_back({{c.cx_px, c.cy_px}, c.f_px});
  return k;
}

struct Outcome {
  LoopResult loop;
  double error_mm = NAN;  // (9)
  int moves = 0;
};

// One run of the loop with the chosen method on the default pinhole cameras.
Outcome run(const MethodChoice& choice, double noise_px = 0.0, unsigned seed = 1,
            const std::vector<int>& hidden_steps = {},
            const std::vector<int>& hidden_from = {0, 1, 2}, bool zigzag = false) {
  const auto cams = testing::default_pinhole_cameras();
  testing::SyntheticRobot robot;
  testing::SyntheticRig rig(robot, cams);
  if (noise_px > 0.0) rig.set_noise(noise_px, seed);
  for (int s : hidden_steps)
    for (int q : hidden_from) rig.occlude(q, s);
  const auto method = make_method(choice, knowledge(cams));
  LoopOptions options;
  options.method = method.get();
  VisionControlLoop loop(robot, rig, options);
  Outcome o;
  o.loop = loop.run(zigzag ? zigzag_trajectory() : trajectory());
  o.moves = robot.moves();
  if (o.loop.final_mm) o.error_mm = placement_error_rms_mm(*o.loop.final_mm, kTargetMm);
  std::printf("[%s] noise %.2f px: %s, placement error (9) %.4f mm, %zu refinement looks\n",
              choice.text().c_str(), noise_px, to_string(o.loop.status), o.error_mm,
              o.loop.refinements.size());
  return o;
}

TEST(MethodRegistry, NamesEveryMethodOnceWithItsSchema) {
  EXPECT_EQ(known_methods(), "paper, weighted, refine, flattened, pinhole, changepoint");
  for (const MethodSpec& m : method_registry()) {
    EXPECT_EQ(find_method(m.name), &m);
    for (const MethodParameter& p : m.parameters) {
      EXPECT_LE(p.min, p.max) << m.name << "." << p.key;
      if (p.default_value) {
        EXPECT_GE(*p.default_value, p.min) << m.name << "." << p.key;
        EXPECT_LE(*p.default_value, p.max) << m.name << "." << p.key;
      }
    }
  }
  EXPECT_EQ(find_method("pinhole-ish"), nullptr);
  EXPECT_EQ(known_parameters(*find_method("paper")), "none");
}

TEST(MethodRegistry, RefusesUnknownNamesParametersAndValuesNamingThem) {
  const std::vector<CameraKnowledge> cams(3, CameraKnowledge{{319.5, 239.5}, 1800.0});
  auto problem = check_method({"nope", {}}, cams);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->parameter, "");
  EXPECT_NE(problem->message.find("unknown method 'nope'; known: paper, weighted"),
            std::string::npos)
      << problem->message;
  problem = check_method({"refine", {{"round", 2}}}, cams);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->parameter, "round");
  EXPECT_NE(problem->message.find("rounds (whole number in [1, 10], default 3)"), std::string::npos)
      << problem->message;
  for (double bad : {0.0, 11.0, 2.5, std::nan("")}) {
    problem = check_method({"refine", {{"rounds", bad}}}, cams);
    ASSERT_TRUE(problem) << bad;
    EXPECT_EQ(problem->parameter, "rounds");
  }
  EXPECT_FALSE(check_method({"refine", {{"rounds", 10}, {"weight", 0.5}}}, cams));
  // flattened needs a distance when a camera's focal length is unknown.
  std::vector<CameraKnowledge> unknown_lens = cams;
  unknown_lens[1].nominal_focal_px.reset();
  problem = check_method({"flattened", {}}, unknown_lens);
  ASSERT_TRUE(problem);
  EXPECT_NE(problem->message.find("distance_mm: needed"), std::string::npos) << problem->message;
  EXPECT_FALSE(check_method({"flattened", {{"distance_mm", 2200}}}, unknown_lens));
  EXPECT_THROW(make_method({"flattened", {}}, unknown_lens), std::invalid_argument);
  EXPECT_EQ((MethodChoice{"refine", {{"weight", 0.5}, {"rounds", 2}}}).text(),
            "refine:rounds=2,weight=0.5");
}

TEST(Weights, SkewingRuleAndRefinementWeight) {
  std::vector<MethodSample> s(4);
  s[0].pixel_px = {100, 100};  // on the target's pixel
  s[1].pixel_px = {130, 100};  // 30 px away
  s[2].pixel_px = {400, 100};  // 300 px away
  s[3].pixel_px = {100, 100};
  s[3].refinement = true;
  const Eigen::Vector2d target(100, 100);
  const auto w = sample_weights(s, target, {10.0, 30.0}, {3, 7.0, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(w[0], 10.0);
  EXPECT_DOUBLE_EQ(w[1], 1.0 + 9.0 / std::exp(1.0));
  EXPECT_NEAR(w[2], 1.0, 1e-3);  // 1 + 9 e^-10
  EXPECT_DOUBLE_EQ(w[3], 7.0);
  // peak 1 is W = I exactly; without a target pixel every trajectory sample weighs 1.
  for (double x : sample_weights(s, target, {1.0, 30.0}, {})) EXPECT_EQ(x, 1.0);
  for (double x : sample_weights(s, std::nullopt, {10.0, 30.0}, {})) EXPECT_EQ(x, 1.0);
}

TEST(Flattening, PixelOfAPinholeBecomesTheOrthographicPixelAtTheTargetsDepth) {
  // An exact model of the camera's rotation and of its scale f / Z_t at the target: the flattened
  // pixel of any point is c + f (x_C, y_C) / Z_t, the orthographic image at the target's depth.
  for (const auto& cam : testing::default_pinhole_cameras()) {
    const vision::CameraParams C = testing::orthographic_from_pinhole(cam, kTargetMm);
    const double Z_t = (cam.R_CW * (kTargetMm - cam.p_WC_mm)).z();
    const Eigen::Vector2d c(cam.cx_px, cam.cy_px);
    for (const Eigen::Vector3d& d : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(80, -40, 60),
                                     Eigen::Vector3d(-150, 120, -90)}) {
      const Eigen::Vector3d F = kTargetMm + d;
      const Eigen::Vector3d p_C = cam.R_CW * (F - cam.p_WC_mm);
      const Eigen::Vector2d expected = c + cam.f_px / Z_t * p_C.head<2>();
      const Eigen::Vector2d got = flatten_pixel(C, cam.project(F), F, kTargetMm, Z_t, c);
      EXPECT_LT((got - expected).norm(), 1e-9) << d.transpose();
    }
  }
}

TEST(Methods, PaperByNameIsTheLoopsDefaultToTheBit) {
  const auto cams = testing::default_pinhole_cameras();
  testing::SyntheticRobot r1, r2;
  testing::SyntheticRig g1(r1, cams), g2(r2, cams);
  g1.set_noise(0.1, 7);
  g2.set_noise(0.1, 7);
  const LoopResult a = VisionControlLoop(r1, g1).run(trajectory());
  const auto paper = make_method({"paper", {}}, knowledge(cams));
  LoopOptions o;
  o.method = paper.get();
  const LoopResult b = VisionControlLoop(r2, g2, o).run(trajectory());
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(*a.final_mm, *b.final_mm);
  EXPECT_TRUE(b.refinements.empty());
  for (size_t i = 0; i < a.steps.size(); ++i) {
    EXPECT_EQ(a.steps[i].target_estimate_mm.has_value(), b.steps[i].target_estimate_mm.has_value());
    if (a.steps[i].target_estimate_mm) {
      EXPECT_EQ(*a.steps[i].target_estimate_mm, *b.steps[i].target_estimate_mm);
    }
  }
}

TEST(Methods, RefinementLooksAreMovesAndLooksThatCutThePerspectiveError) {
  const Outcome paper = run({"paper", {}});
  const Outcome refine = run({"refine", {{"rounds", 3}}});
  ASSERT_TRUE(paper.loop.ok() && refine.loop.ok());
  // Each look is one move; the robot moved along the trajectory, for each look and to place.
  const int looks = static_cast<int>(refine.loop.refinements.size());
  EXPECT_GE(looks, 1);
  EXPECT_LE(looks, 3);
  EXPECT_EQ(refine.moves, 21 + looks + 1);
  for (const StepRecord& look : refine.loop.refinements) {
    EXPECT_GE(look.step, 21);
    for (const CameraStep& c : look.cameras) EXPECT_TRUE(c.pixel.has_value());
  }
  // Noise-free perspective cameras: the paper's model error at the target (measured ~1.3 mm)
  // shrinks by more than 10x once samples at the estimate join the fit with weight 10.
  EXPECT_GT(paper.error_mm, 0.3);
  EXPECT_LT(refine.error_mm, paper.error_mm / 10.0);
}

TEST(Methods, WeightingFitsTheSamplesNearTheTargetCloser) {
  // The skewing weights make the fit favour the last samples (those nearest the target's pixel):
  // their residual under the weighted fit is below the paper's, the first samples' above it.
  const Outcome paper = run({"paper", {}});
  const Outcome weighted = run({"weighted", {{"peak", 100}}});
  ASSERT_TRUE(paper.loop.ok() && weighted.loop.ok());
  auto residual = [](const LoopResult& r, size_t from, size_t to) {
    double sum = 0.0;
    int n = 0;
    for (size_t q = 0; q < r.cameras.size(); ++q) {
      for (size_t i = from; i < to; ++i) {
        const StepRecord& s = r.steps[i];
        sum += (*s.cameras[q].pixel - vision::project(r.cameras[q].fit.C, s.F_mm)).squaredNorm();
        ++n;
      }
    }
    return std::sqrt(sum / n);
  };
  EXPECT_LT(residual(weighted.loop, 18, 21), residual(paper.loop, 18, 21));
  EXPECT_GT(residual(weighted.loop, 0, 5), residual(paper.loop, 0, 5));
}

TEST(Methods, RefinementStopsWhenTheCommandSettles) {
  // With a tolerance of 10 mm the second look's command is within it of the first: one look.
  const Outcome o = run({"refine", {{"rounds", 5}, {"tolerance_mm", 10.0}}});
  ASSERT_TRUE(o.loop.ok());
  EXPECT_EQ(o.loop.refinements.size(), 1u);
}

TEST(Methods, StandoffLooksFromAbove) {
  const Outcome o = run({"refine", {{"rounds", 1}, {"standoff_mm", 20.0}}});
  ASSERT_TRUE(o.loop.ok());
  ASSERT_EQ(o.loop.refinements.size(), 1u);
  const StepRecord& look = o.loop.refinements[0];
  // 20 mm higher than the estimate the look was commanded from (the last trajectory step's).
  const Eigen::Vector3d estimate = *o.loop.steps.back().target_estimate_mm;
  EXPECT_NEAR(look.F_mm.z() - estimate.z(), 20.0, 1e-9);
  EXPECT_NEAR((look.F_mm - estimate).head<2>().norm(), 0.0, 1e-9);
}

TEST(Methods, FlatteningMakesThePerspectiveCamerasExact) {
  // Tool points spanning 3-D, noise-free pinholes, the distance from the nominal focal length:
  // the flattened samples are exactly orthographic at the fixed point, so only rounding is left
  // of the paper's model error.
  const Outcome paper = run({"paper", {}}, 0.0, 1, {}, {}, true);
  const Outcome flat = run({"flattened", {{"rounds", 0}}}, 0.0, 1, {}, {}, true);
  ASSERT_TRUE(flat.loop.ok()) << flat.loop.message;
  EXPECT_TRUE(flat.loop.refinements.empty());
  EXPECT_LT(flat.error_mm, 1e-6);
  EXPECT_GT(paper.error_mm, 0.1);
}

TEST(Methods, FlatteningAloneOnNearlyCoplanarSamplesGainsLittle) {
  // The trajectory's own line: one camera's fit is the mirrored rotation, so its viewing direction
  // is wrong and flattening alone stays near the paper's error; the refinement looks (rounds 3,
  // the default) then bring the samples at the target that fix it. Both measured and printed.
  const Outcome paper = run({"paper", {}});
  const Outcome alone = run({"flattened", {{"rounds", 0}}});
  const Outcome looks = run({"flattened", {}});
  ASSERT_TRUE(alone.loop.ok() && looks.loop.ok());
  EXPECT_GT(alone.error_mm, 0.5 * paper.error_mm);
  EXPECT_LT(looks.error_mm, paper.error_mm / 10.0);
}

TEST(Methods, FlatteningCostsLittleWithADistanceTwentyPercentOff) {
  // The cameras stand 2.0-2.5 m from the workspace centre; one distance for all, 20 % short and
  // 20 % long of 2.25 m (so up to 30 % off for a single camera). Flattening alone keeps less than a
  // third of the paper's model error (measured 0.35 and 0.61 mm against 2.34 mm); with the
  // refinement looks (the default 3 rounds) the wrong distance costs under 0.1 mm (measured 0.034
  // and 0.075 mm over the exact 0.000 mm): the looks' samples sit near the target's depth, where
  // the rescaling is exact whatever the distance, and they weigh 10 each.
  const Outcome paper = run({"paper", {}}, 0.0, 1, {}, {}, true);
  const Outcome exact = run({"flattened", {}}, 0.0, 1, {}, {}, true);
  ASSERT_TRUE(exact.loop.ok());
  for (double d : {0.8 * 2250.0, 1.2 * 2250.0}) {
    const Outcome alone =
        run({"flattened", {{"rounds", 0}, {"distance_mm", d}}}, 0.0, 1, {}, {}, true);
    const Outcome looks = run({"flattened", {{"distance_mm", d}}}, 0.0, 1, {}, {}, true);
    ASSERT_TRUE(alone.loop.ok() && looks.loop.ok()) << d;
    EXPECT_LT(alone.error_mm, paper.error_mm / 3.0) << d;
    EXPECT_LT(std::abs(looks.error_mm - exact.error_mm), 0.1) << d;
  }
}

TEST(Methods, WithNoiseFlatteningAndRefinementBeatThePaper) {
  // 0.1 px noise, five seeds: the mean placement error of each method.
  double paper = 0, refine = 0, flattened = 0, weighted = 0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    paper += run({"paper", {}}, 0.1, seed).error_mm / 5;
    weighted += run({"weighted", {}}, 0.1, seed).error_mm / 5;
    refine += run({"refine", {}}, 0.1, seed).error_mm / 5;
    flattened += run({"flattened", {}}, 0.1, seed).error_mm / 5;
  }
  std::printf("mean (9), mm: paper %.4f weighted %.4f refine %.4f flattened %.4f\n", paper,
              weighted, refine, flattened);
  // weighted is not asserted better here: on these cameras it is not (docs/results.md).
  EXPECT_LT(refine, paper / 3.0);
  // Measured 0.0867 mm (core/random.hpp's draws, 2026-12-21); held to 0.1 mm (+15 %).
  EXPECT_LT(flattened, 0.1);
}

TEST(Methods, HiddenLastStepsAreWhatRefinementRecovers) {
  // Region B type 3 on synthetic cameras: the last three steps hidden from every camera.
  const Outcome paper = run({"paper", {}}, 0.1, 3, {18, 19, 20});
  const Outcome flat = run({"flattened", {}}, 0.1, 3, {18, 19, 20});
  ASSERT_TRUE(paper.loop.ok() && flat.loop.ok());
  EXPECT_LT(flat.error_mm, paper.error_mm / 3.0);
}

TEST(Methods, AnEstimateThatFailsIsReportedAndNotPlaced) {
  // A target no pose reaches (110 mm beyond the arm's 650 mm reach): every method reports the
  // estimator's status and sends no final command.
  const auto cams = testing::default_pinhole_cameras();
  for (const char* name : {"paper", "weighted", "refine", "flattened", "pinhole", "changepoint"}) {
    testing::SyntheticRobot robot;
    testing::SyntheticRig rig(robot, cams, Eigen::Vector3d(720.0, -243.7, 132.3));
    const auto method = make_method({name, {}}, knowledge(cams));
    LoopOptions o;
    o.method = method.get();
    const LoopResult r = VisionControlLoop(robot, rig, o).run(trajectory());
    EXPECT_EQ(r.status, LoopStatus::kEstimatorFailed) << name;
    ASSERT_TRUE(r.final_estimate) << name;
    EXPECT_FALSE(r.final_estimate->ok()) << name;
    EXPECT_FALSE(r.final_command) << name;
    // No refinement look at an estimate that failed (the calibration looks come regardless).
    if (std::string(name) != "pinhole") {
      EXPECT_TRUE(r.refinements.empty()) << name;
    }
  }
}

TEST(Methods, PinholeCalibratesOnAGridAndTriangulates) {
  // Noise-free pinholes: the DLT recovers each camera exactly from the 27 grid poses, the target
  // is triangulated and reached by inverse kinematics, to rounding.
  const Outcome exact = run({"pinhole", {}});
  ASSERT_TRUE(exact.loop.ok()) << exact.loop.message;
  EXPECT_EQ(exact.loop.refinements.size(), 27u);
  EXPECT_EQ(exact.moves, 21 + 27 + 1);
  for (const StepRecord& look : exact.loop.refinements) EXPECT_GE(look.step, kCalibrationLookStep);
  EXPECT_LT(exact.error_mm, 1e-6);
  // 0.1 px noise: the grid averages it; measured 0.047-0.126 mm, mean 0.0889 mm (core/random.hpp's
  // draws, 2026-12-21); the mean held to 0.1 mm (+12 %).
  double mean = 0.0;
  for (unsigned seed = 1; seed <= 5; ++seed) mean += run({"pinhole", {}}, 0.1, seed).error_mm / 5;
  EXPECT_LT(mean, 0.1);
}

TEST(Methods, PinholeIgnoresTheTrajectorysObstacles) {
  // Calibration looks are before the task: hiding the last steps from two cameras changes nothing
  // of the placement (the third still sees them, so the workspace box is the same).
  const Outcome free = run({"pinhole", {}}, 0.1, 2);
  const Outcome hidden = run({"pinhole", {}}, 0.1, 2, {18, 19, 20}, {0, 1});
  ASSERT_TRUE(free.loop.ok() && hidden.loop.ok());
  EXPECT_EQ(*free.loop.final_mm, *hidden.loop.final_mm);
}

// The exact orthographic cameras of the default pinholes (their model at the workspace centre), and
// camera 1 as it is after a knock: its pinhole moved 10 mm along its own x (8 px at 2.25 m, f 1800
// px) and turned 0.3 degrees about its optical axis, modelled the same way.
std::vector<vision::CameraParams> exact_orthographic_cameras() {
  std::vector<vision::CameraParams> c;
  for (const auto& cam : testing::default_pinhole_cameras())
    c.push_back(testing::orthographic_from_pinhole(cam, testing::kWorkspaceCentreMm));
  return c;
}

vision::CameraParams knocked_camera_1() {
  testing::PinholeCamera cam = testing::default_pinhole_cameras()[1];
  cam.p_WC_mm += cam.R_CW.transpose() * Eigen::Vector3d(10.0, 0.0, 0.0);
  const double a = 0.3 * M_PI / 180.0;
  cam.R_CW = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix() * cam.R_CW;
  return testing::orthographic_from_pinhole(cam, testing::kWorkspaceCentreMm);
}

// One camera's samples along the trajectory: exact model `before` up to step K - 1, `after` from K
// on, Gaussian noise sigma_px per axis (seeded).
std::vector<MethodSample> knocked_samples(int K, double sigma_px, unsigned seed) {
  const vision::CameraParams before = exact_orthographic_cameras()[1];
  const vision::CameraParams after = knocked_camera_1();
  CounterRng rng(seed);
  std::vector<MethodSample> out;
  const std::vector<JointSet> steps = trajectory();
  for (size_t i = 0; i < steps.size(); ++i) {
    MethodSample m;
    m.step = static_cast<int>(i);
    m.F_mm = forward_kinematics(steps[i], {});
    m.pixel_px = testing::orthographic_project(m.step < K ? before : after, m.F_mm);
    const double dx = sigma_px * rng.normal();  // x, then y
    m.pixel_px += Eigen::Vector2d(dx, sigma_px * rng.normal());
    out.push_back(m);
  }
  return out;
}

vision::FitResult paper_fit(const std::vector<MethodSample>& samples) {
  std::vector<vision::Sample> s;
  for (const auto& m : samples) s.push_back({m.F_mm, m.pixel_px, 1.0});
  return vision::fit_camera(s);
}

TEST(ChangePoint, ChiSquareBoundIsTheQuantile) {
  // chi-square with 2 degrees of freedom is exponential with mean 2: its upper alpha quantile is
  // -2 ln(alpha). With 36 (21 samples, one C) the tables give 67.985 at alpha = 0.001.
  EXPECT_NEAR(chi_square_bound_px2(2, 1.0, 1e-3), -2.0 * std::log(1e-3), 1e-9);
  EXPECT_NEAR(chi_square_bound_px2(2, 0.5, 0.05), 0.25 * -2.0 * std::log(0.05), 1e-9);
  EXPECT_NEAR(chi_square_bound_px2(36, 1.0, 1e-3), 67.985, 1e-3);
}

TEST(ChangePoint, FindsTheStepAtWhichACameraMoved) {
  // 21 samples, 0.035 px noise (the detector's): a knock at any K that leaves six samples on each
  // side is found at K exactly, and the fit kept is the one before it (K samples).
  const ChangePointRule rule;
  for (int K : {6, 10, 15}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const auto samples = knocked_samples(K, vision::kDetectorCentreNoisePx, seed);
      const vision::FitResult all = paper_fit(samples);
      const CameraChangeCheck c = check_camera_change(samples, all, rule, {});
      ASSERT_EQ(c.verdict, CameraChange::kChanged) << "K " << K << " seed " << seed;
      // The one-C cost fails its bound (2n - 6 = 36 degrees of freedom), the split's passes its own.
      const double sigma2 = std::pow(vision::kDetectorCentreNoisePx, 2) + std::pow(0.3, 2);
      EXPECT_GT(all.samples_used * all.rms_px * all.rms_px, sigma2 * 67.985) << K;
      EXPECT_LE(c.cost_px2, c.bound_px2);
      EXPECT_EQ(c.change_step, K) << "seed " << seed;
      ASSERT_TRUE(c.before);
      EXPECT_EQ(c.before->samples_used, K);
      // Flagged: the estimate does not use the camera.
      EXPECT_EQ(c.fit.status, vision::FitStatus::kInconsistentSamples);
      EXPECT_FALSE(c.fit.ok());
      // Why not the fit before K: its model at the target extrapolates from the far end of the
      // trajectory (printed; 0.3-14 px off for K = 6 and 10 at this noise, 0.02-0.14 px for 15).
      const Eigen::Vector2d off =
          vision::project(c.before->C, kTargetMm) -
          testing::orthographic_project(exact_orthographic_cameras()[1], kTargetMm);
      std::printf("K %d seed %u: the fit before K is %.3f px off at the target\n", K, seed,
                  off.norm());
    }
  }
  // A knock at step 3 leaves three samples before it, too few for a segment: the camera is
  // flagged, and no model of it is used.
  const auto early = knocked_samples(3, vision::kDetectorCentreNoisePx, 1);
  const CameraChangeCheck c = check_camera_change(early, paper_fit(early), rule, {});
  EXPECT_EQ(c.verdict, CameraChange::kUnexplained);
  EXPECT_FALSE(c.change_step);
  EXPECT_EQ(c.fit.status, vision::FitStatus::kInconsistentSamples);
  EXPECT_FALSE(c.fit.ok());
  // No knock: one C explains the samples, the paper's fit is kept as it is.
  const auto still = knocked_samples(100, vision::kDetectorCentreNoisePx, 1);
  const vision::FitResult all = paper_fit(still);
  const CameraChangeCheck s = check_camera_change(still, all, rule, {});
  EXPECT_EQ(s.verdict, CameraChange::kConsistent);
  EXPECT_EQ(s.fit.C, all.C);
  EXPECT_LE(s.cost_px2, s.bound_px2);
}

Outcome run_knocked(const char* method, int K, double noise_px, unsigned seed) {
  testing::SyntheticRobot robot;
  testing::SyntheticRig rig(robot, exact_orthographic_cameras());
  rig.set_noise(noise_px, seed);
  if (K >= 0) rig.move_camera(1, K, knocked_camera_1());
  const auto m = make_method({method, {}}, {});
  LoopOptions options;
  options.method = m.get();
  Outcome o;
  o.loop = VisionControlLoop(robot, rig, options).run(trajectory());
  if (o.loop.final_mm) o.error_mm = placement_error_rms_mm(*o.loop.final_mm, kTargetMm);
  std::printf("[%s] camera 1 knocked at step %d, noise %.3f px: %s, placement error (9) %.4f mm\n",
              method, K, noise_px, to_string(o.loop.status), o.error_mm);
  return o;
}

TEST(ChangePoint, PlacesWhereThePaperDoesNot) {
  // Exact orthographic cameras, the detector's noise, camera 1 knocked at step 10 (8 px): the
  // paper's fit of camera 1 mixes both poses and the placement misses by millimetres or fails;
  // changepoint flags camera 1 and places from the two others within 0.1 mm, the order of what the
  // noise leaves without a knock (printed beside: 0.01-0.05 mm; knocked, 0.017-0.061 mm).
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const Outcome paper = run_knocked("paper", 10, vision::kDetectorCentreNoisePx, seed);
    const Outcome moved = run_knocked("changepoint", 10, vision::kDetectorCentreNoisePx, seed);
    const Outcome still = run_knocked("paper", -1, vision::kDetectorCentreNoisePx, seed);
    ASSERT_TRUE(moved.loop.ok()) << moved.loop.message;
    EXPECT_LT(moved.error_mm, 0.1);
    EXPECT_TRUE(!paper.loop.ok() || paper.error_mm > 1.0) << paper.error_mm;
    EXPECT_EQ(moved.loop.cameras[1].fit.status, vision::FitStatus::kInconsistentSamples);
    EXPECT_TRUE(moved.loop.cameras[0].fit.ok() && moved.loop.cameras[2].fit.ok());
    ASSERT_TRUE(moved.loop.final_estimate);
    EXPECT_EQ(moved.loop.final_estimate->cameras_used, 2);
    EXPECT_TRUE(still.loop.ok());
  }
}

TEST(ChangePoint, WithoutAChangeItIsThePaperToTheBit) {
  // Perspective cameras (the model's own error, ~1 mm at the target) with 0.1 px noise, and with
  // the last steps hidden: no camera moved, every step's estimate and the placement are the
  // paper's exactly.
  for (const std::vector<int>& hidden : {std::vector<int>{}, std::vector<int>{18, 19, 20}}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const Outcome paper = run({"paper", {}}, 0.1, seed, hidden);
      const Outcome moved = run({"changepoint", {}}, 0.1, seed, hidden);
      ASSERT_TRUE(paper.loop.ok() && moved.loop.ok());
      EXPECT_EQ(*paper.loop.final_mm, *moved.loop.final_mm);
      for (size_t i = 0; i < paper.loop.steps.size(); ++i) {
        const auto& a = paper.loop.steps[i].target_estimate_mm;
        const auto& b = moved.loop.steps[i].target_estimate_mm;
        ASSERT_EQ(a.has_value(), b.has_value()) << i;
        if (a) {
          EXPECT_EQ(*a, *b) << i;
        }
      }
    }
  }
}

TEST(CalibrationGrid, SpansTheBoxWithItsMargin) {
  const auto g = calibration_grid({0, 0, 0}, {100, 200, 40}, 3, 10);
  ASSERT_EQ(g.size(), 27u);
  EXPECT_EQ(g.front(), Eigen::Vector3d(-10, -10, -10));
  EXPECT_EQ(g.back(), Eigen::Vector3d(110, 210, 50));
  EXPECT_EQ(g[1], Eigen::Vector3d(50, -10, -10));  // x fastest
}

}  // namespace
}  // namespace sm7::controller
