#include "app/dataset/reports.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "app/dataset/bop.hpp"
#include "app/dataset/coco.hpp"
#include "app/dataset/files.hpp"
#include "app/dataset/labels.hpp"
#include "app/dataset/visib_bins.hpp"
#include "app/infra/format.hpp"
#include "app/infra/provenance.hpp"
#include "app/infra/stats.hpp"
#include "app/report/figures.hpp"

namespace sm7::app {
using Json = nlohmann::ordered_json;
namespace {

std::string num(const Json& v, int decimals = 6) {
  return v.is_null() ? "" : fixed_or_empty(v.get<double>(), decimals);
}

std::string labels_csv(const std::vector<Json>& labels) {
  std::ostringstream s;
  s << "sample,camera,image,width_px,height_px,fx_px,fy_px,cx_px,cy_px,camera_x_mm,camera_y_mm,"
       "camera_z_mm,"
       "theta1_deg,theta2_deg,d3_mm,theta4_deg,P_x_mm,P_y_mm,P_z_mm,P_x_px,P_y_px,P_in_image,P_"
       "visible";
  for (int k = 0; k < 4; ++k)
    s << ",corner" << k << "_x_px,corner" << k << "_y_px,corner" << k << "_visible";
  s << ",tag_pixels_unoccluded,tag_pixels_visible,visib_fract,occluders,detected,detected_x_px,"
       "detected_y_px,"
       "centre_error_px,corner_error_max_px,headlight_scale,read_noise_dn,obstacles,occluded_by_"
       "design\n";
  for (const Json& L : labels) {
    const Json& q = L.at("joints");
    for (const Json& cam : L.at("cameras")) {
      const Json& K = cam.at("K");
      const Json& P = cam.at("P");
      s << L.at("index").get<int>() << ',' << cam.at("name").get<std::string>() << ','
        << sample_dir_name(L.at("index").get<int>()) << '/' << cam.at("image").get<std::string>()
        << ',' << cam.at("width_px").get<int>() << ',' << cam.at("height_px").get<int>() << ','
        << num(K[0][0]) << ',' << num(K[1][1]) << ',' << num(K[0][2]) << ',' << num(K[1][2]);
      for (int i = 0; i < 3; ++i) s << ',' << num(cam.at("position_mm")[i]);
      s << ',' << num(q.at("theta1_deg")) << ',' << num(q.at("theta2_deg")) << ','
        << num(q.at("d3_mm")) << ',' << num(q.at("theta4_deg"));
      for (int i = 0; i < 3; ++i) s << ',' << num(P.at("position_mm")[i]);
      const auto pixel = [&](const Json& p) {
        s << ',' << (p.at("pixel_px").is_null() ? "" : num(p["pixel_px"][0])) << ','
          << (p.at("pixel_px").is_null() ? "" : num(p["pixel_px"][1]));
      };
      pixel(P);
      s << ',' << P.at("in_image").get<bool>() << ',' << P.at("visible").get<bool>();
      for (const Json& c : cam.at("tag_corners")) {
        pixel(c);
        s << ',' << c.at("visible").get<bool>();
      }
      std::string occluders;
      for (const Json& o : cam.at("occluders")) {
        // Appended in two steps: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.
        if (!occluders.empty()) occluders += ';';
        occluders += o.at("name").get<std::string>();
      }
      const Json& det = cam.at("detection");
      s << ',' << cam.at("tag_pixels_unoccluded").get<long>() << ','
        << cam.at("tag_pixels_visible").get<long>() << ',' << num(cam.at("visib_fract")) << ','
        << occluders << ',' << !det.is_null() << ','
        << (det.is_null() ? "" : num(det["centre_px"][0])) << ','
        << (det.is_null() ? "" : num(det["centre_px"][1])) << ','
        << (det.is_null() ? "" : num(det["centre_error_px"])) << ','
        << (det.is_null() ? "" : num(det["corner_error_max_px"])) << ','
        << num(L.at("lighting").at("headlight_scale")) << ','
        << num(L.at("sensor").at("read_noise_dn")) << ',' << L.at("obstacles").size() << ','
        << L.at("occluded_by_design").get<bool>() << '\n';
    }
  }
  return s.str();
}

}  // namespace

const std::vector<std::string>& dataset_report_files() {
  static const std::vector<std::string> files = [] {
    std::vector<std::string> f{kCocoFile,
                               kBopDir,
                               "labels.csv",
                               "summary.csv",
                               "summary.json",
                               kProvenanceFile,
                               figure_data_file(kDatasetFigure)};
    for (const std::string& format : figure_formats())
      f.push_back(std::string(kDatasetFigure) + "." + format);
    return f;
  }();
  return files;
}

DatasetSummary write_dataset_reports(const std::filesystem::path& dir,
                                     const std::vector<Json>& labels, const Json& dataset,
                                     const DatasetFormats& formats) {
  DatasetSummary sum;
  sum.samples = static_cast<int>(labels.size());
  int designed = 0, partly = 0, fully = 0, detected = 0;
  // every image with the tag rendered, and of those hidden partly or fully: by some obstacle, or
  // only by the robot's own tool
  std::vector<ImageOutcome> outcomes, by_obstacle_images, by_robot_only_images;
  for (const Json& L : labels) {
    bool hidden = false, by_obstacle = false;
    designed += L.at("occluded_by_design").get<bool>() ? 1 : 0;
    for (const Json& cam : L.at("cameras")) {
      ++sum.images;
      if (cam.at("visib_fract").is_null()) continue;
      ++sum.images_with_tag;
      const double v = cam["visib_fract"].get<double>();
      hidden = hidden || v < 1.0;
      partly += v > 0.0 && v < 1.0 ? 1 : 0;
      fully += v == 0.0 ? 1 : 0;
      bool obstacle_here = false;
      for (const Json& o : cam.at("occluders"))
        obstacle_here = obstacle_here || o.at("name").get<std::string>() != kRobotOccluder;
      by_obstacle = by_obstacle || obstacle_here;
      ImageOutcome o;
      o.visib_fract = v;
      if (!cam.at("detection").is_null()) {
        o.detected = true, ++detected;
        if (!cam["detection"]["centre_error_px"].is_null())
          o.centre_error_px = cam["detection"]["centre_error_px"].get<double>();
      }
      outcomes.push_back(o);
      if (obstacle_here) {
        by_obstacle_images.push_back(o);
      } else if (v < 1.0) {
        by_robot_only_images.push_back(o);
      }
    }
    sum.occluded_samples += hidden ? 1 : 0;
    sum.obstacle_samples += by_obstacle ? 1 : 0;
  }
  sum.detection_rate = sum.images_with_tag ? double(detected) / sum.images_with_tag : 0.0;
  const std::vector<VisibBin> bins = visib_bins(outcomes);
  sum.table = visib_bins_table(bins, false);
  // The summary figure's data: one row per bin (a bar of images, a point of each curve).
  std::ostringstream figure;
  figure << "dataset,visib_fract_lo,visib_fract_hi,images,detected,detection_rate,"
            "centre_error_mean_px,centre_error_median_px,centre_error_max_px\n";
  for (const VisibBin& b : bins) {
    const double r = b.detection_rate();
    const std::vector<double>& e = b.centre_errors;
    figure << csv_field(dataset.value("name", "")) << ',' << exact(b.lo) << ',' << exact(b.hi)
           << ',' << b.images << ',' << b.detected << ',' << exact(r) << ',' << exact(mean_of(e))
           << ',' << exact(median(e)) << ',' << exact(max_of(e)) << '\n';
  }

  Json summary;
  summary["name"] = dataset.value("name", "");
  summary["samples"] = sum.samples;
  summary["images"] = sum.images;
  summary["images_with_tag"] = sum.images_with_tag;
  summary["occluded_share_spec"] = dataset.value("occluded_share", 0.0);
  summary["samples_occluded_by_design"] = designed;
  summary["samples_with_tag_hidden"] = sum.occluded_samples;
  summary["samples_with_tag_hidden_by_obstacle"] = sum.obstacle_samples;
  // What occluded_share asks for: obstacles (the robot's own tool hides a little of many tags).
  summary["occluded_share_achieved"] =
      sum.samples ? double(sum.obstacle_samples) / sum.samples : 0.0;
  summary["images_partly_hidden"] = partly;
  summary["images_fully_hidden"] = fully;
  summary["detection_rate"] = sum.detection_rate;
  summary["by_visib_fract"] = visib_bins_json(bins, false);
  // The same bins of the hidden images split by what hides the tag (the robot's tool covers an edge
  // of many tags; an obstacle, more), with each part's least visible fraction.
  const auto hidden_part = [](const std::vector<ImageOutcome>& images) {
    Json part;
    part["images"] = images.size();
    part["visib_fract_min"] = nullptr;
    for (const ImageOutcome& o : images)
      if (part["visib_fract_min"].is_null() ||
          o.visib_fract < part["visib_fract_min"].get<double>())
        part["visib_fract_min"] = o.visib_fract;
    part["by_visib_fract"] = visib_bins_json(visib_bins(images), false);
    return part;
  };
  summary["hidden_by_obstacle"] = hidden_part(by_obstacle_images);
  summary["hidden_by_robot_only"] = hidden_part(by_robot_only_images);

  std::error_code ec;
  if (formats.coco) {
    write_bytes_atomically(dir / kCocoFile, coco_annotations(labels, dataset, dir).dump() + "\n");
  } else {
    std::filesystem::remove(dir / kCocoFile, ec);
  }
  if (formats.bop) {
    write_bop(dir, labels);
  } else {
    std::filesystem::remove_all(dir / kBopDir, ec);
  }
  if (formats.native) {
    write_bytes_atomically(dir / "labels.csv", labels_csv(labels));
  } else {
    std::filesystem::remove(dir / "labels.csv", ec);
  }
  write_bytes_atomically(dir / "summary.csv", visib_bins_csv(bins, false));
  write_bytes_atomically(dir / "summary.json", summary.dump(2) + "\n");
  write_bytes_atomically(dir / figure_data_file(kDatasetFigure), figure.str());
  return sum;
}

}  // namespace sm7::app
