// Ids nobody can guess (issue 25): 128 bits from the OS, one generator for every kind of id.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <regex>
#include <set>
#include <string>

#include "random_id.hpp"

namespace quadlab::server {
namespace {

TEST(RandomId, IsThePrefixAnd32HexDigits) {
  const std::regex form("s[0-9a-f]{32}");
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(std::regex_match(random_id('s'), form));
  EXPECT_EQ(random_id('w').front(), 'w');
  EXPECT_EQ(random_hex(5).size(), 10u);
}

// Each of the 128 bits is a fair coin: over n ids, a bit's count of ones is Binomial(n, 1/2), and
// six standard deviations (√n / 2 each) is a bound no fair bit crosses, while a stuck or
// counter-like bit (as the old 24-bit ids' upper 104 would be) is far outside it.
TEST(RandomId, EveryBitIsAFairCoinAndNoIdRepeats) {
  constexpr int n = 4000;
  std::array<int, 128> ones{};
  std::set<std::string> seen;
  for (int i = 0; i < n; ++i) {
    const std::string id = random_id('s');
    ASSERT_EQ(id.size(), 33u);
    seen.insert(id);
    for (int d = 0; d < 32; ++d) {
      const int nibble = std::stoi(id.substr(1 + d, 1), nullptr, 16);
      for (int b = 0; b < 4; ++b) ones[4 * d + b] += (nibble >> b) & 1;
    }
  }
  EXPECT_EQ(seen.size(), std::size_t{n});
  const double bound = 6 * std::sqrt(n) / 2;
  for (int bit = 0; bit < 128; ++bit) EXPECT_LE(std::abs(ones[bit] - n / 2), bound) << "bit " << bit;
}

}  // namespace
}  // namespace quadlab::server
