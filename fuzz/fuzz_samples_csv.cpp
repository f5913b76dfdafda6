// libFuzzer target: app/scenario/samples_csv.hpp's parse_samples_csv on any bytes (from a stream:
// no file needed).
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "app/scenario/samples_csv.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  sm7::fuzz::expect_only_user_errors([&in] { sm7::app::parse_samples_csv(in, "fuzz.csv"); });
  return 0;
}
