// libFuzzer target: app/scenario/dataset_spec.hpp's load_dataset_spec and the spec's identity on
// any bytes.
#include <cstddef>
#include <cstdint>

#include "app/scenario/dataset_spec.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  sm7::fuzz::write_input_file(data, size);
  sm7::fuzz::expect_only_user_errors([] {
    const sm7::app::DatasetSpec spec = sm7::app::load_dataset_spec(sm7::fuzz::kInputFile);
    (void)sm7::app::dataset_spec_identity_text(spec);
  });
  return 0;
}
