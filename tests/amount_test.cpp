#include "precon/task/amount.hpp"

#include <gtest/gtest.h>

#include "precon/util/error.hpp"

namespace precon {
namespace {

TEST(Amount, ParsesDecimalsFractionsAndIntegers) {
  EXPECT_EQ(Amount::parse("2"), Amount(2));
  EXPECT_EQ(Amount::parse("0.5"), Amount(1, 2));
  EXPECT_EQ(Amount::parse("1/4"), Amount(1, 4));
  EXPECT_EQ(Amount::parse("2.50"), Amount(5, 2));
  EXPECT_EQ(Amount::parse("6/4"), Amount(3, 2));
}

TEST(Amount, RejectsWhatIsNotAnExactNonNegativeNumber) {
  for (const char* bad : {"", "-1", "+1", "nan", "inf", "1e3", "1/0", "1.", ".5", "1/2/3",
                          "0x10", "1 /2", "12345678901234567890123456789012345678901/3",
                          "1/1234567890123456789012345678901234567890"}) {
    EXPECT_FALSE(Amount::parse(bad).has_value()) << bad;
  }
}

TEST(Amount, SumsExactlyWhereDoublesWouldNot) {
  Amount total;
  for (int i = 0; i < 10; ++i) total += *Amount::parse("0.1");
  EXPECT_EQ(total, Amount(1));
  EXPECT_EQ(Amount(1, 3) + Amount(1, 6), Amount(1, 2));
  EXPECT_EQ(Amount(5, 2) - Amount(1), Amount(3, 2));
}

TEST(Amount, NeverGoesNegative) { EXPECT_THROW((void)(Amount(1) - Amount(2)), Error); }

TEST(Amount, OverflowIsAnErrorNotAWrongAnswer) {
  Amount huge(INT64_MAX);
  EXPECT_THROW((void)(huge + huge), Error);
}

TEST(Amount, PrintsTheShortestExactForm) {
  EXPECT_EQ(Amount(2).to_string(), "2");
  EXPECT_EQ(Amount(1, 2).to_string(), "0.5");
  EXPECT_EQ(Amount(5, 2).to_string(), "2.5");
  EXPECT_EQ(Amount(1, 8).to_string(), "0.125");
  EXPECT_EQ(Amount(1, 3).to_string(), "1/3");
  EXPECT_EQ(Amount(7, 20).to_string(), "0.35");
}

TEST(Amount, PrintedFormReadsBack) {
  for (auto a :
       {Amount(2), Amount(1, 2), Amount(1, 3), Amount(123, 40), Amount(1, 1024)}) {
    EXPECT_EQ(Amount::parse(a.to_string()), a) << a.to_string();
  }
}

TEST(Amount, OrdersExactly) {
  EXPECT_LT(Amount(1, 3), Amount(1, 2));
  EXPECT_GT(Amount(2), Amount(3, 2));
  EXPECT_EQ(Amount(2, 4), Amount(1, 2));
}

}  // namespace
}  // namespace precon
