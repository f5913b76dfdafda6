#pragma once
// The calibrated baseline's camera model (docs/methods.md#pinhole): a full pinhole projection
// P (3 x 4, 11 degrees of freedom) fitted to points F (mm) and their pixels by the normalised direct
// linear transformation (Hartley and Zisserman, Multiple View Geometry, 2nd ed., alg. 7.1) refined
// by Gauss-Newton on the reprojection error; and a point triangulated from its pixels in several
// calibrated cameras (linear, then Gauss-Newton on the reprojection error, ibid. ch. 12). Written
// here rather than taken from OpenCV's calibrateCamera, which wants a planar pattern's views or an
// intrinsic guess; the DLT is a few lines of Eigen and needs neither.
#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

namespace sm7::vision {

using ProjectionMatrix = Eigen::Matrix<double, 3, 4>;

struct PointPixel {
  Eigen::Vector3d F_mm = Eigen::Vector3d::Zero();
  Eigen::Vector2d pixel_px = Eigen::Vector2d::Zero();
};

enum class PinholeFitStatus { kConverged, kTooFewPoints, kDegeneratePoints, kNonFiniteInput };
const char* to_string(PinholeFitStatus s);

struct PinholeFit {
  PinholeFitStatus status = PinholeFitStatus::kTooFewPoints;
  ProjectionMatrix P = ProjectionMatrix::Zero();  // |P| = 1, meaningful when ok()
  double rms_px = 0.0;                            // reprojection error over the points
  int iterations = 0;
  bool ok() const { return status == PinholeFitStatus::kConverged; }
};

// The pixel of F under P.
Eigen::Vector2d project_pinhole(const ProjectionMatrix& P, const Eigen::Vector3d& F_mm);

// At least 6 points, not all on one plane (the DLT of a plane is singular).
PinholeFit fit_pinhole(std::span<const PointPixel> points);

struct Triangulation {
  bool ok = false;
  Eigen::Vector3d F_mm = Eigen::Vector3d::Zero();
  std::vector<double> residual_px;  // per camera given, |reprojection − pixel|
};

// The point whose pixels in cameras P[k] are pixel[k] (at least two cameras).
Triangulation triangulate(const std::vector<ProjectionMatrix>& P,
                          const std::vector<Eigen::Vector2d>& pixel_px);

}  // namespace sm7::vision
