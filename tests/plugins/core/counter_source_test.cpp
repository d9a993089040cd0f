#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "harness_util.hpp"
#include "pipekit/testing/harness.hpp"

namespace pipekit::core::test {
using namespace pipekit::test_support;
namespace {

using testing::HarnessOptions;
using ::testing::HasSubstr;
using testing::NodeHarness;

TEST(CounterSource, EmitsCountValuesThenEnds) {
  NodeHarness h("counter_source", "{count: 5}");
  ASSERT_TRUE(ran_ok(h.run()));
  EXPECT_EQ(h.values<std::int64_t>("out"), (std::vector<std::int64_t>{0, 1, 2, 3, 4}));
}

TEST(CounterSource, StampsWithTheClockAndNumbersPacketsInOrder) {
  NodeHarness h("counter_source", "{count: 4}");
  ASSERT_TRUE(ran_ok(h.run()));
  const std::vector<Packet>& out = h.outputs("out");
  ASSERT_EQ(out.size(), 4U);
  for (std::size_t i = 1; i < out.size(); ++i) {
    // Unpaced, a virtual clock need not move between two emissions; it must never go back.
    EXPECT_LE(out[i - 1].timestamp(), out[i].timestamp()) << "packet " << i;
    EXPECT_LT(out[i - 1].sequence(), out[i].sequence()) << "packet " << i;
  }
}

TEST(CounterSource, CountsFromStart) {
  NodeHarness h("counter_source", "{count: 3, start: -2}");
  ASSERT_TRUE(ran_ok(h.run()));
  EXPECT_EQ(h.values<std::int64_t>("out"), (std::vector<std::int64_t>{-2, -1, 0}));
}

TEST(CounterSource, PacedTimestampsAreSpacedByThePeriodExactly) {
  NodeHarness h("counter_source", "{count: 5, rate_hz: 10}");
  ASSERT_TRUE(ran_ok(h.run()));
  const std::vector<std::int64_t> ts = timestamps_ns(h.outputs("out"));
  ASSERT_EQ(ts.size(), 5U);
  for (std::size_t i = 1; i < ts.size(); ++i) EXPECT_EQ(ts[i] - ts[i - 1], 100'000'000) << "packet " << i;
}

TEST(CounterSource, PacingDoesNotDriftWhenThePeriodIsNotWholeNanoseconds) {
  // 1/30 s is 33333333.3 ns: adding a rounded period 30 times would end 10 ns short of a second.
  NodeHarness h("counter_source", "{count: 31, rate_hz: 30}");
  ASSERT_TRUE(ran_ok(h.run()));
  const std::vector<std::int64_t> ts = timestamps_ns(h.outputs("out"));
  ASSERT_EQ(ts.size(), 31U);
  for (std::size_t i = 0; i < ts.size(); ++i)
    EXPECT_EQ(ts[i] - ts[0], std::llround(static_cast<double>(i) * 1e9 / 30.0)) << "packet " << i;
  EXPECT_EQ(ts[30] - ts[0], 1'000'000'000);
}

TEST(CounterSource, UnboundedCountRunsUntilStopped) {
  HarnessOptions options;
  options.max_frames = 7;
  NodeHarness h("counter_source", "{}", options);
  ASSERT_TRUE(ran_ok(h.run()));
  EXPECT_EQ(h.values<std::int64_t>("out"), (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5, 6}));
}

TEST(CounterSource, RejectsNegativeCountAndRate) {
  EXPECT_THAT(configure_error("counter_source", "{count: -1}"), HasSubstr("count"));
  EXPECT_THAT(configure_error("counter_source", "{rate_hz: -5}"), HasSubstr("rate_hz"));
}

}  // namespace
}  // namespace pipekit::core::test
