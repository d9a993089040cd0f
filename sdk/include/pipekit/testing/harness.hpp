#pragma once
// The SDK's test harness: build one node by type name from inline YAML, push packets into its inputs,
// run it to the end of the stream, collect what it emitted. It runs the node inside a real graph, on
// the engine's deterministic executor, so the node sees exactly what it would see in a pipeline.
//
//   pipekit::testing::NodeHarness h("passthrough");
//   h.push("in", std::int64_t{7}, pipekit::Timestamp(1000));
//   ASSERT_EQ(h.run(), pipekit::Status::ok());
//   EXPECT_EQ(h.values<std::int64_t>("out"), std::vector<std::int64_t>{7});

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "pipekit/export.hpp"
#include "pipekit/node.hpp"
#include "pipekit/type.hpp"
#include "pipekit/packet.hpp"
#include "pipekit/status.hpp"
#include "pipekit/time.hpp"

namespace pipekit::testing {

struct HarnessOptions {
  /// Extra folders to load plugins from (after the build/install folder and PIPEKIT_PLUGIN_PATH).
  std::vector<std::string> plugin_paths;
  /// Stop a source after this many invocations (0: run until it ends by itself).
  std::uint64_t max_frames = 0;
  /// Latched inputs, by port name: their pushes are latched edges.
  std::vector<std::string> latched_inputs;
  /// Resources made from plugins, as a pipeline's `resources:` map, e.g.
  /// "{world: {type: sim_world, params: {scene: /abs/path/scene.yaml}}}". Each of the node's resource
  /// slots binds to the resource whose id equals the slot's name (or as the node YAML's `resources:`
  /// map says).
  std::string resources_yaml;
};

class PIPEKIT_EXPORT NodeHarness {
 public:
  /// `node_yaml` is the body of a node entry without `type`/`inputs`, e.g. "{params: {count: 3}}", or
  /// a bare parameter map "{count: 3}". Throws pipekit::Error with every validation message.
  explicit NodeHarness(std::string_view type, std::string_view node_yaml = "{}", HarnessOptions options = {});
  ~NodeHarness();
  NodeHarness(const NodeHarness&) = delete;
  NodeHarness& operator=(const NodeHarness&) = delete;

  /// Hands the node a resource the test made itself (a fake world, to watch what the node does to
  /// it), under `id`. R is the interface the node's slot declares. Its configure() is not called: the
  /// test made it ready. Call before run().
  template <class R>
  void provide(std::string_view id, std::shared_ptr<R> resource) {
    static_assert(std::is_base_of_v<Resource, R>);
    provide_resource(id, type_id<R>(), type_name<R>(), std::move(resource));
  }

  /// Queues a packet for `input`. Required inputs are always connected (to an empty stream when
  /// nothing is pushed); an optional input is connected only when something is pushed to it.
  void push(std::string_view input, Packet packet);
  template <class T>
  void push(std::string_view input, T value, Timestamp ts) {
    push(input, Packet::make<T>(ts, next_sequence(input), std::move(value)));
  }

  /// Runs the node until every input is drained (or a source ends / reaches max_frames). Returns the
  /// run's status: an error names the node and what it threw.
  Status run();

  [[nodiscard]] const std::vector<Packet>& outputs(std::string_view port) const;
  template <class T>
  [[nodiscard]] std::vector<T> values(std::string_view port) const {
    std::vector<T> v;
    for (const Packet& p : outputs(port)) v.push_back(p.get<T>());
    return v;
  }

 private:
  std::uint64_t next_sequence(std::string_view input);
  void provide_resource(std::string_view id, TypeId interface, std::string_view interface_name,
                        std::shared_ptr<Resource> resource);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pipekit::testing
