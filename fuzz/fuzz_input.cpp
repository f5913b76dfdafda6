#include "fuzz/fuzz_input.hpp"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <typeinfo>

#include "app/infra/errors.hpp"

namespace sm7::fuzz {

void write_input_file(const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(kInputFile, "wb");
  if (f == nullptr) {
    std::perror(kInputFile);
    std::abort();
  }
  const bool written = std::fwrite(data, 1, size, f) == size;
  if (std::fclose(f) != 0 || !written) {
    std::perror(kInputFile);
    std::abort();
  }
}

void expect_only_user_errors(const std::function<void()>& load) {
  try {
    load();
  } catch (const app::UserError&) {
    // The documented refusal of bad input.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: not a UserError: %s: %s\n", typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz: an exception that is not a std::exception\n");
    std::abort();
  }
}

}  // namespace sm7::fuzz
