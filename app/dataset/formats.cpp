#include "app/dataset/formats.hpp"

#include <sstream>

#include "app/infra/errors.hpp"

namespace sm7::app {

DatasetFormats parse_dataset_formats(const std::string& text) {
  DatasetFormats f{false, false, false};
  std::stringstream s(text);
  std::string name;
  bool any = false;
  while (std::getline(s, name, ',')) {
    bool* flag = name == "native" ? &f.native
                 : name == "bop"  ? &f.bop
                 : name == "coco" ? &f.coco
                                  : nullptr;
    if (!flag) {
      throw UserError("--format: unknown format '" + name +
                      "' (expected a comma-separated list of " + kDefaultDatasetFormats + ")");
    }
    if (*flag) throw UserError("--format: '" + name + "' is given twice");
    *flag = true, any = true;
  }
  if (!any || (!text.empty() && text.back() == ','))
    throw UserError("--format: expected a comma-separated list of " +
                    std::string(kDefaultDatasetFormats) + ", got '" + text + "'");
  return f;
}

}  // namespace sm7::app
