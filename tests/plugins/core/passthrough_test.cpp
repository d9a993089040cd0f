#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "harness_util.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/image.hpp"

namespace pipekit::core::test {
using namespace pipekit::test_support;
namespace {

using testing::NodeHarness;

TEST(Passthrough, ForwardsTheSamePayloadWithoutCopying) {
  const Packet image = Packet::make<Image>(Timestamp(1000), 3, Image::allocate(320, 240, PixelFormat::kBgr8));
  NodeHarness h("passthrough");
  h.push("in", image);
  ASSERT_TRUE(ran_ok(h.run()));

  const std::vector<Packet>& out = h.outputs("out");
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].payload_address(), image.payload_address());
  EXPECT_EQ(out[0].type_name(), "pipekit/Image");
  EXPECT_EQ(out[0].timestamp(), Timestamp(1000));
  EXPECT_EQ(out[0].get<Image>().buffer.get(), image.get<Image>().buffer.get());
}

TEST(Passthrough, KeepsOrderTimestampsAndType) {
  NodeHarness h("passthrough");
  h.push("in", std::string("a"), Timestamp(10));
  h.push("in", std::string("b"), Timestamp(20));
  h.push("in", std::string("c"), Timestamp(30));
  ASSERT_TRUE(ran_ok(h.run()));

  EXPECT_EQ(h.values<std::string>("out"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(timestamps_ns(h.outputs("out")), (std::vector<std::int64_t>{10, 20, 30}));
  for (const Packet& p : h.outputs("out")) EXPECT_EQ(p.type_name(), "pipekit/String");
}

}  // namespace
}  // namespace pipekit::core::test
