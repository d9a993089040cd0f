#pragma once
// Loads plugin libraries and keeps the node and resource types they register.
//
// The loader dlopens a library, looks up its one entry point, checks the descriptor (magic, ABI
// version, size) before it calls anything else in it, then lets it register types. A library that is
// not a plugin, was built for another ABI, cannot be loaded, or registers a type name that is already
// taken is refused with a message naming the file. A library stays loaded while any type, node,
// resource or graph made from it is alive (each holds a reference to it); an accepted library is in
// fact never unmapped (see load_library), because C++ libraries with thread_local state do not
// survive dlclose reliably.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "diagnostics.hpp"
#include "pipekit/export.hpp"
#include "pipekit/plugin.hpp"

namespace pipekit::engine {

struct GraphSpec;

struct PluginLibrary {
  std::string path;
  std::string name;
  std::string version;
  std::string description;
  void* handle = nullptr;
  std::vector<std::string> node_types;
  std::vector<std::string> resource_types;
  PluginLibrary() = default;
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;
  PIPEKIT_EXPORT ~PluginLibrary();
};

struct NodeType {
  std::string name;
  NodeSpec spec;
  std::function<std::unique_ptr<Node>()> make;
  std::shared_ptr<PluginLibrary> library;  ///< null for types built into the engine
};

struct ResourceType {
  std::string name;
  ResourceSpec spec;
  std::function<std::shared_ptr<Resource>()> make;
  std::shared_ptr<PluginLibrary> library;
  /// make() returns an object that is ready (a resource a test built itself): configure() is not called.
  bool preconfigured = false;
};

/// Where node and resource types are looked up.
class PIPEKIT_EXPORT TypeCatalog {
 public:
  virtual ~TypeCatalog();
  [[nodiscard]] virtual const NodeType* find_node(std::string_view name) const = 0;
  [[nodiscard]] virtual const ResourceType* find_resource(std::string_view name) const = 0;
  [[nodiscard]] virtual std::vector<std::string> node_type_names() const = 0;
  [[nodiscard]] virtual std::vector<std::string> resource_type_names() const = 0;
};

class PIPEKIT_EXPORT PluginRegistry final : public TypeCatalog {
 public:
  PluginRegistry();
  ~PluginRegistry() override;

  /// The folder beside libpipekit.so where the build/install puts plugins (lib/pipekit/plugins).
  static std::string default_plugin_dir();
  /// Folders from PIPEKIT_PLUGIN_PATH (colon-separated), in order.
  static std::vector<std::string> env_plugin_dirs();

  /// Loads the default folder, then PIPEKIT_PLUGIN_PATH.
  void load_default_paths(Diagnostics& diags);
  /// Loads every lib*.so in `dir`, in name order. `origin` is where the folder was named.
  void load_directory(const std::string& dir, const SourceLocation& origin, Diagnostics& diags);
  /// Loads one library; false (with a diagnostic naming the file) when it is refused.
  bool load_library(const std::string& path, const SourceLocation& origin, Diagnostics& diags);

  /// Adds a type built into the engine (no library).
  void add_builtin_node(NodeType t);
  void add_builtin_resource(ResourceType t);

  /// Lazy loading. With a cache file, load_directory() dlopens only libraries the cache does not
  /// know (new or changed since it was written: path, size and modification time must match); the
  /// others wait until load_for() needs one of their types. Loading a library with heavy
  /// dependencies (a library linking OpenCV's codecs pulls in ~140 others) costs a pipeline that does not use it
  /// nothing. The cache is rewritten when the registry is destroyed. "" turns this off (the default:
  /// everything in a folder is loaded).
  void use_cache(std::string cache_file);
  /// The cache pipe-run uses: $PIPEKIT_CACHE_DIR (empty or "off": none), else $XDG_CACHE_HOME/pipekit,
  /// else $HOME/.cache/pipekit.
  static std::string default_cache_file();
  /// Loads the libraries that provide the node and resource types `g` names.
  void load_for(const GraphSpec& g, Diagnostics& diags);
  /// Loads every library still waiting (for --list-plugins).
  void load_all(Diagnostics& diags);

  [[nodiscard]] const NodeType* find_node(std::string_view name) const override;
  [[nodiscard]] const ResourceType* find_resource(std::string_view name) const override;
  [[nodiscard]] std::vector<std::string> node_type_names() const override;
  [[nodiscard]] std::vector<std::string> resource_type_names() const override;
  [[nodiscard]] const std::vector<std::shared_ptr<PluginLibrary>>& libraries() const { return libraries_; }
  /// Libraries that were refused, with why (for --list-plugins).
  [[nodiscard]] const std::vector<Diagnostic>& failures() const { return failures_; }

 private:
  std::map<std::string, NodeType, std::less<>> nodes_;
  std::map<std::string, ResourceType, std::less<>> resources_;
  std::vector<std::shared_ptr<PluginLibrary>> libraries_;
  std::vector<std::string> loaded_paths_;  // canonical
  std::vector<Diagnostic> failures_;

  struct CacheEntry {
    std::uintmax_t size = 0;
    std::int64_t mtime_ns = 0;
    std::vector<std::string> nodes;
    std::vector<std::string> resources;
  };
  struct Pending {
    std::string path;
    SourceLocation origin;
    const CacheEntry* entry;
  };
  static bool stamp(const std::string& path, CacheEntry& e);  // size and mtime
  void read_cache();
  void write_cache() noexcept;
  void remember(const PluginLibrary& lib);
  bool load_pending_providing(std::string_view type, bool resource, Diagnostics& diags);
  std::string cache_file_;
  std::map<std::string, CacheEntry> cache_;  // by canonical path
  bool cache_dirty_ = false;
  std::vector<Pending> pending_;
};

}  // namespace pipekit::engine
