#include <gtest/gtest.h>

#include <cstdint>
#include <pipekit/testing/harness.hpp>
#include <vector>

namespace {

pipekit::testing::HarnessOptions with_this_plugin() {
  pipekit::testing::HarnessOptions options;
  options.plugin_paths = {SCALE_PLUGIN_DIR};
  return options;
}

TEST(Scale, MultipliesEveryValueByTheFactor) {
  pipekit::testing::NodeHarness h("scale", "{factor: 3}", with_this_plugin());
  h.push("in", std::int64_t{1}, pipekit::Timestamp(10));
  h.push("in", std::int64_t{-4}, pipekit::Timestamp(20));
  ASSERT_EQ(h.run(), pipekit::Status::ok());  // on failure, prints the error's message
  EXPECT_EQ(h.values<std::int64_t>("out"), (std::vector<std::int64_t>{3, -12}));
}

TEST(Scale, DoublesByDefault) {
  pipekit::testing::NodeHarness h("scale", "{}", with_this_plugin());
  h.push("in", std::int64_t{21}, pipekit::Timestamp(0));
  ASSERT_EQ(h.run(), pipekit::Status::ok());
  EXPECT_EQ(h.values<std::int64_t>("out"), std::vector<std::int64_t>{42});
}

TEST(Scale, KeepsTheInputTimestamps) {
  pipekit::testing::NodeHarness h("scale", "{}", with_this_plugin());
  h.push("in", std::int64_t{1}, pipekit::Timestamp(1'000));
  h.push("in", std::int64_t{2}, pipekit::Timestamp(2'000));
  ASSERT_EQ(h.run(), pipekit::Status::ok());
  const std::vector<pipekit::Packet>& out = h.outputs("out");
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[0].timestamp(), pipekit::Timestamp(1'000));
  EXPECT_EQ(out[1].timestamp(), pipekit::Timestamp(2'000));
}

}  // namespace
