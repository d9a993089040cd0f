#pragma once
// YAML text -> GraphSpec. Checks everything that needs no plugin: the format version, the shape of each
// entry, ids, edge syntax, includes and plugin paths. Reports every problem, not only the first.

#include <string>
#include <string_view>
#include <vector>

#include "diagnostics.hpp"
#include "graph_spec.hpp"
#include "pipekit/export.hpp"

namespace pipekit::engine {

/// A parameter override from the command line: "node.param=value" (value is YAML: 3, [1, 2], text).
struct Override {
  std::string text;
};

/// Parses YAML into Values (with file positions). Limits depth and size so that hostile input cannot
/// exhaust the stack or memory. Returns false with diagnostics on failure.
PIPEKIT_EXPORT bool parse_yaml(std::string_view text, const std::string& file, Value& out, Diagnostics& diags);

/// Parses a `resources:` map (id: {type, params}) into g.resources.
void parse_resources(const Value& v, GraphSpec& g, Diagnostics& diags);

/// Loads a pipeline file (and its includes). `diags` gets every problem found.
PIPEKIT_EXPORT GraphSpec load_graph_file(const std::string& path, const std::vector<Override>& overrides,
                                         Diagnostics& diags);
/// The same from text already in memory; `file` names it in messages and anchors relative paths.
PIPEKIT_EXPORT GraphSpec load_graph_text(std::string_view text, const std::string& file,
                                         const std::vector<Override>& overrides, Diagnostics& diags);

}  // namespace pipekit::engine
