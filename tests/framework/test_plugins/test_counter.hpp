#pragma once
// The testing plugin's resource type, shared with the tests that hand the plugin's nodes a counter of
// their own (NodeHarness::provide): both sides must use this one C++ type for the name test/Counter.

#include <cstdint>

#include "pipekit/node.hpp"
#include "pipekit/params.hpp"

namespace pipekit_test {

/// A shared counter handed to nodes that name it.
class Counter : public pipekit::Resource {
 public:
  struct Params {
    std::int64_t start = 0;
    void visit(pipekit::ParamVisitor& v) { v.field("start", start, "initial value"); }
  };
  static pipekit::ResourceSpec spec() { return pipekit::ResourceSpec::make<Params>("A shared counter"); }
  void configure(pipekit::Config& cfg) override { value = cfg.params<Params>().start; }
  std::int64_t value = 0;
};

}  // namespace pipekit_test

PIPEKIT_PAYLOAD_TYPE(pipekit_test::Counter, "test/Counter")
