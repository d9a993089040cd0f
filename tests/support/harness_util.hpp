#pragma once
// Small helpers for tests that run nodes through the SDK harness (the core and rgbd plugins' tests).

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "pipekit/error.hpp"
#include "pipekit/packet.hpp"
#include "pipekit/status.hpp"
#include "pipekit/testing/harness.hpp"

namespace pipekit::test_support {

/// ASSERT_TRUE(ran_ok(h.run())) prints what the run reported when it did not succeed.
inline ::testing::AssertionResult ran_ok(const Status& s) {
  if (s.is_ok()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << (s.is_error() ? "error: " : "end of stream: ") << s.message();
}

/// Why a node cannot be set up with these parameters: the harness checks them against the node's
/// declaration when it is built (and throws), and configures the node when it runs (and returns the
/// error). The message either way, "" if none. Only for nodes without inputs, or errors found before
/// the inputs are connected.
inline std::string configure_error(std::string_view type, std::string_view node_yaml) {
  try {
    // One frame at most: a source that was wrongly accepted must not run forever.
    testing::HarnessOptions options;
    options.max_frames = 1;
    testing::NodeHarness h(type, node_yaml, options);
    const Status s = h.run();
    return s.is_error() ? s.message() : std::string();
  } catch (const Error& e) {
    return e.what();
  }
}

inline std::vector<std::int64_t> timestamps_ns(const std::vector<Packet>& packets) {
  std::vector<std::int64_t> ts;
  for (const Packet& p : packets) ts.push_back(p.timestamp().ns);
  return ts;
}

}  // namespace pipekit::test_support
