// The lens model without rendering: cv::projectPoints through sim::lens_project against the
// Brown-Conrady formula written out here, the remap's maps against the lens and against the ideal
// image's frustum, MuJoCo's frustum of fovy_deg against the pixel frustum, and the refusal of a
// distortion that folds the image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/gl_frustum.hpp"
#include "sim/lens_distortion.hpp"
#include "sim/render_plan.hpp"

namespace sm7::sim {
namespace {

// OpenCV's distortion model (the calib3d documentation's equations), written independently.
Eigen::Vector2d brown_conrady(const Intrinsics& K, const Distortion& d, const Eigen::Vector3d& p) {
  const double x = p.x() / p.z(), y = p.y() / p.z();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + d.k1 * r2 + d.k2 * r2 * r2 + d.k3 * r2 * r2 * r2;
  const double xd = x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y;
  return {K.fx_px * xd + K.cx_px, K.fy_px * yd + K.cy_px};
}

const Intrinsics kK{810.0, 790.0, 322.0, 236.0};
const Distortion kBarrel{-0.3, 0.12, 0.002, -0.0015, 0.0};
constexpr int kW = 640, kH = 480;

TEST(LensDistortion, ProjectionIsOpenCvsBrownConradyModel) {
  const Distortion d{-0.3, 0.12, 0.002, -0.0015, 0.05};
  for (double x : {-0.4, -0.1, 0.0, 0.2, 0.45})
    for (double y : {-0.3, 0.0, 0.1, 0.33}) {
      const Eigen::Vector3d p(x * 1500.0, y * 1500.0, 1500.0);
      // 1e-9 px: both are double arithmetic on the same formula.
      EXPECT_LE((lens_project(kK, d, p) - brown_conrady(kK, d, p)).norm(), 1e-9) << x << " " << y;
    }
}

TEST(LensDistortion, SensorMapSamplesTheRayEachPixelSees) {
  const LensRemap r = make_lens_remap(kK, kBarrel, kW, kH, LensImage::kSensor);
  EXPECT_LE(r.max_round_trip_px, kRoundTripTolerancePx);
  // The ideal image's pixel (i, j) sees the ray through its centre: from its frustum alone (left and
  // right follow the viewport's aspect, as mjr_render sets them).
  const GlFrustum& f = r.ideal_frustum;
  const double pixel = (f.top - f.bottom) / r.ideal_height_px;
  const double left = f.center - 0.5 * r.ideal_width_px * pixel;
  double worst = 0.0;
  for (int v = 0; v < kH; v += 7)
    for (int u = 0; u < kW; u += 9) {
      const double i = r.map_x.at<float>(v, u), j = r.map_y.at<float>(v, u);
      // Inside the ideal image with room for bilinear interpolation's neighbours.
      ASSERT_GE(i, 0.0);
      ASSERT_GE(j, 0.0);
      ASSERT_LE(i, r.ideal_width_px - 1.0);
      ASSERT_LE(j, r.ideal_height_px - 1.0);
      const Eigen::Vector3d ray(left + (i + 0.5) * pixel, -(f.top - (j + 0.5) * pixel), 1.0);
      worst = std::max(worst, (lens_project(kK, kBarrel, ray) - Eigen::Vector2d(u, v)).norm());
    }
  // 1e-3 px: float maps (about 3e-5 px at these coordinates) and the round trip's tolerance.
  EXPECT_LE(worst, 1e-3);
}

TEST(LensDistortion, RectifiedMapIsTheInverseOfK) {
  const LensRemap r = make_lens_remap(kK, Distortion{}, kW, kH, LensImage::kRectified);
  const double f = std::max(kK.fx_px, kK.fy_px);
  // Along each row the map moves by f / fx ideal pixels per pixel, along each column by f / fy.
  EXPECT_NEAR(r.map_x.at<float>(100, 201) - r.map_x.at<float>(100, 200), f / kK.fx_px, 1e-4);
  EXPECT_NEAR(r.map_y.at<float>(101, 200) - r.map_y.at<float>(100, 200), f / kK.fy_px, 1e-4);
  EXPECT_NEAR(r.map_x.at<float>(100, 201) - r.map_x.at<float>(99, 201), 0.0, 1e-4);
}

TEST(LensDistortion, LabelMapSamplesTheImagesOwnRays) {
  const int scale = 5;
  const LensRemap r = make_label_remap(kK, kW, kH, scale);
  // The ray the ideal frustum gives an ideal pixel position (x right, y down, z = 1): its pixels
  // are (top - bottom) / H square, its left edge at centre - W / H (top - bottom) / 2.
  const GlFrustum& fr = r.ideal_frustum;
  const double pitch = (fr.top - fr.bottom) / r.ideal_height_px;
  const double left = fr.center - 0.5 * r.ideal_width_px * pitch;
  double worst = 0.0;
  for (int v = 0; v < kH; v += 7) {
    for (int u = 0; u < kW; u += 5) {
      const double i = r.map_x.at<float>(v, u), j = r.map_y.at<float>(v, u);
      // fx is the larger focal length: every image column is an ideal one exactly.
      EXPECT_EQ(i, std::round(i)) << u << " " << v;
      ASSERT_GE(i, 0.0);
      ASSERT_GE(j, 0.0);
      ASSERT_LT(i, r.ideal_width_px - 1.0);
      ASSERT_LT(j, r.ideal_height_px - 1.0);
      const double x = left + (i + 0.5) * pitch, y = -fr.top + (j + 0.5) * pitch;
      worst = std::max(worst, std::hypot(kK.fx_px * x + kK.cx_px - u, kK.fy_px * y + kK.cy_px - v));
    }
  }
  // In image pixels; float maps hold the positions to about 2e-4 ideal pixels.
  EXPECT_LE(worst, 1e-4);
  // Along the other axis scale fx / fy ideal pixels per image pixel: the nearest ideal centre is
  // within 0.5 fy / (scale fx) image px.
  EXPECT_NEAR(r.map_y.at<float>(101, 0) - r.map_y.at<float>(100, 0), scale * kK.fx_px / kK.fy_px,
              1e-3);
}

TEST(LensDistortion, OnlyAnAffineRemapGetsTheLabelPlan) {
  CameraSpec c{"c", {0, 0, 1000}, {0, 1000, 0}, 30.0, kW, kH, kK, {}};
  EXPECT_TRUE(label_plan(plan_inputs(c)).fine_labels);  // fx != fy, undistorted
  c.distortion = kBarrel;
  EXPECT_FALSE(label_plan(plan_inputs(c)).fine_labels);  // the sensor's image: the lens's remap
  EXPECT_TRUE(label_plan(plan_inputs(c, LensImage::kRectified)).fine_labels);
  c.intrinsics->fy_px = c.intrinsics->fx_px;  // square pixels: the rectified view has no remap
  EXPECT_FALSE(label_plan(plan_inputs(c, LensImage::kRectified)).fine_labels);
  EXPECT_FALSE(label_plan(plan_inputs(c, LensImage::kRectified)).remap.has_value());
}

TEST(GlFrustum, FovyIsTheCentredPixelFrustum) {
  const double fovy = 18.0, f = 0.5 * kH / std::tan(0.5 * fovy * M_PI / 180.0);
  const GlFrustum a = frustum_from_fovy(fovy);
  const GlFrustum b = frustum_from_pixels(f, 0.5 * (kW - 1), 0.5 * (kH - 1), kW, kH);
  EXPECT_NEAR(a.center, b.center, 1e-12);
  EXPECT_NEAR(a.bottom, b.bottom, 1e-12);
  EXPECT_NEAR(a.top, b.top, 1e-12);
}

TEST(GlFrustum, OffCentrePrincipalPointShiftsTheFrustum) {
  // The principal point 20.5 px right of and 10 px below the centre: the frustum's centre moves
  // right by 20.5 / f, and its top grows by 10 / f as its bottom shrinks.
  const double f = 800.0;
  const GlFrustum c = frustum_from_pixels(f, 319.5, 239.5, kW, kH);
  const GlFrustum o = frustum_from_pixels(f, 299.0, 249.5, kW, kH);
  EXPECT_NEAR(o.center - c.center, 20.5 / f, 1e-12);
  EXPECT_NEAR(o.top - c.top, 10.0 / f, 1e-12);
  EXPECT_NEAR(o.bottom - c.bottom, 10.0 / f, 1e-12);
  EXPECT_NEAR(o.top - o.bottom, kH / f, 1e-12);
}

TEST(LensDistortion, AcceptsAModerateLens) {
  EXPECT_EQ(lens_problem(kK, kBarrel, kW, kH), std::nullopt);
}

TEST(LensDistortion, RefusesADistortionThatFoldsTheImage) {
  // k1 = -2: g'(r) = 1 - 6 r² vanishes at r = 0.41, where g = 0.27, short of the corners' 0.5.
  const auto radial = lens_problem(kK, Distortion{-2.0, 0.0, 0.0, 0.0, 0.0}, kW, kH);
  ASSERT_TRUE(radial.has_value());
  EXPECT_NE(radial->find("does not fold the image"), std::string::npos) << *radial;
  // Pincushion that turns back further out: k1 = 0.5, k2 = -3 (g' = 1 + 1.5 r² - 15 r⁴ < 0 past
  // r = 0.56, where g = 0.48, short of the corners' 0.50).
  EXPECT_TRUE(lens_problem(kK, Distortion{0.5, -3.0, 0.0, 0.0, 0.0}, kW, kH).has_value());
}

TEST(RenderPlan, OnlyLensCamerasLeaveMujocosOwnFrustum) {
  CameraSpec c;
  c.width_px = kW, c.height_px = kH;
  const RenderPlan plain = render_plan(c);
  EXPECT_FALSE(plain.frustum.has_value());
  EXPECT_FALSE(plain.remap.has_value());
  c.intrinsics = Intrinsics{800.0, 800.0, 300.0, 250.0};  // square pixels: the frustum alone
  const RenderPlan square = render_plan(c);
  EXPECT_TRUE(square.frustum.has_value());
  EXPECT_FALSE(square.remap.has_value());
  EXPECT_FALSE(lens_remapped(c));
  c.intrinsics->fx_px = 820.0;  // non-square: a remap
  EXPECT_TRUE(lens_remapped(c));
  EXPECT_TRUE(render_plan(c).remap.has_value());
  c.intrinsics->fx_px = 800.0;
  c.distortion.k1 = -0.1;  // distorted: a remap for the sensor, none for the rectified image
  EXPECT_TRUE(lens_remapped(c, LensImage::kSensor));
  EXPECT_FALSE(lens_remapped(c, LensImage::kRectified));
}

}  // namespace
}  // namespace sm7::sim
