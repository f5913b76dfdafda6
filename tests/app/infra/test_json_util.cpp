// Seeds in JSON: written as strings of decimal digits (exact for every 64-bit value, where a double
// keeps 53 bits), read back from a string or, from files written before, a whole number; anything
// else is refused naming the key.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "app/infra/json_util.hpp"

namespace sm7::app {
namespace {

TEST(SeedJson, StringsRoundTripEverySeed) {
  for (const std::uint64_t seed :
       {std::uint64_t{0}, std::uint64_t{1}, (std::uint64_t{1} << 53) + 1,
        std::uint64_t{11063428065877102264ULL}, std::numeric_limits<std::uint64_t>::max()}) {
    const Json j = seed_json(seed);
    ASSERT_TRUE(j.is_string());
    EXPECT_EQ(j.get<std::string>(), std::to_string(seed));
    EXPECT_EQ(seed_from_json(Json::parse(j.dump()), "seed"), seed);
    // A double cannot hold 2^53 + 1: the reason for strings.
    if (seed == (std::uint64_t{1} << 53) + 1) {
      EXPECT_NE(static_cast<std::uint64_t>(static_cast<double>(seed)), seed);
    }
  }
}

TEST(SeedJson, OlderFilesNumbersAreRead) {
  EXPECT_EQ(seed_from_json(Json::parse("20100501"), "seed"), 20100501u);
  EXPECT_EQ(seed_from_json(Json::parse("18446744073709551615"), "seed"),
            std::numeric_limits<std::uint64_t>::max());
}

TEST(SeedJson, AnythingElseIsRefusedNamingTheKey) {
  for (const char* bad : {"\"\"", "\"-1\"", "\"+5\"", "\"12a\"", "\" 7\"", "\"18446744073709551616\"",
                          "-3", "1.5", "null", "[1]"}) {
    SCOPED_TRACE(bad);
    try {
      seed_from_json(Json::parse(bad), "suite.seed");
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("suite.seed: expected a seed"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace sm7::app
