#pragma once
// The one rule that splits a command's units of work (a dataset's samples, a sweep's points) into
// shards for a Slurm array or GNU parallel: shard K of N owns the units K, K + N, K + 2N, ...; the
// shards' folders are merged into the folder one unsharded run writes.
#include <string>

namespace sm7::app {

struct Shard {
  int index = 0;  // K
  int count = 1;  // N
  bool owns(int unit) const { return unit % count == index; }
};

// "K/N" with 0 <= K < N (at most nine digits each); UserError naming --shard otherwise. `units`
// names what is split ("samples", "points") for the message.
Shard parse_shard(const std::string& text, const std::string& units);

}  // namespace sm7::app
