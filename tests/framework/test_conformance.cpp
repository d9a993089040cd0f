// Every node and resource type that ships describes itself completely and survives the lifecycle
// with its default parameters: what --describe prints is what the YAML accepts.
#include <gmock/gmock.h>

#include "inspect.hpp"
#include "pipekit/testing/harness.hpp"
#include "test_util.hpp"

namespace pipekit::engine::test {
namespace {

TEST(Conformance, EveryShippedTypeIsFullyDescribed) {
  PluginRegistry r;
  Diagnostics d;
  r.load_default_paths(d);
  ASSERT_FALSE(d.has_errors()) << d.str();
  ASSERT_FALSE(r.node_type_names().empty());
  for (const std::string& name : r.node_type_names()) {
    SCOPED_TRACE(name);
    const NodeType& t = *r.find_node(name);
    EXPECT_FALSE(t.spec.summary.empty());
    for (const PortInfo& p : t.spec.inputs) EXPECT_FALSE(p.doc.empty()) << p.name;
    for (const PortInfo& p : t.spec.outputs) EXPECT_FALSE(p.doc.empty()) << p.name;
    for (const ParamInfo& p : t.spec.params) {
      EXPECT_FALSE(p.doc.empty()) << p.name;
      if (p.required) continue;
      // An empty path means "not set" (the node picks a default); a path given in YAML must not be empty.
      if (p.type == ParamType::kPath && p.default_value.is_string() && p.default_value.as_string().empty()) continue;
      // The default must pass the type's own validation.
      Value::Map m;
      m.emplace_back(p.name, p.default_value);
      Diagnostics pd;
      validate_params(t.spec.params, Value(std::move(m)), name, {}, pd);
      for (const auto& e : pd.items())
        if (e.message.find("missing required") == std::string::npos) ADD_FAILURE() << e.str();
    }
    EXPECT_THAT(describe_node_type(t), ::testing::HasSubstr("Node type: " + name));
  }
}

TEST(Conformance, EveryShippedNodeConfiguresStartsAndStopsWithDefaults) {
  PluginRegistry r;
  Diagnostics d;
  r.load_default_paths(d);
  for (const std::string& name : r.node_type_names()) {
    SCOPED_TRACE(name);
    const NodeType& t = *r.find_node(name);
    const bool needs_params = std::any_of(t.spec.params.begin(), t.spec.params.end(), [](auto& p) { return p.required; });
    if (needs_params || !t.spec.resources.empty() || !t.spec.device.empty()) continue;
    if (t.spec.inputs.empty()) {
      // A source: two frames through the whole lifecycle.
      pipekit::testing::HarnessOptions o;
      o.max_frames = 2;
      pipekit::testing::NodeHarness h(name, "{}", o);
      const Status s = h.run();
      EXPECT_TRUE(s.is_ok()) << s.message();
      std::size_t emitted = 0;
      for (const PortInfo& p : t.spec.outputs) emitted += h.outputs(p.name).size();
      EXPECT_GE(emitted, 1u);
    } else {
      // Anything else: one packet through the whole lifecycle.
      auto l = load("pipekit: 1\nnodes:\n  src: {type: counter_source, params: {count: 1}}\n"
                    "  n: {type: " + name + ", inputs: {" + t.spec.inputs[0].name + ": src.out}}\n");
      if (!l->graph) continue;  // its first input does not take integers
      Executor ex(*l->graph, {});
      Diagnostics cd;
      ASSERT_TRUE(ex.configure(cd)) << cd.str();
      EXPECT_NE(ex.run().outcome, RunResult::Outcome::kFailed);
    }
  }
}

}  // namespace
}  // namespace pipekit::engine::test
