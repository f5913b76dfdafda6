// The Gauss-Newton parameter estimator of equations (4), (5) and (8), against known cameras.
#include "vision/parameter_estimator.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <vector>

#include "core/random.hpp"

namespace sm7::vision {
namespace {

// A plausible camera: scale 0.4..1.5 px/mm, a uniformly random rotation, translation ±300 px.
CameraParams random_camera(CounterRng& rng) {
  const auto t = [&] { return -300.0 + 600.0 * rng.uniform(); };
  Eigen::Vector4d q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  CameraParams C;
  C.head<4>() = std::sqrt(0.4 + 1.1 * rng.uniform()) * q.normalized();
  const double tx = t();
  C.tail<2>() << tx, t();
  return normalise_sign(C);
}

// n points in a box around the SM7's workspace, (450, 0, 200) mm ± half_mm.
std::vector<Eigen::Vector3d> random_cloud(CounterRng& rng, int n, double half_mm = 150.0) {
  const auto u = [&] { return half_mm * (2.0 * rng.uniform() - 1.0); };
  std::vector<Eigen::Vector3d> F;
  for (int i = 0; i < n; ++i) {
    const double x = u(), y = u();
    F.emplace_back(450.0 + x, y, 200.0 + u());
  }
  return F;
}

std::vector<Sample> observe(const CameraParams& C, const std::vector<Eigen::Vector3d>& F,
                            CounterRng* rng = nullptr, double sigma_px = 0.0) {
  std::vector<Sample> samples;
  for (const Eigen::Vector3d& f : F) {
    Sample s;
    s.F_mm = f;
    s.pixel_px = project(C, f);
    if (rng) {
      const double dx = sigma_px * rng->normal();
      s.pixel_px += Eigen::Vector2d(dx, sigma_px * rng->normal());
    }
    samples.push_back(s);
  }
  return samples;
}

// Every field of a result is finite, whatever the status (never a NaN in an output).
void expect_all_finite(const FitResult& r) {
  EXPECT_TRUE(r.C.allFinite());
  EXPECT_TRUE(std::isfinite(r.rms_px));
  EXPECT_TRUE(r.normal_inverse.allFinite());
}

TEST(ParameterEstimator, RecoversKnownCameraFromNoiseFreeCloud) {
  CounterRng rng(101);
  for (int trial = 0; trial < 40; ++trial) {
    const CameraParams C = random_camera(rng);
    const int n = 4 + trial % 30;
    const std::vector<Sample> samples = observe(C, random_cloud(rng, n));
    const FitResult r = fit_camera(samples);
    ASSERT_EQ(r.status, FitStatus::kConverged) << "trial " << trial;
    EXPECT_EQ(r.samples_used, n);
    // Noise-free data: the minimum is C itself, and Gauss-Newton converges quadratically to it. The
    // stopping rule leaves |ΔC| <= 1e-12 (1 + |C|), and rounding in the residuals (~1e-13 px) moves
    // C by far less; 1e-9 relative (per block: C1..C4 against |C1..C4|, C5..C6 against the pixels'
    // size, since an error in C1..C4 times |F| ~ 600 mm moves C5..C6) is a wide margin.
    double pixel_scale = 1.0;
    for (const Sample& s : samples) pixel_scale = std::max(pixel_scale, s.pixel_px.norm());
    EXPECT_LE((r.C.head<4>() - C.head<4>()).norm(), 1e-9 * C.head<4>().norm()) << "trial " << trial;
    EXPECT_LE((r.C.tail<2>() - C.tail<2>()).norm(), 1e-9 * pixel_scale) << "trial " << trial;
    EXPECT_LE(r.rms_px, 1e-9);
    EXPECT_GE(r.C(0), 0.0);  // sign-normalised
    EXPECT_TRUE(r.normal_inverse.allFinite());
  }
}

TEST(ParameterEstimator, NoisyFitIsNoWorseThanTheTruth) {
  // The least-squares minimum cannot cost more than the true camera does: a check that the start
  // values lead Gauss-Newton to the global minimum, for clouds that are 3-D, thin (1 mm deep) and
  // planar, with σ = 0.5 px pixel noise.
  CounterRng rng(113);
  for (int trial = 0; trial < 300; ++trial) {
    const CameraParams C = random_camera(rng);
    std::vector<Eigen::Vector3d> F = random_cloud(rng, 6 + trial % 20);
    if (trial % 3 == 1) {
      for (Eigen::Vector3d& f : F) f.z() = 200.0 + 0.001 * (f.z() - 200.0);
    } else if (trial % 3 == 2) {
      for (Eigen::Vector3d& f : F) f.z() = 200.0;
    }
    const std::vector<Sample> samples = observe(C, F, &rng, 0.5);
    const FitResult r = fit_camera(samples);
    // 3-D clouds are converged; planar ones ambiguous (the mirror fits as well); 1 mm thin ones
    // either, as the noise allows telling the mirror apart. All return the minimum they found.
    if (trial % 3 == 0) {
      ASSERT_EQ(r.status, FitStatus::kConverged) << "trial " << trial;
    } else if (trial % 3 == 2) {
      ASSERT_EQ(r.status, FitStatus::kAmbiguous) << "trial " << trial;
    } else {
      ASSERT_TRUE(r.status == FitStatus::kConverged || r.status == FitStatus::kAmbiguous)
          << "trial " << trial << ": " << to_string(r.status);
    }
    // (8) of the fit against (8) of the truth; 1e-12 relative for rounding.
    EXPECT_LE(r.rms_px, fit_rms_px(C, samples) * (1.0 + 1e-12)) << "trial " << trial;
  }
}

TEST(ParameterEstimator, ThreeSamplesAreFittedExactly) {
  // 6 equations, 6 unknowns, necessarily coplanar: the plane-based start handles it, and the
  // mirror solution fits them as exactly, which the status says.
  CounterRng rng(102);
  for (int trial = 0; trial < 20; ++trial) {
    const CameraParams C = random_camera(rng);
    const FitResult r = fit_camera(observe(C, random_cloud(rng, 3)));
    ASSERT_EQ(r.status, FitStatus::kAmbiguous) << "trial " << trial;
    EXPECT_LE(r.rms_px, 1e-8);  // an exact solution exists; rounding of ~500 px values
  }
}

TEST(ParameterEstimator, CoplanarSamplesAreFittedExactly) {
  // All F at one height (a planar trajectory): the model is determined up to the planar two-fold
  // ambiguity, but both solutions reproduce every point of the plane.
  CounterRng rng(103);
  for (int trial = 0; trial < 20; ++trial) {
    const CameraParams C = random_camera(rng);
    std::vector<Eigen::Vector3d> F = random_cloud(rng, 15);
    for (Eigen::Vector3d& f : F) f.z() = 180.0;
    const FitResult r = fit_camera(observe(C, F));
    ASSERT_EQ(r.status, FitStatus::kAmbiguous) << "trial " << trial;
    EXPECT_LE(r.rms_px, 1e-8);
    const Eigen::Vector3d elsewhere_in_plane(300.0, -250.0, 180.0);
    // rounding of ~500 px values, amplified by the fit's conditioning (~100).
    EXPECT_LE((project(r.C, elsewhere_in_plane) - project(C, elsewhere_in_plane)).norm(), 1e-8);
  }
}

TEST(ParameterEstimator, CovarianceMatchesSigmaSquaredNormalInverse) {
  // σ² (AᵀA)⁻¹ is the covariance of C for independent pixel noise σ (to first order; at σ = 0.3 px
  // on a ~1 px/mm camera the second-order terms are ~1e-4 of the first). Over many noise draws the
  // standardised errors z_k = ΔC_k / (σ √(N⁻¹)_kk) must have mean 0 and variance 1, and the
  // Mahalanobis distance d² = ΔCᵀ (AᵀA) ΔC / σ² must average 6 (χ² with 6 degrees of freedom).
  constexpr int kDraws = 400;
  constexpr double kSigma = 0.3;
  CounterRng rng(104);
  const CameraParams C = random_camera(rng);
  const std::vector<Eigen::Vector3d> F = random_cloud(rng, 21);
  Eigen::Matrix<double, 6, 1> z_sum = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> z2_sum = Eigen::Matrix<double, 6, 1>::Zero();
  double d2_sum = 0.0;
  for (int draw = 0; draw < kDraws; ++draw) {
    CounterRng noise_rng(1000 + draw);
    const FitResult r = fit_camera(observe(C, F, &noise_rng, kSigma));
    ASSERT_EQ(r.status, FitStatus::kConverged);
    const Eigen::Matrix<double, 6, 1> e = r.C - C;
    const Eigen::Matrix<double, 6, 1> z =
        e.cwiseQuotient(kSigma * r.normal_inverse.diagonal().cwiseSqrt());
    z_sum += z;
    z2_sum += z.cwiseProduct(z);
    d2_sum += e.dot(r.normal_inverse.ldlt().solve(e)) / (kSigma * kSigma);
  }
  const Eigen::Matrix<double, 6, 1> z_mean = z_sum / kDraws;
  const Eigen::Matrix<double, 6, 1> z_var = z2_sum / kDraws;  // about the known mean 0
  const double d2_mean = d2_sum / kDraws;
  std::cout << "z mean " << z_mean.transpose() << "\nz var  " << z_var.transpose() << "\nd² mean "
            << d2_mean << " (expected 6)\n";
  ::testing::Test::RecordProperty("mahalanobis_mean", std::to_string(d2_mean));
  // 4 standard errors of the statistic over 400 draws: mean of N(0,1): 1/√400 = 0.05; mean of z²
  // (χ²₁/1): √(2/400) = 0.071; mean of χ²₆: √(12/400) = 0.173.
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(z_mean(k), 0.0, 4 * 0.05) << "parameter C" << k + 1;
    EXPECT_NEAR(z_var(k), 1.0, 4 * 0.0707) << "parameter C" << k + 1;
  }
  EXPECT_NEAR(d2_mean, 6.0, 4 * 0.173);
}

TEST(ParameterEstimator, ZeroWeightOutlierChangesNothing) {
  CounterRng rng(105);
  const CameraParams C = random_camera(rng);
  std::vector<Sample> samples = observe(C, random_cloud(rng, 12), &rng, 0.5);
  const FitResult clean = fit_camera(samples);
  Sample outlier;
  outlier.F_mm = {500.0, 10.0, 150.0};
  outlier.pixel_px = project(C, outlier.F_mm) + Eigen::Vector2d(80.0, -60.0);
  outlier.weight = 0.0;
  samples.insert(samples.begin() + 5, outlier);
  const FitResult ignored = fit_camera(samples);
  ASSERT_TRUE(clean.ok());
  ASSERT_TRUE(ignored.ok());
  // the same samples in the same order reach the same arithmetic: bit-identical.
  EXPECT_EQ(ignored.C, clean.C);
  EXPECT_EQ(ignored.samples_used, 12);
  EXPECT_EQ(ignored.rms_px, clean.rms_px);  // (8) over the samples used only
  samples[5].weight = 1.0;
  const FitResult counted = fit_camera(samples);
  // an 100 px outlier among 0.5 px noise: σ from the residual may make C uncertain enough to be
  // ill-conditioned; either way a C was fitted.
  ASSERT_TRUE(counted.ok() || counted.status == FitStatus::kIllConditioned) << to_string(counted.status);
  EXPECT_GT((counted.C - clean.C).norm(), 1e-3);  // the weight is what made the difference
}

TEST(ParameterEstimator, WeightTwoEqualsADuplicatedSample) {
  CounterRng rng(106);
  for (int trial = 0; trial < 10; ++trial) {
    const CameraParams C = random_camera(rng);
    std::vector<Sample> weighted = observe(C, random_cloud(rng, 10), &rng, 0.5);
    std::vector<Sample> duplicated = weighted;
    weighted[3].weight = 2.0;
    duplicated.push_back(duplicated[3]);
    const FitResult a = fit_camera(weighted);
    const FitResult b = fit_camera(duplicated);
    ASSERT_TRUE(a.ok());
    ASSERT_TRUE(b.ok());
    // the same cost function (4) summed in another order: the minima agree to rounding (~1e-13
    // relative here) plus the stopping rule's 1e-12; 1e-9 relative is a wide margin.
    EXPECT_LE((a.C - b.C).norm(), 1e-9 * b.C.norm()) << "trial " << trial;
    EXPECT_LE((a.normal_inverse - b.normal_inverse).norm(), 1e-9 * b.normal_inverse.norm());
  }
}

TEST(ParameterEstimator, ScalingAllWeightsScalesTheNormalInverse) {
  // W = I / σ² makes normal_inverse the covariance itself: C unchanged, (AᵀWA)⁻¹ divided by 10.
  CounterRng rng(107);
  const CameraParams C = random_camera(rng);
  std::vector<Sample> samples = observe(C, random_cloud(rng, 15), &rng, 0.5);
  const FitResult unit = fit_camera(samples);
  for (Sample& s : samples) s.weight = 10.0;
  const FitResult ten = fit_camera(samples);
  ASSERT_TRUE(unit.ok());
  ASSERT_TRUE(ten.ok());
  // same reasoning as above: rounding and the stopping rule, far below 1e-9.
  EXPECT_LE((ten.C - unit.C).norm(), 1e-9 * unit.C.norm());
  EXPECT_LE((10.0 * ten.normal_inverse - unit.normal_inverse).norm(),
            1e-9 * unit.normal_inverse.norm());
}

// Planar samples: C and its mirror (the out-of-plane column of the model matrix flipped) project
// every point of the plane alike; the fit says kAmbiguous, with or without noise, instead of
// returning one of them as converged. Off the plane the two differ, which is what it cannot know.
TEST(ParameterEstimator, PlanarSamplesAreAmbiguous) {
  CounterRng rng(120);
  for (int trial = 0; trial < 20; ++trial) {
    const CameraParams C = random_camera(rng);
    std::vector<Eigen::Vector3d> F = random_cloud(rng, 21);
    for (Eigen::Vector3d& f : F) f.z() = 150.0;
    for (const double sigma : {0.0, 0.1}) {
      const FitResult r = fit_camera(observe(C, F, &rng, sigma));
      EXPECT_EQ(r.status, FitStatus::kAmbiguous) << "trial " << trial << " sigma " << sigma;
      EXPECT_FALSE(r.ok());
    }
  }
}

// The same samples 50 mm thick (F's spanning 3-D): the data tell C from its mirror, converged.
TEST(ParameterEstimator, ThickSamplesAreNotAmbiguous) {
  CounterRng rng(121);
  for (int trial = 0; trial < 20; ++trial) {
    const CameraParams C = random_camera(rng);
    std::vector<Eigen::Vector3d> F = random_cloud(rng, 21);
    for (Eigen::Vector3d& f : F) f.z() = 150.0 + (f.z() - 200.0) / 6.0;  // ±25 mm
    const FitResult r = fit_camera(observe(C, F, &rng, 0.1));
    ASSERT_EQ(r.status, FitStatus::kConverged) << "trial " << trial;
    EXPECT_LE((r.C - C).norm(), 0.05 * C.norm()) << "trial " << trial;
  }
}

// Scaling every weight by k is the same least-squares problem: the same status and C. The weights
// are scaled to a mean of 1 first, so for k = 0.5 and 2 (exact in binary) C is the same bit for bit;
// for k = 3 it agrees to rounding (1e-12 relative, far below any fit's uncertainty).
TEST(ParameterEstimator, TheScaleOfTheWeightsChangesNothing) {
  CounterRng rng(122);
  for (int trial = 0; trial < 20; ++trial) {
    const CameraParams C = random_camera(rng);
    std::vector<Eigen::Vector3d> F = random_cloud(rng, 15);
    if (trial % 2) {
      for (Eigen::Vector3d& f : F) f.z() = 180.0;  // planar: the two mirror solutions
    }
    std::vector<Sample> samples = observe(C, F, &rng, 0.3);
    for (Sample& s : samples) s.weight = 0.2 + 2.8 * rng.uniform();
    const FitResult base = fit_camera(samples);
    for (const double k : {0.5, 2.0, 3.0}) {
      std::vector<Sample> scaled = samples;
      for (Sample& s : scaled) s.weight *= k;
      const FitResult r = fit_camera(scaled);
      EXPECT_EQ(r.status, base.status) << "trial " << trial << " k " << k;
      EXPECT_EQ(base.status, trial % 2 ? FitStatus::kAmbiguous : FitStatus::kConverged);
      if (k != 3.0) {
        EXPECT_EQ(r.C, base.C) << "trial " << trial << " k " << k;
        EXPECT_EQ(k * r.normal_inverse, base.normal_inverse);
      } else if (base.ok()) {
        // rounding, through the stopping rule's 1e-12 relative step: 1e-9 is a wide margin.
        EXPECT_LE((r.C - base.C).norm(), 1e-9 * base.C.norm()) << "trial " << trial;
      }  // an ambiguous fit's C is either mirror solution: nothing to compare
    }
  }
}

// 21 samples 0.01 mm off a 170 mm line with 0.1 px noise: the F's span a plane only by the
// offsets, so the direction across the line is lost in the noise. Not converged: kIllConditioned,
// and the C it would have returned is indeed far from the truth (independently: |C - C_true|).
TEST(ParameterEstimator, NearDegenerateGeometryIsIllConditioned) {
  CounterRng rng(123);
  for (int trial = 0; trial < 20; ++trial) {
    const CameraParams C = random_camera(rng);
    const Eigen::Vector3d start(400.0, -100.0, 120.0);
    const Eigen::Vector3d along = Eigen::Vector3d(0.6, 0.7, 0.39).normalized();
    std::vector<Eigen::Vector3d> F;
    for (int i = 0; i < 21; ++i) {
      Eigen::Vector3d offset;
      for (int k = 0; k < 3; ++k) offset[k] = 0.01 * rng.normal();
      F.push_back(start + along * (170.0 * i / 20.0) + offset);
    }
    const FitResult r = fit_camera(observe(C, F, &rng, 0.1));
    ASSERT_EQ(r.status, FitStatus::kIllConditioned) << "trial " << trial;
    EXPECT_FALSE(r.ok());
    EXPECT_GT(r.relative_std, 0.1);
    // the estimate of the noise from the residual: 0.1 px (the fit follows the noise a little).
    EXPECT_NEAR(r.noise_px, 0.1, 0.04) << "trial " << trial;
  }
}

// The same noise on a well-spread cloud: converged, the noise estimated from the residual, and the
// covariance's relative spread of C1..C4 small and matching the spread of repeated fits.
TEST(ParameterEstimator, WellSpreadSamplesKnowTheirUncertainty) {
  CounterRng rng(124);
  const CameraParams C = random_camera(rng);
  const std::vector<Eigen::Vector3d> F = random_cloud(rng, 21);
  double sum_sq = 0.0, predicted = 0.0;
  const int repeats = 400;
  for (int k = 0; k < repeats; ++k) {
    const FitResult r = fit_camera(observe(C, F, &rng, 0.1));
    ASSERT_EQ(r.status, FitStatus::kConverged);
    sum_sq += (r.C.head<4>() - C.head<4>()).squaredNorm();
    predicted += r.relative_std / repeats;
  }
  const double observed = std::sqrt(sum_sq / repeats) / C.head<4>().norm();
  EXPECT_LT(predicted, 1e-2);
  // 400 repeats estimate a spread to ~4 %; σ from each fit's residual adds a little: 20 %.
  EXPECT_NEAR(predicted, observed, 0.2 * observed);
}

TEST(ParameterEstimator, TooFewSamples) {
  CounterRng rng(108);
  const CameraParams C = random_camera(rng);
  std::vector<Sample> samples = observe(C, random_cloud(rng, 3));
  EXPECT_EQ(fit_camera(std::span<const Sample>{}).status, FitStatus::kTooFewSamples);
  EXPECT_EQ(fit_camera(std::span(samples).first(2)).status, FitStatus::kTooFewSamples);
  samples[1].weight = 0.0;  // three samples, two count
  const FitResult r = fit_camera(samples);
  EXPECT_EQ(r.status, FitStatus::kTooFewSamples);
  EXPECT_EQ(r.samples_used, 2);
  EXPECT_FALSE(r.ok());
  expect_all_finite(r);
}

TEST(ParameterEstimator, CollinearAndCoincidentSamplesAreDegenerate) {
  CounterRng rng(109);
  const CameraParams C = random_camera(rng);
  std::vector<Eigen::Vector3d> line, point;
  for (int i = 0; i < 10; ++i) {
    line.push_back(Eigen::Vector3d(400.0, -50.0, 210.0) +
                   (i * 13.7) * Eigen::Vector3d(0.6, 0.8, 0.0));
    point.push_back(Eigen::Vector3d(400.0, -50.0, 210.0));
  }
  for (const auto* F : {&line, &point}) {
    const FitResult r = fit_camera(observe(C, *F, &rng, 0.5));
    EXPECT_EQ(r.status, FitStatus::kDegenerateSamples);
    expect_all_finite(r);
  }
}

TEST(ParameterEstimator, NonFiniteOrNegativeInputIsRejected) {
  CounterRng rng(110);
  const CameraParams C = random_camera(rng);
  const std::vector<Sample> good = observe(C, random_cloud(rng, 8));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<Sample>> bad(6, good);
  bad[0][2].F_mm.y() = nan;
  bad[1][4].pixel_px.x() = nan;
  bad[2][0].F_mm.z() = -inf;
  bad[3][7].pixel_px.y() = inf;
  bad[4][3].weight = inf;
  bad[5][5].weight = -1.0;
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const FitResult r = fit_camera(bad[i]);
    EXPECT_EQ(r.status, FitStatus::kNonFiniteInput) << "case " << i;
    expect_all_finite(r);
  }
  // a zero-weight sample still has to be finite: NaN anywhere is a bug upstream.
  std::vector<Sample> zero_weight_nan = good;
  zero_weight_nan[1].weight = 0.0;
  zero_weight_nan[1].F_mm.x() = nan;
  EXPECT_EQ(fit_camera(zero_weight_nan).status, FitStatus::kNonFiniteInput);
}

TEST(ParameterEstimator, SingularNormalMatrix) {
  CounterRng rng(111);
  // every F seen at the same pixel: the best model has scale 0, where (3)'s Jacobian wrt C1..C4 is
  // 0.
  std::vector<Sample> same_pixel = observe(random_camera(rng), random_cloud(rng, 10));
  for (Sample& s : same_pixel) s.pixel_px = {320.0, 240.0};
  FitResult r = fit_camera(same_pixel);
  EXPECT_EQ(r.status, FitStatus::kSingularNormalMatrix);
  expect_all_finite(r);
  // nearly collinear (1e-7 of the length off the line): not degenerate by the 1e-9 rule, but the
  // direction across the line is determined 10⁷ times worse than along it.
  std::vector<Eigen::Vector3d> F;
  for (int i = 0; i < 10; ++i) {
    F.push_back(Eigen::Vector3d(400.0, 0.0, 200.0) + i * Eigen::Vector3d(20.0, 0.0, 0.0) +
                (i % 3) * Eigen::Vector3d(0.0, 2e-5, 1e-5));
  }
  r = fit_camera(observe(random_camera(rng), F, &rng, 0.3));
  EXPECT_EQ(r.status, FitStatus::kSingularNormalMatrix);
  expect_all_finite(r);
}

TEST(ParameterEstimator, IterationCapIsReported) {
  CounterRng rng(112);
  FitOptions options;
  options.max_iterations = 1;
  options.cost_tolerance = 0.0;
  options.step_tolerance = 0.0;
  const FitResult r =
      fit_camera(observe(random_camera(rng), random_cloud(rng, 12), &rng, 0.5), options);
  EXPECT_EQ(r.status, FitStatus::kMaxIterations);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_FALSE(r.converged());
  expect_all_finite(r);
  EXPECT_GT(r.rms_px, 0.0);
}

TEST(ParameterEstimator, StatusNames) {
  EXPECT_STREQ(to_string(FitStatus::kConverged), "converged");
  EXPECT_STREQ(to_string(FitStatus::kMaxIterations), "max_iterations");
  EXPECT_STREQ(to_string(FitStatus::kTooFewSamples), "too_few_samples");
  EXPECT_STREQ(to_string(FitStatus::kDegenerateSamples), "degenerate_samples");
  EXPECT_STREQ(to_string(FitStatus::kSingularNormalMatrix), "singular_normal_matrix");
  EXPECT_STREQ(to_string(FitStatus::kNonFiniteInput), "non_finite_input");
  EXPECT_STREQ(to_string(FitStatus::kDiverged), "diverged");
  EXPECT_STREQ(to_string(FitStatus::kIllConditioned), "ill_conditioned");
  EXPECT_STREQ(to_string(FitStatus::kAmbiguous), "ambiguous");
  EXPECT_STREQ(to_string(FitStatus::kInconsistentSamples), "inconsistent_samples");
}

TEST(ParameterEstimator, FitRmsIsEquationEight) {
  CameraParams C;
  C << 1.0, 0.0, 0.0, 0.0, 0.0, 0.0;  // identity: (Xm, Ym) = (Fx, Fy)
  std::vector<Sample> samples(2);
  samples[0].F_mm = {1.0, 2.0, 3.0};
  samples[0].pixel_px = {4.0, 6.0};  // error (3, 4): 25
  samples[1].F_mm = {0.0, 0.0, 0.0};
  samples[1].pixel_px = {0.0, 1.0};  // error (0, 1): 1
  samples[1].weight = 7.0;           // (8) is unweighted
  EXPECT_DOUBLE_EQ(fit_rms_px(C, samples), std::sqrt(26.0 / 2.0));
  EXPECT_EQ(fit_rms_px(C, {}), 0.0);
}

// A pinhole camera looking at p_W_look from distance_mm: x right, y down, z forward.
struct Pinhole {
  Eigen::Matrix3d R_CW;
  Eigen::Vector3d p_WC;
  double f_px = 1800.0;
  Eigen::Vector2d principal_px{319.5, 239.5};  // the centre of a 640 x 480 image (image.hpp)

  Pinhole(const Eigen::Vector3d& p_W_look, double distance_mm, double azimuth_rad,
          double elevation_rad) {
    const Eigen::Vector3d back(std::cos(azimuth_rad) * std::cos(elevation_rad),
                               std::sin(azimuth_rad) * std::cos(elevation_rad),
                               std::sin(elevation_rad));
    p_WC = p_W_look + distance_mm * back;
    const Eigen::Vector3d z = -back;
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d y = z.cross(x);
    R_CW.row(0) = x;
    R_CW.row(1) = y;
    R_CW.row(2) = z;
  }
  Eigen::Vector3d p_C(const Eigen::Vector3d& p_W) const { return R_CW * (p_W - p_WC); }
  Eigen::Vector2d pixel(const Eigen::Vector3d& p_W) const {
    const Eigen::Vector3d p = p_C(p_W);
    return principal_px + f_px * p.head<2>() / p.z();
  }
};

TEST(ParameterEstimator, PerspectiveTrajectoryFitsWithinTheWeakPerspectiveError) {
  // 21 steps of a curved trajectory toward the paper's target, seen by a perspective camera 2.2 m
  // away. The six-parameter model cannot be exact, but weak perspective (scale f/Z0 at the look-at
  // point's depth Z0 = 2200 mm, the camera's rows as rotation) is one member of its family, so the
  // least-squares fit's rms (8) can be no larger than weak perspective's, computed independently
  // here: at each point |perspective − weak| = |pixel − principal| |Z − Z0| / Z0.
  const Eigen::Vector3d start(250.0, 300.0, 300.0), target(512.949, -243.686, 132.3);
  std::vector<Eigen::Vector3d> F;
  for (int k = 0; k <= 20; ++k) {
    const double s = k / 20.0;
    // two bulges of different shape, so that the F's span 3-D (a plane would be fitted exactly by
    // the in-plane affine map, which the six parameters can always represent).
    F.push_back(start + s * (target - start) +
                std::sin(std::numbers::pi * s) * Eigen::Vector3d(40.0, 60.0, 50.0) +
                std::sin(2.0 * std::numbers::pi * s) * Eigen::Vector3d(-30.0, 20.0, 40.0));
  }
  const Eigen::Vector3d look(450.0, 0.0, 200.0);
  for (const double azimuth_deg : {-60.0, 0.0, 75.0}) {
    const Pinhole camera(look, 2200.0, azimuth_deg * std::numbers::pi / 180.0,
                         15.0 * std::numbers::pi / 180.0);
    std::vector<Sample> samples;
    double weak_sum = 0.0;
    for (const Eigen::Vector3d& f : F) {
      Sample s;
      s.F_mm = f;
      s.pixel_px = camera.pixel(f);
      ASSERT_TRUE(s.pixel_px.x() > -0.5 && s.pixel_px.x() < 639.5 && s.pixel_px.y() > -0.5 &&
                  s.pixel_px.y() < 479.5)
          << "point off the 640 x 480 image";
      const double Z = camera.p_C(f).z();
      weak_sum += ((s.pixel_px - camera.principal_px) * (Z - 2200.0) / 2200.0).squaredNorm();
      samples.push_back(s);
    }
    const double weak_rms_px = std::sqrt(weak_sum / static_cast<double>(F.size()));
    const FitResult r = fit_camera(samples);
    std::cout << "azimuth " << azimuth_deg << " deg: fit rms (8) " << r.rms_px
              << " px, weak-perspective rms " << weak_rms_px << " px, " << r.iterations
              << " iterations\n";
    ::testing::Test::RecordProperty("perspective_rms_px_az" + std::to_string(int(azimuth_deg)),
                                    std::to_string(r.rms_px));
    ASSERT_EQ(r.status, FitStatus::kConverged);
    ASSERT_TRUE(std::isfinite(r.rms_px));
    // the fit is the minimum over a family containing weak perspective (1e-12 for rounding).
    EXPECT_LE(r.rms_px, weak_rms_px * (1.0 + 1e-12));
    EXPECT_GT(r.rms_px, 0.0);  // perspective is not in the family
    // first-order optimality, recomputed here: Aᵀ R = 0. Per parameter, relative to √(Σ A_k²) √J
    // (the size of its terms, Cauchy-Schwarz); rounding leaves ~1e-15, the stopping rule less than
    // ~1e-9; 1e-7 is a margin, and still far below what a non-minimum would show (~1).
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    Eigen::Matrix<double, 6, 1> column_norm2 = Eigen::Matrix<double, 6, 1>::Zero();
    double J = 0.0;
    for (const Sample& s : samples) {
      const Eigen::Matrix<double, 2, 6> A = jacobian_wrt_params(r.C, s.F_mm);
      const Eigen::Vector2d R = s.pixel_px - project(r.C, s.F_mm);
      g += A.transpose() * R;
      column_norm2 += A.colwise().squaredNorm().transpose();
      J += R.squaredNorm();
    }
    for (int k = 0; k < 6; ++k) {
      EXPECT_LE(std::abs(g(k)), 1e-7 * std::sqrt(column_norm2(k) * J)) << "parameter C" << k + 1;
    }
  }
}

}  // namespace
}  // namespace sm7::vision
