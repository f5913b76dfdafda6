#pragma once
// The one rule that splits a command's units of work (a dataset's samples, a sweep's points) into
// shards for a Slurm array or GNU parallel: shard K of N owns the units K, K + N, K + 2N, ...; the
// shards' folders are merged into the folder one unsharded run writes.
#include <string>
#include <vector>

namespace sm7::app {

struct Shard {
  int index = 0;  // K
  int count = 1;  // N
  bool owns(int unit) const { return unit % count == index; }
};

// "K/N" with 0 <= K < N (at most nine digits each); UserError naming --shard otherwise. `units`
// names what is split ("samples", "points") for the message.
Shard parse_shard(const std::string& text, const std::string& units);

// UserError when `shard`'s N is larger than the `total` units of `source` (a spec file), so that
// some shards would make nothing; `unit` is the singular noun ("sample", "point").
void check_shard_fits(const Shard& shard, int total, const std::string& unit,
                      const std::string& source);

// UserError when one folder is given twice to `command`'s merge (the same files, by whatever path).
void check_distinct_folders(const std::vector<std::string>& dirs, const std::string& command);

}  // namespace sm7::app
