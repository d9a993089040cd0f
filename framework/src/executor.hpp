#pragma once
// Runs a validated graph.
//
// Scheduling: every source runs on a thread of its own, on its own schedule (wake_at). Every other
// node runs when a packet (or a paired set) is ready on its triggering inputs, one invocation at a
// time. When a consumer is free, the producer's thread runs it directly (inline, like a function
// call: no queue hand-off, no context switch); otherwise, or with `executor: {inline: false}`, the
// node goes to a fixed thread pool. A producer that meets a full `block` queue runs the consumer
// itself if nobody else is, and waits otherwise. Cycles exist only through latched inputs, which never
// block, so waiting cannot deadlock.
//
// Deterministic mode runs everything on the calling thread with a virtual clock: sources step in
// timestamp order, and after each step every ready node runs to quiescence in FIFO order.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "diagnostics.hpp"
#include "histogram.hpp"
#include "pipekit/export.hpp"
#include "validator.hpp"

namespace pipekit::engine {

struct RunOptions {
  bool deterministic = false;
  std::uint64_t max_frames = 0;  ///< per source; 0: unbounded
  double duration_s = 0.0;       ///< 0: unbounded (virtual seconds in deterministic mode)
  bool timing = false;           ///< measure process() times (for --stats / --trace)
  bool trace = false;            ///< keep trace events (for --trace)
  int threads = -1;              ///< -1: the graph's executor setting
};

struct NodeStats {
  std::string id;
  std::string type;
  std::uint64_t packets_in = 0;
  std::uint64_t packets_out = 0;
  std::uint64_t drops = 0;
  std::uint64_t errors = 0;
  std::uint64_t invocations = 0;
  Histogram process_ns;
  /// Age of each packet the node emitted: the run's clock at emission minus the packet's timestamp,
  /// which a node inherits from the packets that triggered it, so that it counts from the source's
  /// frame (the latency since capture). Recorded with timing; virtual time in a deterministic run.
  Histogram output_age_ns;
};

struct RunResult {
  enum class Outcome { kCompleted, kStopped, kFailed };
  Outcome outcome = Outcome::kCompleted;
  std::string message;  ///< the failure, "file:line:col: error: node 'x' (type): what"
  int signal = 0;       ///< the signal that stopped the run, if any
};

class PIPEKIT_EXPORT Executor {
 public:
  Executor(const ResolvedGraph& graph, RunOptions options);
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  /// Makes resources and nodes and configures them. Every failure goes to `diags`.
  bool configure(Diagnostics& diags);
  /// Runs to the end of the stream, a stop request, a bound or a failure; calls stop() on every node.
  RunResult run();
  /// Thread-safe. Sources stop producing; what is in flight drains; the run ends.
  void request_stop(int signal = 0);

  [[nodiscard]] std::vector<NodeStats> stats() const;
  /// Chrome/Perfetto trace JSON of the last run (needs RunOptions::trace).
  [[nodiscard]] std::string trace_json() const;
  /// The node instance with this id (after configure), for the harness.
  [[nodiscard]] Node* node(std::string_view id) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace pipekit::engine
