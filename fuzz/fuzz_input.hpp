#pragma once
// What every fuzz target does with one input: hands it to a loader, and lets the loader refuse it
// only with UserError (app/infra/errors.hpp). Any other exception is printed and aborts the
// process, which libFuzzer reports as a crash and keeps as a reproducer.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace sm7::fuzz {

// The file each input is written to for the loaders that read by path (they name the path in their
// messages, and a dataset spec resolves its `scene` relative to it): fuzz_input.yaml in the
// current folder, which scripts/fuzz.sh makes a scratch copy of scenes/datasets/.
inline constexpr const char* kInputFile = "fuzz_input.yaml";

// Writes the input to kInputFile (the whole of it, or aborts).
void write_input_file(const std::uint8_t* data, std::size_t size);

// Runs load(); returns normally after success or a UserError, aborts after anything else.
void expect_only_user_errors(const std::function<void()>& load);

}  // namespace sm7::fuzz
