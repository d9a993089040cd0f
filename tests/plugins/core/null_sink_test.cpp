#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "harness_util.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/image.hpp"

namespace pipekit::core::test {
using namespace pipekit::test_support;
namespace {

using ::testing::HasSubstr;
using testing::NodeHarness;

void push_ints(NodeHarness& h, int n) {
  for (int i = 0; i < n; ++i) h.push("in", std::int64_t{i}, Timestamp(i));
}

TEST(NullSink, AcceptsAnyCountByDefault) {
  NodeHarness h("null_sink");
  push_ints(h, 5);
  EXPECT_TRUE(ran_ok(h.run()));
}

TEST(NullSink, AcceptsPacketsOfAnyType) {
  NodeHarness h("null_sink", "{expect: 3}");
  h.push("in", std::int64_t{1}, Timestamp(1));
  h.push("in", std::string("two"), Timestamp(2));
  h.push("in", Image::allocate(4, 4, PixelFormat::kGray8), Timestamp(3));
  EXPECT_TRUE(ran_ok(h.run()));
}

TEST(NullSink, SucceedsWhenTheExpectedCountArrives) {
  NodeHarness h("null_sink", "{expect: 3}");
  push_ints(h, 3);
  EXPECT_TRUE(ran_ok(h.run()));
}

TEST(NullSink, FailsAtTheEndWhenTooFewPacketsArrive) {
  NodeHarness h("null_sink", "{expect: 3}");
  push_ints(h, 2);
  const Status s = h.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("expected 3 packets, got 2"));
}

TEST(NullSink, FailsAtTheEndWhenTooManyPacketsArrive) {
  NodeHarness h("null_sink", "{expect: 0}");
  push_ints(h, 1);
  const Status s = h.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("expected 0 packets, got 1"));
}

TEST(NullSink, RejectsExpectBelowMinusOne) {
  EXPECT_THAT(configure_error("null_sink", "{expect: -2}"), HasSubstr("expect"));
}

}  // namespace
}  // namespace pipekit::core::test
