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

// What a user states of the synthetic pinholes, never their exact values. By default: the focal
// length 3 % long (a datasheet's nominal value), the principal point 4 px right of and 3 px above
// the true one (the image's centre stated for a lens a little off-axis), no distance (flattening
// then takes the focal length over the fitted scale).
struct Stated {
  std::optional<double> focal_factor = 1.03;  // stated f / true f; nullopt: not stated
  Eigen::Vector2d principal_offset_px{4.0, -3.0};
  std::optional<double> distance_mm = std::nullopt;  // every camera's, when stated
};

std::vector<CameraKnowledge> knowledge(const std::vector<testing::PinholeCamera>& cams,
                                       const Stated& stated = {}) {
  std::vector<CameraKnowledge> k;
  for (size_t i = 0; i < cams.size(); ++i) {
    CameraKnowledge c;
    c.name = "cam" + std::to_string(i);
    if (stated.focal_factor) c.focal_px = *stated.focal_factor * cams[i].f_px;
    c.principal_px = Eigen::Vector2d(cams[i].cx_px, cams[i].cy_px) + stated.principal_offset_px;
    c.distance_mm = stated.distance_mm;
    k.push_back(c);
  }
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
            const std::vector<int>& hidden_from = {0, 1, 2}, bool zigzag = false,
            const Stated& stated = {}) {
  const auto cams = testing::default_pinhole_cameras();
  testing::SyntheticRobot robot;
  testing::SyntheticRig rig(robot, cams);
  if (noise_px > 0.0) rig.set_noise(noise_px, seed);
  for (int s : hidden_steps)
    for (int q : hidden_from) rig.occlude(q, s);
  const auto method = make_method(choice, knowledge(cams, stated));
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
  // Numbers are written as the shortest text that reads back as the same double.
  EXPECT_NE(known_parameters(*find_method("changepoint")).find("default 0.3)"), std::string::npos)
      << known_parameters(*find_method("changepoint"));
  const MethodChoice choice{"changepoint", {{"model_error_px", 0.1}}};
  EXPECT_EQ(choice.text(), "changepoint:model_error_px=0.1");
  EXPECT_EQ(std::stod("0.1"), choice.parameters.at("model_error_px"));
}

// A method added at run time (as a plug-in library or a Python class adds one) is found, checked
// and made by the same code as the built-in ones, and keeps its source.
MethodSpec added(const std::string& name, const std::string& source) {
  MethodSpec m;
  m.name = name;
  m.summary = "the paper's method under another name";
  m.parameters = {{"k", 1, 5, true, 2, "a whole parameter"}};
  m.make = [](const MethodValues&, const std::vector<CameraKnowledge>& c) {
    return std::unique_ptr<EstimationMethod>(
        std::make_unique<OrthographicMethod>(OrthographicMethodOptions{}, c));
  };
  m.source = source;
  return m;
}

TEST(MethodRegistry, AddedMethodsAreCheckedAndMadeLikeTheBuiltInOnes) {
  const std::size_t before = method_registry().size();
  const MethodSpec* paper = find_method("paper");
  add_methods({added("lab_a", "/lib/liba.so"), added("lab_b", "/lib/liba.so")});
  ASSERT_EQ(method_registry().size(), before + 2);
  EXPECT_EQ(find_method("paper"), paper);  // earlier entries stay where they were
  ASSERT_NE(find_method("lab_b"), nullptr);
  EXPECT_EQ(find_method("lab_b")->source, "/lib/liba.so");
  EXPECT_EQ(find_method("paper")->source, kBuiltInSource);
  EXPECT_EQ(known_methods(),
            "paper, weighted, refine, flattened, pinhole, changepoint, lab_a, lab_b");
  const std::vector<CameraKnowledge> cams(3);
  EXPECT_FALSE(check_method({"lab_a", {{"k", 3}}}, cams));
  const auto problem = check_method({"lab_a", {{"k", 2.5}}}, cams);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->parameter, "k");
  EXPECT_EQ(method_values({"lab_a", {}}).at("k"), 2.0);
  EXPECT_NE(make_method({"lab_b", {}}, cams), nullptr);
}

TEST(MethodRegistry, RefusesATakenNameOrABadSpecAddingNone) {
  const std::size_t before = method_registry().size();
  try {
    add_methods({added("lab_c", "/lib/libc.so"), added("refine", "/lib/libc.so")});
    ADD_FAILURE() << "a built-in name was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "two methods named 'refine': built-in and /lib/libc.so");
  }
  try {
    add_methods({added("lab_c", "/lib/libc.so"), added("lab_c", "/lib/libd.so")});
    ADD_FAILURE() << "one name was given twice";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "two methods named 'lab_c': /lib/libc.so and /lib/libd.so");
  }
  MethodSpec bad_default = added("lab_e", "/lib/libe.so");
  bad_default.parameters[0].default_value = 7;  // outside [1, 5]
  MethodSpec bad_name = added("lab:f", "/lib/libf.so");
  MethodSpec no_factory = added("lab_g", "/lib/libg.so");
  no_factory.make = nullptr;
  for (const MethodSpec& m : {bad_default, bad_name, no_factory}) {
    EXPECT_THROW(add_methods({m}), std::invalid_argument) << m.name;
  }
  EXPECT_EQ(method_registry().size(), before);
  EXPECT_EQ(find_method("lab_c"), nullptr);
}

TEST(MethodRegistry, RefusesUnknownNamesParametersAndValuesNamingThem) {
  const std::vector<CameraKnowledge> cams =
      knowledge(testing::default_pinhole_cameras(), {.distance_mm = 2200.0});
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
  // flattened needs each camera's principal point, and its distance or its focal length: either
  // alone is enough; a camera that states neither, or no principal point, is named with the key.
  EXPECT_FALSE(check_method({"flattened", {}}, cams));
  std::vector<CameraKnowledge> some = cams;
  some[0].focal_px.reset();     // the distance alone
  some[2].distance_mm.reset();  // the focal length alone
  EXPECT_FALSE(check_method({"flattened", {}}, some));
  some[1].focal_px.reset();
  some[1].distance_mm.reset();
  problem = check_method({"flattened", {}}, some);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->parameter, "");
  EXPECT_NE(problem->message.find("method 'flattened': cameras[1] ('cam1') states neither "
                                  "known.distance_mm nor a focal length"),
            std::string::npos)
      << problem->message;
  EXPECT_THROW(make_method({"flattened", {}}, some), std::invalid_argument);
  some = cams;
  some[2].principal_px.reset();
  problem = check_method({"flattened", {}}, some);
  ASSERT_TRUE(problem);
  EXPECT_NE(problem->message.find("cameras[2] ('cam2') states no known.principal_px"),
            std::string::npos)
      << problem->message;
  // The other methods need nothing stated.
  for (const char* name : {"paper", "weighted", "refine", "pinhole", "changepoint"}) {
    EXPECT_FALSE(check_method({name, {}}, std::vector<CameraKnowledge>(3))) << name;
  }
  // distance_mm is a camera's (cameras[i].known), not the method's.
  problem = check_method({"flattened", {{"distance_mm", 2200}}}, cams);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->parameter, "distance_mm");
  EXPECT_EQ((MethodChoice{"refine", {{"weight", 0.5}, {"rounds", 2}}}).text(),
            "refine:rounds=2,weight=0.5");
}

TEST(Weights, SkewingRuleAndRefinementWeight) {
  std::vector<MethodSample> s(4);
  s[0].pixel_px = {100, 100};  // on the target's pixel
  s[1].pixel_px = {130, 100};  // 30 px away
  s[2].pixel_px = {400, 100};  // 300 px away
  s[3].pixel_px = {100, 100};
  s[3].look = Look::refinement(0);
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
  for (size_t r = 0; r < refine.loop.refinements.size(); ++r) {
    const StepRecord& look = refine.loop.refinements[r];
    EXPECT_EQ(look.look, Look::refinement(static_cast<int>(r)));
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

TEST(Methods, FlatteningWithStatedValuesCutsThePerspectiveError) {
  // Tool points spanning 3-D, noise-free pinholes, the default statements (focal length 3 % long,
  // principal point 5 px off, no distance): with the true values the flattened samples would be
  // exactly orthographic at the fixed point (Flattening.PixelOfAPinhole... checks the rule); what
  // is left is the statements' error. Measured: paper 2.338 mm, flattening alone 0.068 mm, with the
  // looks 0.0078 mm; bounds 25 % above those (the runs are noise-free, so only rounding moves them).
  const Outcome paper = run({"paper", {}}, 0.0, 1, {}, {}, true);
  const Outcome alone = run({"flattened", {{"rounds", 0}}}, 0.0, 1, {}, {}, true);
  const Outcome looks = run({"flattened", {}}, 0.0, 1, {}, {}, true);
  ASSERT_TRUE(alone.loop.ok() && looks.loop.ok()) << alone.loop.message << looks.loop.message;
  EXPECT_TRUE(alone.loop.refinements.empty());
  EXPECT_GT(paper.error_mm, 2.0);
  EXPECT_LT(alone.error_mm, 0.085);
  EXPECT_LT(looks.error_mm, 0.01);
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

TEST(Methods, FlatteningCostsLittleWithEachStatedValueTwentyPercentOff) {
  // The cameras stand 2.0-2.5 m from the workspace centre, f = 1800 px. Each statement off in turn
  // (the others the defaults of `Stated`): the focal length 20 % short and long with no distance;
  // one distance for every camera, 20 % short and long of 2.25 m (up to 30 % off for a single
  // camera), which then takes the place of the focal length; the principal point 20 px off on each
  // axis. Measured, flattening alone / with the default three looks, mm (paper: 2.338 mm):
  //   focal -20 %  0.635 / 0.073   distance -20 %  0.354 / 0.035   principal +20 px  0.079 / 0.009
  //   focal +20 %  0.408 / 0.048   distance +20 %  0.604 / 0.075   principal -20 px  0.073 / 0.009
  // Bounds: alone below a third of the paper's (0.78 mm, 23 % above the worst), with the looks
  // below 0.1 mm (34 % above the worst) and a fifth of the error alone (each case 8.2-8.8x).
  const Outcome paper = run({"paper", {}}, 0.0, 1, {}, {}, true);
  struct Off {
    const char* what;
    Stated stated;
  };
  for (const Off& off :
       {Off{"focal -20 %", {.focal_factor = 0.8}}, Off{"focal +20 %", {.focal_factor = 1.2}},
        Off{"distance -20 %", {.distance_mm = 0.8 * 2250.0}},
        Off{"distance +20 %", {.distance_mm = 1.2 * 2250.0}},
        Off{"principal +20 px", {.principal_offset_px = {20.0, 20.0}}},
        Off{"principal -20 px", {.principal_offset_px = {-20.0, -20.0}}}}) {
    const Outcome alone = run({"flattened", {{"rounds", 0}}}, 0.0, 1, {}, {}, true, off.stated);
    const Outcome looks = run({"flattened", {}}, 0.0, 1, {}, {}, true, off.stated);
    ASSERT_TRUE(alone.loop.ok() && looks.loop.ok()) << off.what;
    std::printf("%s: alone %.4f mm, looks %.4f mm (paper %.4f mm)\n", off.what, alone.error_mm,
                looks.error_mm, paper.error_mm);
    EXPECT_LT(alone.error_mm, paper.error_mm / 3.0) << off.what;
    EXPECT_LT(looks.error_mm, 0.1) << off.what;
    EXPECT_LT(looks.error_mm, alone.error_mm / 5.0) << off.what;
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
    // No refinement look at an estimate that failed (pinhole's calibration looks come before it).
    EXPECT_TRUE(r.refinements.empty()) << name;
  }
}

TEST(Methods, PinholeCalibratesOnAGridAndTriangulates) {
  // Noise-free pinholes: the DLT recovers each camera exactly from the 27 grid poses, the target
  // is triangulated and reached by inverse kinematics, to rounding.
  const Outcome exact = run({"pinhole", {}});
  ASSERT_TRUE(exact.loop.ok()) << exact.loop.message;
  EXPECT_EQ(exact.loop.calibration.size(), 27u);
  EXPECT_TRUE(exact.loop.refinements.empty());
  EXPECT_EQ(exact.moves, 27 + 21 + 1);
  for (size_t i = 0; i < exact.loop.calibration.size(); ++i) {
    EXPECT_EQ(exact.loop.calibration[i].look, Look::calibration(static_cast<int>(i)));
  }
  EXPECT_LT(exact.error_mm, 1e-6);
  // 0.1 px noise: the grid averages it; measured 0.071-0.163 mm, mean 0.1198 mm (core/random.hpp's
  // draws, the grid over the planned trajectory's box, calibrated before the target look,
  // 2026-12-21); the mean held to 0.135 mm (+13 %).
  double mean = 0.0;
  for (unsigned seed = 1; seed <= 5; ++seed) mean += run({"pinhole", {}}, 0.1, seed).error_mm / 5;
  EXPECT_LT(mean, 0.135);
}

TEST(Methods, PinholeIgnoresTheTrajectorysObstacles) {
  // Calibration looks are before the task and the workspace box is the plan's: hiding the last
  // steps from every camera changes nothing of the placement.
  const Outcome free = run({"pinhole", {}}, 0.1, 2);
  const Outcome hidden = run({"pinhole", {}}, 0.1, 2, {18, 19, 20});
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
    m.look = Look::trajectory(static_cast<int>(i));
    m.F_mm = forward_kinematics(steps[i], {});
    m.pixel_px = testing::orthographic_project(m.look.index < K ? before : after, m.F_mm);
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
  // Knocked at trajectory step K: after the target look and steps 0 .. K - 1.
  if (K >= 0) rig.knock(1, 1 + K, knocked_camera_1());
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
