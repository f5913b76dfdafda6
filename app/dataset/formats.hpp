#pragma once
// Which dataset-level files a dataset run writes (--format): `native` labels.csv, `bop` the BOP
// scene-wise folder bop/ (app/dataset/bop.hpp), `coco` annotations.json (app/dataset/coco.hpp).
// samples/ (from which every format is made, and which resume and merge read) and the summary
// files are always written.
#include <string>

namespace sm7::app {

struct DatasetFormats {
  bool native = true, bop = true, coco = true;
};

inline constexpr const char* kDefaultDatasetFormats = "native,bop,coco";

// A comma-separated list of native, bop and coco; UserError naming an unknown or repeated entry.
DatasetFormats parse_dataset_formats(const std::string& text);

}  // namespace sm7::app
