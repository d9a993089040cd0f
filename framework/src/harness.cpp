#include "pipekit/testing/harness.hpp"

#include <map>

#include "executor.hpp"
#include "plugin_registry.hpp"
#include "validator.hpp"
#include "yaml_loader.hpp"

namespace pipekit::testing {

using namespace pipekit::engine;

namespace {

constexpr auto kFeedOut = Output<AnyPayload>{"out", "the pushed packets, in order"};
constexpr auto kCollectIn = Input<AnyPayload>{"in", "packets to keep"}.queue(1024, QueuePolicy::kBlock);

/// Emits the packets pushed into one input, each at its own timestamp on the virtual clock.
class FeedNode final : public Node {
 public:
  explicit FeedNode(const std::vector<Packet>* packets) : packets_(packets) {}
  Status process(Context& ctx) override {
    if (next_ >= packets_->size()) return Status::end_of_stream();
    const Packet& p = (*packets_)[next_];
    if (p.timestamp() > ctx.now()) {
      ctx.wake_at(p.timestamp());
      return Status::ok();
    }
    ++next_;
    ctx.forward(kFeedOut, p);
    if (next_ < packets_->size()) ctx.wake_at((*packets_)[next_].timestamp());
    return Status::ok();
  }

 private:
  const std::vector<Packet>* packets_;
  std::size_t next_ = 0;
};

class CollectNode final : public Node {
 public:
  explicit CollectNode(std::vector<Packet>* out) : out_(out) {}
  Status process(Context& ctx) override {
    out_->push_back(ctx.packet(kCollectIn));
    return Status::ok();
  }

 private:
  std::vector<Packet>* out_;
};

}  // namespace

struct NodeHarness::Impl {
  PluginRegistry registry;
  HarnessOptions options;
  std::string type;
  const NodeType* node_type = nullptr;
  Value params{Value::Map{}};
  std::vector<ResourceBinding> resources;
  std::vector<ResourceDecl> resource_decls;
  OnError on_error = OnError::kStop;
  std::optional<Duration> sync_tolerance;
  std::map<std::string, std::vector<Packet>, std::less<>> feeds;
  std::map<std::string, std::vector<Packet>, std::less<>> outputs;
  std::map<std::string, std::uint64_t, std::less<>> sequences;
  GraphSpec spec;
  std::unique_ptr<ResolvedGraph> resolved;
  std::unique_ptr<Executor> executor;
  bool ran = false;
};

NodeHarness::NodeHarness(std::string_view type, std::string_view node_yaml, HarnessOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& x = *impl_;
  x.options = std::move(options);
  x.type = type;
  Diagnostics diags;
  x.registry.load_default_paths(diags);
  for (const std::string& p : x.options.plugin_paths) x.registry.load_directory(p, SourceLocation{"<harness>", 0, 0}, diags);
  if (diags.has_errors()) throw Error(diags.str());
  x.node_type = x.registry.find_node(type);
  if (x.node_type == nullptr)
    throw Error("unknown node type '" + std::string(type) + "'" + suggest(type, x.registry.node_type_names(), "node types"));
  Value body;
  if (!parse_yaml(node_yaml, "<harness>", body, diags)) throw Error(diags.str());
  if (body.is_map()) {
    const bool is_entry = body.find("params") != nullptr || body.find("on_error") != nullptr ||
                          body.find("sync") != nullptr || body.find("resources") != nullptr;
    if (is_entry) {
      if (const Value* p = body.find("params")) x.params = p->is_map() ? *p : Value(Value::Map{});
      if (const Value* oe = body.find("on_error"))
        x.on_error = oe->is_string() && oe->as_string() == "skip" ? OnError::kSkip : OnError::kStop;
      if (const Value* s = body.find("sync"))
        if (const Value* t = s->find("tolerance_ms"); t != nullptr && t->is_number())
          x.sync_tolerance = seconds_to_duration(t->as_double() * 1e-3);
      if (const Value* r = body.find("resources"); r != nullptr && r->is_map())
        for (const auto& [slot, id] : r->as_map())
          if (id.is_string()) x.resources.push_back({slot, id.as_string(), id.where()});
    } else {
      x.params = body;
    }
  } else if (!body.is_null()) {
    throw Error("<harness>: the node YAML must be a map of parameters or a node entry with 'params'");
  }
  if (!x.options.resources_yaml.empty()) {
    Value res;
    if (!parse_yaml(x.options.resources_yaml, "<harness resources>", res, diags)) throw Error(diags.str());
    GraphSpec tmp;
    parse_resources(res, tmp, diags);
    if (diags.has_errors()) throw Error(diags.str());
    x.resource_decls = std::move(tmp.resources);
    for (const ResourceDecl& d : x.resource_decls) {
      if (x.registry.find_resource(d.type) == nullptr)
        throw Error(d.where.str() + ": unknown resource type '" + d.type + "'" +
                    suggest(d.type, x.registry.resource_type_names(), "resource types"));
    }
  }
  validate_params(x.node_type->spec.params, x.params, "node 'node' (" + x.type + ")", SourceLocation{"<harness>", 0, 0},
                  diags);
  if (diags.has_errors()) throw Error(diags.str());
  for (const PortInfo& o : x.node_type->spec.outputs) x.outputs[o.name];
}

NodeHarness::~NodeHarness() = default;

std::uint64_t NodeHarness::next_sequence(std::string_view input) {
  auto it = impl_->sequences.find(input);
  if (it == impl_->sequences.end()) it = impl_->sequences.emplace(std::string(input), 0).first;
  return it->second++;
}

void NodeHarness::provide_resource(std::string_view id, TypeId interface, std::string_view interface_name,
                                   std::shared_ptr<Resource> resource) {
  Impl& x = *impl_;
  if (x.ran) throw Error("NodeHarness: provide() after run()");
  if (resource == nullptr) throw Error("NodeHarness: provide('" + std::string(id) + "') with a null resource");
  const std::string type = "_harness_resource_" + std::string(id);
  ResourceType t;
  t.name = type;
  t.spec.summary = "a resource provided by the test";
  t.spec.interface = interface;
  t.spec.interface_name = std::string(interface_name);
  t.make = [r = std::move(resource)] { return r; };
  t.preconfigured = true;  // the test made it ready; its configure() would see no parameters
  x.registry.add_builtin_resource(std::move(t));
  ResourceDecl d;
  d.id = std::string(id);
  d.type = type;
  d.where = SourceLocation{"<harness>", 0, 0};
  x.resource_decls.push_back(std::move(d));
}

void NodeHarness::push(std::string_view input, Packet packet) {
  Impl& x = *impl_;
  if (x.ran) throw Error("NodeHarness: push() after run()");
  const PortInfo* port = nullptr;
  std::vector<std::string> names;
  for (const PortInfo& p : x.node_type->spec.inputs) {
    names.push_back(p.name);
    if (p.name == input) port = &p;
  }
  if (port == nullptr)
    throw Error("node type '" + x.type + "' has no input '" + std::string(input) + "'" + suggest(input, names, "inputs"));
  if (port->type != nullptr && packet.type() != port->type)
    throw Error("input '" + std::string(input) + "' expects " + port->type->name + ", pushed " +
                std::string(packet.type_name()));
  x.feeds[std::string(input)].push_back(std::move(packet));
}

Status NodeHarness::run() {
  Impl& x = *impl_;
  if (x.ran) return Status::error("NodeHarness: run() called twice");
  x.ran = true;
  GraphSpec& g = x.spec;
  g.file = "<harness>";
  g.name = "harness";
  g.executor.default_queue = 64;  // each feed step drains before the next, so queues stay short
  NodeDecl node;
  node.id = "node";
  node.type = x.type;
  node.where = SourceLocation{"<harness>", 0, 0};
  node.params = x.params;
  node.on_error = x.on_error;
  node.sync_tolerance = x.sync_tolerance;
  node.resources = x.resources;
  g.resources = x.resource_decls;
  // Every required input gets a feed, empty when nothing was pushed: a sink can be run on an empty
  // stream, and an unconnected input never hides a configure() error. An optional input nothing was
  // pushed to stays unconnected, as in a pipeline that leaves it out (connected but silent, it would
  // keep a node that pairs its inputs from ever running).
  for (const PortInfo& p : x.node_type->spec.inputs)
    if (!p.optional) x.feeds[p.name];
  for (auto& [port, packets] : x.feeds) {
    const std::string feed_type = "_harness_feed_" + port;
    const std::vector<Packet>* src = &packets;
    x.registry.add_builtin_node(NodeType{feed_type, NodeSpec::make("harness feed").output(kFeedOut),
                                         [src] { return std::make_unique<FeedNode>(src); }, nullptr});
    NodeDecl feed;
    feed.id = "feed_" + port;
    feed.type = feed_type;
    feed.where = node.where;
    g.nodes.push_back(std::move(feed));
    InputBinding b;
    b.port = port;
    b.edge.from_node = "feed_" + port;
    b.edge.from_port = "out";
    b.edge.where = node.where;
    if (std::find(x.options.latched_inputs.begin(), x.options.latched_inputs.end(), port) != x.options.latched_inputs.end())
      b.edge.latched = true;
    node.inputs.push_back(std::move(b));
  }
  for (auto& [port, packets] : x.outputs) {
    const std::string collect_type = "_harness_collect_" + port;
    std::vector<Packet>* dst = &packets;
    x.registry.add_builtin_node(NodeType{collect_type, NodeSpec::make("harness collector").input(kCollectIn),
                                         [dst] { return std::make_unique<CollectNode>(dst); }, nullptr});
    NodeDecl c;
    c.id = "collect_" + port;
    c.type = collect_type;
    c.where = node.where;
    InputBinding b;
    b.port = "in";
    b.edge.from_node = "node";
    b.edge.from_port = port;
    b.edge.where = node.where;
    c.inputs.push_back(std::move(b));
    g.nodes.push_back(std::move(c));
  }
  g.nodes.insert(g.nodes.begin(), std::move(node));
  Diagnostics diags;
  auto rg = validate_graph(g, x.registry, diags);
  if (!rg) return Status::error(diags.str());
  x.resolved = std::make_unique<ResolvedGraph>(std::move(*rg));
  RunOptions ro;
  ro.deterministic = true;
  ro.max_frames = x.options.max_frames;
  x.executor = std::make_unique<Executor>(*x.resolved, ro);
  if (!x.executor->configure(diags)) return Status::error(diags.str());
  RunResult r = x.executor->run();
  if (r.outcome == RunResult::Outcome::kFailed) return Status::error(r.message);
  return Status::ok();
}

const std::vector<Packet>& NodeHarness::outputs(std::string_view port) const {
  auto it = impl_->outputs.find(port);
  if (it == impl_->outputs.end()) throw Error("node type '" + impl_->type + "' has no output '" + std::string(port) + "'");
  return it->second;
}

}  // namespace pipekit::testing
