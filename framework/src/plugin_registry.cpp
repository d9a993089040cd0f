#include "plugin_registry.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "graph_spec.hpp"

namespace pipekit::engine {

namespace fs = std::filesystem;

TypeCatalog::~TypeCatalog() = default;

PluginLibrary::~PluginLibrary() {
  if (handle != nullptr) dlclose(handle);
}

namespace {

// Collects what one library registers, so that a refused library leaves nothing behind.
class CollectingRegistrar final : public Registrar {
 public:
  std::vector<NodeType> nodes;
  std::vector<ResourceType> resources;

 protected:
  void add_node_type(std::string_view name, NodeSpec spec, NodeFactory factory) override {
    spec.type_name = name;
    nodes.push_back({std::string(name), std::move(spec), factory, nullptr});
  }
  void add_resource_type(std::string_view name, ResourceSpec spec, ResourceFactory factory) override {
    spec.type_name = name;
    resources.push_back({std::string(name), std::move(spec), factory, nullptr});
  }
};

std::string dl_error() {
  const char* e = dlerror();
  return e != nullptr ? e : "unknown error";
}

}  // namespace

PluginRegistry::PluginRegistry() = default;

PluginRegistry::~PluginRegistry() {
  write_cache();
  // Types hold factories whose code lives in the libraries: drop them before the last library reference.
  nodes_.clear();
  resources_.clear();
}

std::string PluginRegistry::default_plugin_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&PluginRegistry::default_plugin_dir), &info) == 0 || info.dli_fname == nullptr)
    return {};
  std::error_code ec;
  const fs::path lib = fs::canonical(info.dli_fname, ec);
  if (ec) return {};
  return (lib.parent_path() / "pipekit" / "plugins").string();
}

std::vector<std::string> PluginRegistry::env_plugin_dirs() {
  std::vector<std::string> out;
  const char* env = std::getenv("PIPEKIT_PLUGIN_PATH");
  if (env == nullptr) return out;
  std::string s(env);
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t end = s.find(':', start);
    std::string part = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!part.empty()) out.push_back(part);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

void PluginRegistry::load_default_paths(Diagnostics& diags) {
  const std::string dir = default_plugin_dir();
  std::error_code ec;
  if (!dir.empty() && fs::is_directory(dir, ec)) load_directory(dir, SourceLocation{}, diags);
  for (const std::string& d : env_plugin_dirs()) {
    if (!fs::is_directory(d, ec)) {
      diags.error(SourceLocation{"PIPEKIT_PLUGIN_PATH", 0, 0}, "plugin folder '" + d + "' does not exist");
      continue;
    }
    load_directory(d, SourceLocation{"PIPEKIT_PLUGIN_PATH", 0, 0}, diags);
  }
}

void PluginRegistry::load_directory(const std::string& dir, const SourceLocation& origin, Diagnostics& diags) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 3 && name.compare(name.size() - 3, 3, ".so") == 0 && !e.is_directory(ec))
      files.push_back(e.path().string());
  }
  if (ec) {
    diags.error(origin, "cannot read plugin folder '" + dir + "': " + ec.message());
    return;
  }
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) {
    if (!cache_file_.empty()) {
      const std::string canon = fs::canonical(f, ec).string();
      if (!ec && std::find(loaded_paths_.begin(), loaded_paths_.end(), canon) != loaded_paths_.end()) continue;
      auto it = ec ? cache_.end() : cache_.find(canon);
      if (it != cache_.end()) {
        CacheEntry now;
        if (stamp(canon, now) && now.size == it->second.size && now.mtime_ns == it->second.mtime_ns) {
          const bool queued = std::any_of(pending_.begin(), pending_.end(), [&](const Pending& p) { return p.path == canon; });
          if (!queued) pending_.push_back({canon, origin, &it->second});
          continue;
        }
      }
    }
    load_library(f, origin, diags);
  }
}

// What identifies a version of a library file: its size and modification time.
bool PluginRegistry::stamp(const std::string& path, CacheEntry& e) {
  std::error_code ec;
  e.size = fs::file_size(path, ec);
  if (ec) return false;
  e.mtime_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(fs::last_write_time(path, ec).time_since_epoch()).count();
  return !ec;
}

void PluginRegistry::use_cache(std::string cache_file) {
  cache_file_ = std::move(cache_file);
  cache_.clear();
  if (!cache_file_.empty()) read_cache();
}

std::string PluginRegistry::default_cache_file() {
  std::string dir;
  if (const char* d = std::getenv("PIPEKIT_CACHE_DIR")) {
    if (*d == '\0' || std::string_view(d) == "off") return {};
    dir = d;
  } else if (const char* x = std::getenv("XDG_CACHE_HOME"); x != nullptr && *x != '\0') {
    dir = std::string(x) + "/pipekit";
  } else if (const char* h = std::getenv("HOME"); h != nullptr && *h != '\0') {
    dir = std::string(h) + "/.cache/pipekit";
  } else {
    return {};
  }
  return dir + "/plugins-abi" + std::to_string(PIPEKIT_ABI_VERSION) + ".tsv";
}

namespace {
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep))
    if (!cur.empty()) out.push_back(cur);
  return out;
}
}  // namespace

// One line per library: path, size, mtime (ns), node types, resource types; tab-separated, types
// comma-separated. Anything that does not parse is ignored: the library is then simply loaded.
void PluginRegistry::read_cache() {
  std::ifstream in(cache_file_);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::size_t start = 0;
    for (;;) {
      const std::size_t tab = line.find('\t', start);
      f.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
      if (tab == std::string::npos) break;
      start = tab + 1;
    }
    if (f.size() != 5 || f[0].empty() || f[0][0] != '/') continue;
    CacheEntry e;
    try {
      e.size = std::stoull(f[1]);
      e.mtime_ns = std::stoll(f[2]);
    } catch (const std::exception&) {
      continue;
    }
    e.nodes = split(f[3], ',');
    e.resources = split(f[4], ',');
    cache_[f[0]] = std::move(e);
  }
}

void PluginRegistry::write_cache() noexcept {
  if (cache_file_.empty() || !cache_dirty_) return;
  try {
    std::error_code ec;
    const fs::path file(cache_file_);
    fs::create_directories(file.parent_path(), ec);
    const std::string tmp = cache_file_ + ".tmp." + std::to_string(::getpid());
    {
      std::ofstream out(tmp);
      for (const auto& [path, e] : cache_) {
        if (path.find_first_of("\t\n") != std::string::npos) continue;
        std::string nodes, resources;
        for (const auto& n : e.nodes) nodes += (nodes.empty() ? "" : ",") + n;
        for (const auto& r : e.resources) resources += (resources.empty() ? "" : ",") + r;
        out << path << '\t' << e.size << '\t' << e.mtime_ns << '\t' << nodes << '\t' << resources << '\n';
      }
      if (!out) {
        fs::remove(tmp, ec);
        return;
      }
    }
    fs::rename(tmp, file, ec);  // atomic: a concurrent reader sees the old or the new file
    if (ec) fs::remove(tmp, ec);
  } catch (...) {
    // A cache that cannot be written only costs the next run its speed.
  }
}

void PluginRegistry::remember(const PluginLibrary& lib) {
  if (cache_file_.empty()) return;
  CacheEntry e;
  if (!stamp(lib.path, e)) return;
  e.nodes = lib.node_types;
  e.resources = lib.resource_types;
  auto it = cache_.find(lib.path);
  if (it != cache_.end() && it->second.size == e.size && it->second.mtime_ns == e.mtime_ns &&
      it->second.nodes == e.nodes && it->second.resources == e.resources)
    return;  // already known as it is: nothing to write
  cache_[lib.path] = std::move(e);
  cache_dirty_ = true;
}

bool PluginRegistry::load_pending_providing(std::string_view type, bool resource, Diagnostics& diags) {
  bool loaded = false;
  for (std::size_t i = 0; i < pending_.size();) {
    const auto& names = resource ? pending_[i].entry->resources : pending_[i].entry->nodes;
    if (std::find(names.begin(), names.end(), type) == names.end()) {
      ++i;
      continue;
    }
    const Pending p = pending_[i];
    pending_.erase(pending_.begin() + static_cast<std::ptrdiff_t>(i));
    loaded = load_library(p.path, p.origin, diags) || loaded;
  }
  return loaded;
}

void PluginRegistry::load_for(const GraphSpec& g, Diagnostics& diags) {
  for (const NodeDecl& n : g.nodes)
    if (!n.type.empty() && find_node(n.type) == nullptr) load_pending_providing(n.type, false, diags);
  for (const ResourceDecl& r : g.resources)
    if (!r.type.empty() && find_resource(r.type) == nullptr) load_pending_providing(r.type, true, diags);
}

void PluginRegistry::load_all(Diagnostics& diags) {
  std::vector<Pending> all;
  all.swap(pending_);
  for (const Pending& p : all) load_library(p.path, p.origin, diags);
}

bool PluginRegistry::load_library(const std::string& path, const SourceLocation& origin, Diagnostics& diags) {
  std::error_code ec;
  const std::string canon = fs::canonical(path, ec).string();
  const std::string key = ec ? path : canon;
  if (std::find(loaded_paths_.begin(), loaded_paths_.end(), key) != loaded_paths_.end()) return true;

  auto refuse = [&](const std::string& why) {
    Diagnostic d{Diagnostic::Severity::kError, origin, "cannot load plugin '" + path + "': " + why};
    failures_.push_back(d);
    diags.add(d);
    return false;
  };

  dlerror();
  void* handle = dlopen(key.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) return refuse(dl_error());
  auto lib = std::make_shared<PluginLibrary>();
  lib->path = key;
  lib->handle = handle;

  dlerror();
  void* sym = dlsym(handle, PIPEKIT_PLUGIN_SYMBOL);
  if (sym == nullptr)
    return refuse("not a pipekit plugin (it does not export '" PIPEKIT_PLUGIN_SYMBOL "')");
  using Entry = const pipekit_plugin_descriptor* (*)();
  const pipekit_plugin_descriptor* d = reinterpret_cast<Entry>(sym)();
  if (d == nullptr) return refuse("its entry point returned no descriptor");
  if (d->magic != PIPEKIT_PLUGIN_MAGIC) return refuse("not a pipekit plugin (bad descriptor magic)");
  if (d->abi_version != PIPEKIT_ABI_VERSION)
    return refuse("built against pipekit ABI version " + std::to_string(d->abi_version) + ", but this pipe-run has ABI version " +
                  std::to_string(PIPEKIT_ABI_VERSION) + "; rebuild the plugin against this SDK");
  if (d->descriptor_size != sizeof(pipekit_plugin_descriptor))
    return refuse("descriptor size " + std::to_string(d->descriptor_size) + " differs from the expected " +
                  std::to_string(sizeof(pipekit_plugin_descriptor)));
  if (d->register_types == nullptr || d->name == nullptr) return refuse("incomplete descriptor");
  lib->name = d->name;
  lib->version = d->version != nullptr ? d->version : "";
  lib->description = d->description != nullptr ? d->description : "";

  CollectingRegistrar reg;
  char err[1024] = {0};
  if (d->register_types(static_cast<Registrar*>(&reg), err, sizeof err) != 0)
    return refuse(std::string("registering its types failed: ") + err);

  // Refuse the whole library if any name is taken (by another library or twice by itself).
  std::vector<std::string> seen;
  for (const NodeType& t : reg.nodes) {
    if (const NodeType* other = find_node(t.name))
      return refuse("node type '" + t.name + "' is already registered by " +
                    (other->library ? "'" + other->library->path + "'" : std::string("the engine")));
    if (std::find(seen.begin(), seen.end(), t.name) != seen.end())
      return refuse("registers node type '" + t.name + "' twice");
    seen.push_back(t.name);
  }
  seen.clear();
  for (const ResourceType& t : reg.resources) {
    if (const ResourceType* other = find_resource(t.name))
      return refuse("resource type '" + t.name + "' is already registered by '" +
                    (other->library ? other->library->path : std::string("the engine")) + "'");
    if (std::find(seen.begin(), seen.end(), t.name) != seen.end())
      return refuse("registers resource type '" + t.name + "' twice");
    seen.push_back(t.name);
  }
  for (NodeType& t : reg.nodes) {
    t.library = lib;
    lib->node_types.push_back(t.name);
    std::string name = t.name;
    nodes_.emplace(std::move(name), std::move(t));
  }
  for (ResourceType& t : reg.resources) {
    t.library = lib;
    lib->resource_types.push_back(t.name);
    std::string name = t.name;
    resources_.emplace(std::move(name), std::move(t));
  }
  // An accepted library is never unmapped, even after the last reference to it: libraries with
  // thread_local storage or exit-time destructors (OpenCV, PCL and most C++ libraries) are not safe to
  // dlclose while threads that touched them exist. A refused library is closed as usual.
  if (void* pinned = dlopen(key.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE)) dlclose(pinned);
  loaded_paths_.push_back(key);
  remember(*lib);
  libraries_.push_back(std::move(lib));
  return true;
}

void PluginRegistry::add_builtin_node(NodeType t) {
  std::string name = t.name;
  t.spec.type_name = name;
  nodes_.insert_or_assign(std::move(name), std::move(t));
}

void PluginRegistry::add_builtin_resource(ResourceType t) {
  std::string name = t.name;
  t.spec.type_name = name;
  resources_.insert_or_assign(std::move(name), std::move(t));
}

const NodeType* PluginRegistry::find_node(std::string_view name) const {
  auto it = nodes_.find(name);
  return it == nodes_.end() ? nullptr : &it->second;
}
const ResourceType* PluginRegistry::find_resource(std::string_view name) const {
  auto it = resources_.find(name);
  return it == resources_.end() ? nullptr : &it->second;
}
// Names include those of libraries not loaded yet, so that suggestions cover everything installed.
std::vector<std::string> PluginRegistry::node_type_names() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : nodes_) out.push_back(k);
  for (const Pending& p : pending_)
    for (const auto& n : p.entry->nodes)
      if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  return out;
}
std::vector<std::string> PluginRegistry::resource_type_names() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : resources_) out.push_back(k);
  for (const Pending& p : pending_)
    for (const auto& n : p.entry->resources)
      if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  return out;
}

}  // namespace pipekit::engine
