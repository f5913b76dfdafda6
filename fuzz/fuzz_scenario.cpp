// libFuzzer target: app/scenario/scenario.hpp's load_scenario on any bytes.
#include <cstddef>
#include <cstdint>

#include "app/scenario/scenario.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  sm7::fuzz::write_input_file(data, size);
  sm7::fuzz::expect_only_user_errors([] { sm7::app::load_scenario(sm7::fuzz::kInputFile); });
  return 0;
}
