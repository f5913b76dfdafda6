#include "app/dataset/detections_file.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

#include "app/dataset/coco.hpp"
#include "app/infra/errors.hpp"

namespace sm7::app {
namespace {

using Json = nlohmann::json;

// nlohmann's parser keeps the last of duplicated keys; this callback refuses them.
Json parse_without_duplicates(const std::string& text, const std::string& file) {
  std::vector<std::set<std::string>> keys;
  return Json::parse(text, [&](int, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
        keys.emplace_back();
        break;
      case Json::parse_event_t::object_end:
        keys.pop_back();
        break;
      case Json::parse_event_t::key: {
        const std::string key = parsed.get<std::string>();
        if (!keys.back().insert(key).second)
          throw UserError(file + ": key '" + key + "' given twice in one object");
        break;
      }
      default:
        break;
    }
    return true;
  });
}

double finite_number(const Json& v, const std::string& where) {
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    throw UserError(where + ": expected a finite number, got " + v.dump());
  return v.get<double>();
}

}  // namespace

std::vector<KeypointDt> read_detections_file(const std::filesystem::path& path,
                                             const std::set<long>& image_ids) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError(file + ": --detections: cannot be read");
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  Json results;
  try {
    results = parse_without_duplicates(text, file);
  } catch (const Json::exception& e) {
    throw UserError(file + ": not valid JSON (" + e.what() + ")");
  }
  if (!results.is_array())
    throw UserError(file + ": expected a JSON array of COCO keypoint results");
  std::vector<KeypointDt> dts;
  for (std::size_t n = 0; n < results.size(); ++n) {
    const Json& r = results[n];
    const std::string where = file + ": result " + std::to_string(n);
    if (!r.is_object()) throw UserError(where + ": expected an object");
    for (const char* key : {"image_id", "category_id", "keypoints", "score"}) {
      if (!r.contains(key)) throw UserError(where + ": key '" + key + "' is missing");
    }
    KeypointDt d;
    if (!r["image_id"].is_number_integer() || !image_ids.count(r["image_id"].get<long>()))
      throw UserError(where + ": 'image_id': expected the id of an image of the dataset, got " +
                      r["image_id"].dump());
    d.image_id = r["image_id"].get<long>();
    if (!r["category_id"].is_number_integer() || r["category_id"].get<long>() != kTagCategoryId)
      throw UserError(where + ": 'category_id': expected " + std::to_string(kTagCategoryId) +
                      " (the tag), got " + r["category_id"].dump());
    const Json& k = r["keypoints"];
    const std::size_t expected = 3 * kTagKeypointSigmas.size();
    if (!k.is_array() || k.size() != expected)
      throw UserError(where + ": 'keypoints': expected " + std::to_string(expected) +
                      " numbers (x, y, v of each of the " +
                      std::to_string(kTagKeypointSigmas.size()) + " keypoints)");
    for (std::size_t i = 0; i < k.size(); ++i)
      d.keypoints.push_back(
          finite_number(k[i], where + ": 'keypoints'[" + std::to_string(i) + "]"));
    d.score = finite_number(r["score"], where + ": 'score'");
    if (r.contains("bbox")) {
      const Json& b = r["bbox"];
      if (!b.is_array() || b.size() != 4)
        throw UserError(where + ": 'bbox': expected [x, y, width, height]");
      std::array<double, 4> box{};
      for (int i = 0; i < 4; ++i)
        box[i] = finite_number(b[i], where + ": 'bbox'[" + std::to_string(i) + "]");
      if (box[2] < 0 || box[3] < 0)
        throw UserError(where + ": 'bbox': expected a width and height >= 0");
      d.bbox = box;
    }
    if (!dts.empty() && dts.front().bbox.has_value() != d.bbox.has_value())
      throw UserError(where +
                      ": 'bbox': given in some results and not in others (COCO's loadRes "
                      "decides from the first result; give it in all or none)");
    dts.push_back(std::move(d));
  }
  return dts;
}

std::string detections_file_text(const std::vector<KeypointDt>& dts) {
  nlohmann::ordered_json results = nlohmann::ordered_json::array();  // keys in COCO's order
  for (const KeypointDt& d : dts)
    results.push_back({{"image_id", d.image_id},
                       {"category_id", kTagCategoryId},
                       {"keypoints", d.keypoints},
                       {"score", d.score}});
  return results.dump() + "\n";
}

}  // namespace sm7::app
