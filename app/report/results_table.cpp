#include "app/report/results_table.hpp"

#include <cstdio>

#include "app/infra/format.hpp"

namespace sm7::app {

std::string placement_columns(const Stats& e) {
  char cells[128];
  std::snprintf(cells, sizeof(cells), "%30s %6s %6s %6s", fixed(value_or_nan(e, e.mean)).c_str(),
                fixed(value_or_nan(e, e.std)).c_str(), fixed(value_or_nan(e, e.min)).c_str(),
                fixed(value_or_nan(e, e.max)).c_str());
  return cells;
}

std::string placed_column(int placed, int trials) {
  char cell[32];
  std::snprintf(cell, sizeof(cell), "%3d/%-3d", placed, trials);
  return cell;
}

}  // namespace sm7::app
