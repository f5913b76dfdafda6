#pragma once
// `sm7sim status DIR... [--json]`: how far a sharded dataset or sweep is (docs/datasets.md, "How
// far is it"). Each DIR is read as a dataset folder (dataset.json) or a sweep folder (sweep.json),
// never changed; the folders are judged together (app/infra/work_status.hpp) and printed, as text
// or as JSON. Exit 0 when the work is done and merged, 3 when work remains; a DIR that does not
// exist or is neither folder is bad input (UserError, exit 2) before anything is printed.
#include <string>
#include <vector>

namespace sm7::app {

int run_status(const std::vector<std::string>& dirs, bool json);

}  // namespace sm7::app
