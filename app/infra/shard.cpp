#include "app/infra/shard.hpp"

#include <regex>

#include "app/infra/errors.hpp"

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

}  // namespace sm7::app
