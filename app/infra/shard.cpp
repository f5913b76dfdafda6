#include "app/infra/shard.hpp"

#include <filesystem>
#include <regex>

#include "app/infra/errors.hpp"
#include "app/infra/format.hpp"

namespace sm7::app {

Shard parse_shard(const std::string& text, const std::string& units) {
  static const std::regex kShard("([0-9]{1,9})/([0-9]{1,9})");
  std::smatch m;
  if (std::regex_match(text, m, kShard)) {
    const Shard s{std::stoi(m[1]), std::stoi(m[2])};
    if (s.count >= 1 && s.index < s.count) return s;
  }
  throw UserError("--shard: expected K/N with 0 <= K < N (shard K makes the " + units +
                  " K, K+N, K+2N, ...), got '" + text + "'");
}

void check_shard_fits(const Shard& shard, int total, const std::string& unit,
                      const std::string& source) {
  if (shard.count <= total) return;
  throw UserError("--shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) +
                  ": " + std::to_string(shard.count) + " shards of the " + counted(total, unit) +
                  " of " + source + " leave some shards nothing to make; expected N <= " +
                  std::to_string(total));
}

void check_distinct_folders(const std::vector<std::string>& dirs, const std::string& command) {
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      std::error_code ec;
      if (std::filesystem::equivalent(dirs[i], dirs[j], ec))
        throw UserError(command + ": " + dirs[i] + " is given twice (also as " + dirs[j] + ")");
    }
  }
}

}  // namespace sm7::app
