#pragma once
// The bookkeeping the renderer's kept frames (sim/frame_memo.hpp) and the servo's kept moves
// (sim/move_memo.hpp) share: values under exact byte-string keys, up to a capacity in bytes (a full
// memo keeps what it has and stores nothing more), with counts of what was found and not found.
//
// Our own code: a few lines over std::unordered_map; no Debian library bounds a map by bytes this way.
#include <cstddef>
#include <string>
#include <unordered_map>

namespace sm7::sim {

template <typename Value>
class BoundedMemo {
 public:
  explicit BoundedMemo(std::size_t capacity_bytes) : capacity_(capacity_bytes) {}

  // The value stored under key, or null.
  const Value* find(const std::string& key) {
    const auto it = values_.find(key);
    if (it == values_.end()) {
      ++misses_;
      return nullptr;
    }
    ++hits_;
    return &it->second;
  }
  // Stores value under a new key when its `bytes` (the key's and the value's) still fit.
  void insert(std::string key, Value value, std::size_t bytes) {
    if (bytes_ + bytes > capacity_ || values_.count(key)) return;
    bytes_ += bytes;
    values_.emplace(std::move(key), std::move(value));
  }
  void clear() {
    values_.clear();
    bytes_ = 0;
  }

  std::size_t size_bytes() const { return bytes_; }
  long long hits() const { return hits_; }
  long long misses() const { return misses_; }

 private:
  std::size_t capacity_;
  std::size_t bytes_ = 0;
  long long hits_ = 0, misses_ = 0;
  std::unordered_map<std::string, Value> values_;
};

}  // namespace sm7::sim
