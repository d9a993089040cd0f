#include "yaml_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

namespace pipekit::engine {

namespace fs = std::filesystem;

namespace {

constexpr int kMaxDepth = 64;
// Aliases let a short text expand to a huge tree. A document without aliases has fewer values than
// bytes and no more scalar text than bytes, so these budgets only refuse expansion, never plain text.
constexpr std::size_t kMaxValues = 1'000'000;
constexpr std::size_t kMinValueBudget = 10'000;       // values, plus one per byte of text
constexpr std::size_t kMinScalarBudget = 1u << 20;    // bytes of scalar text, plus two per byte of text
constexpr std::size_t kMaxFileBytes = 16u << 20;
constexpr int kMaxIncludeDepth = 16;

SourceLocation at(const std::string& file, const YAML::Mark& m) {
  if (m.line < 0) return SourceLocation{file, 0, 0};
  return SourceLocation{file, m.line + 1, m.column + 1};
}

// yaml-cpp's parser recurses once per nesting level; refuse absurd nesting before it sees the text.
bool nesting_ok(std::string_view text, const std::string& file, Diagnostics& diags) {
  int depth = 0;
  int line = 1;
  char quote = 0;
  bool comment = false;
  int dashes = 0;
  bool line_start = true;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      comment = false;
      dashes = 0;
      line_start = true;
      if (quote == '\'' || quote == '"') continue;  // multi-line quoted scalars are fine
      continue;
    }
    if (comment) continue;
    if (quote != 0) {
      if (c == '\\' && quote == '"') {
        ++i;
      } else if (c == quote) {
        quote = 0;
      }
      continue;
    }
    if (c == '#' && (i == 0 || text[i - 1] == ' ' || text[i - 1] == '\t' || text[i - 1] == '\n')) {
      comment = true;
      continue;
    }
    // A quote only starts a quoted scalar at the start of a token ("don't" is plain text).
    const char prev = i == 0 ? '\n' : text[i - 1];
    if ((c == '"' || c == '\'') &&
        (prev == ' ' || prev == '\t' || prev == '\n' || prev == '[' || prev == '{' || prev == ',')) {
      quote = c;
      continue;
    }
    if (c == '[' || c == '{') ++depth;
    if ((c == ']' || c == '}') && depth > 0) --depth;
    // "- - - x" nests; "------" (a rule in a text block) and "---" (a document marker) do not.
    const bool indicator = i + 1 == text.size() || text[i + 1] == ' ' || text[i + 1] == '\t' ||
                           text[i + 1] == '\n' || text[i + 1] == '\r';
    if (line_start && indicator && (c == '-' || c == '?' || c == ':')) ++dashes;
    if (c != ' ' && c != '-' && c != '?' && c != ':') line_start = false;
    if (depth > kMaxDepth || dashes > kMaxDepth) {
      diags.error(SourceLocation{file, line, 1}, "YAML nesting deeper than " + std::to_string(kMaxDepth) + " levels");
      return false;
    }
  }
  return true;
}

bool is_plain_float(const std::string& s) {
  if (s.empty()) return false;
  bool digit = false;
  for (char c : s) {
    if (c >= '0' && c <= '9') {
      digit = true;
    } else if (c != '.' && c != 'e' && c != 'E' && c != '+' && c != '-') {
      return false;
    }
  }
  return digit;
}

Value scalar_value(const YAML::Node& n) {
  const std::string& s = n.Scalar();
  if (n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str") return Value(s);  // quoted: always a string
  if (s == "~" || s == "null" || s == "Null" || s == "NULL" || s.empty()) return Value();
  if (s == "true" || s == "True" || s == "TRUE") return Value(true);
  if (s == "false" || s == "False" || s == "FALSE") return Value(false);
  {
    std::int64_t v = 0;
    const char* b = s.data();
    const char* e = s.data() + s.size();
    const char* p = b;
    bool neg = false;
    if (p != e && (*p == '+' || *p == '-')) neg = *p++ == '-';
    int base = 10;
    if (e - p > 2 && p[0] == '0' && (p[1] == 'x' || p[1] == 'X')) {
      base = 16;
      p += 2;
    } else if (e - p > 2 && p[0] == '0' && (p[1] == 'o' || p[1] == 'O')) {
      base = 8;
      p += 2;
    }
    if (p != e) {
      auto r = std::from_chars(p, e, v, base);
      if (r.ec == std::errc() && r.ptr == e) return Value(neg ? -v : v);
    }
  }
  if (s == ".inf" || s == ".Inf" || s == ".INF" || s == "+.inf") return Value(std::numeric_limits<double>::infinity());
  if (s == "-.inf" || s == "-.Inf" || s == "-.INF") return Value(-std::numeric_limits<double>::infinity());
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return Value(std::numeric_limits<double>::quiet_NaN());
  if (is_plain_float(s)) {
    errno = 0;
    char* end = nullptr;
    const double d = std::strtod(s.c_str(), &end);
    if (end == s.c_str() + s.size() && errno == 0) return Value(d);
  }
  return Value(s);
}

struct Converter {
  const std::string& file;
  Diagnostics& diags;
  std::size_t max_values = kMaxValues;
  std::size_t max_scalar_bytes = kMinScalarBudget;
  std::size_t count = 0;
  std::size_t scalar_bytes = 0;
  bool failed = false;

  // Text copied into the tree (scalars and keys); false (reported) past the budget.
  bool charge(const YAML::Node& n, std::size_t bytes) {
    if (failed) return false;
    scalar_bytes += bytes;
    if (scalar_bytes <= max_scalar_bytes) return true;
    diags.error(at(file, n.Mark()), "YAML document too large (aliases expand it to more than " +
                                        std::to_string(max_scalar_bytes) + " bytes of text)");
    failed = true;
    return false;
  }

  Value convert(const YAML::Node& n, int depth) {
    if (failed) return {};
    if (++count > max_values || depth > kMaxDepth) {
      diags.error(at(file, n.Mark()), count > max_values ? "YAML document too large (aliases expand it to more than " +
                                                               std::to_string(max_values) + " values)"
                                                         : "YAML nesting deeper than " + std::to_string(kMaxDepth) + " levels");
      failed = true;
      return {};
    }
    Value v;
    switch (n.Type()) {
      case YAML::NodeType::Scalar:
        if (!charge(n, n.Scalar().size())) return {};
        v = scalar_value(n);
        break;
      case YAML::NodeType::Sequence: {
        Value::List l;
        for (const YAML::Node& e : n) l.push_back(convert(e, depth + 1));
        v = Value(std::move(l));
        break;
      }
      case YAML::NodeType::Map: {
        Value::Map m;
        for (auto it = n.begin(); it != n.end(); ++it) {
          if (!it->first.IsScalar()) {
            diags.error(at(file, it->first.Mark()), "map keys must be plain text");
            failed = true;
            return {};
          }
          if (!charge(it->first, it->first.Scalar().size())) return {};
          m.emplace_back(it->first.Scalar(), convert(it->second, depth + 1));
          // Keep the key's position on null values ("key:" with nothing after it).
          if (m.back().second.where().file.empty()) m.back().second.set_where(at(file, it->first.Mark()));
        }
        v = Value(std::move(m));
        break;
      }
      default: break;
    }
    if (n.Mark().line >= 0) v.set_where(at(file, n.Mark()));
    return v;
  }
};

// Reads at most kMaxFileBytes. `regular_only` refuses devices, FIFOs and sockets (an include of
// /dev/zero or of a FIFO would never finish); the pipeline named on the command line may be a pipe.
bool read_file(const std::string& path, bool regular_only, std::string& out, std::string& error) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!ec && fs::is_directory(st)) {
    error = "is a directory";
    return false;
  }
  if (!ec && regular_only && !fs::is_regular_file(st)) {
    error = "is not a regular file";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = std::strerror(errno);
    return false;
  }
  out.clear();
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    out.append(buf, static_cast<std::size_t>(in.gcount()));
    if (out.size() > kMaxFileBytes) {
      error = "file larger than " + std::to_string(kMaxFileBytes >> 20) + " MiB";
      return false;
    }
  }
  return true;
}

bool valid_id(const std::string& s) {
  if (s.empty()) return false;
  if (!(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

std::string base_dir(const std::string& file) {
  if (file.empty() || file.front() == '<' || file.rfind("--", 0) == 0) return fs::current_path().string();
  return fs::absolute(fs::path(file)).parent_path().string();
}

std::string resolve(const std::string& file, const std::string& p) {
  fs::path path(p);
  if (path.is_absolute()) return path.lexically_normal().string();
  return (fs::path(base_dir(file)) / path).lexically_normal().string();
}

void check_keys(const Value& map, std::initializer_list<const char*> allowed, const std::string& what,
                Diagnostics& diags) {
  std::vector<std::string> names(allowed.begin(), allowed.end());
  std::set<std::string> seen;
  for (const auto& [k, v] : map.as_map()) {
    if (!seen.insert(k).second) {
      diags.error(v.where(), "duplicate key '" + k + "' in " + what);
      continue;
    }
    if (std::find(names.begin(), names.end(), k) == names.end())
      diags.error(v.where(), "unknown key '" + k + "' in " + what + suggest(k, names, "keys"));
  }
}

std::optional<QueuePolicy> parse_policy(const Value& v, const std::string& what, Diagnostics& diags) {
  if (v.is_string()) {
    if (v.as_string() == "block") return QueuePolicy::kBlock;
    if (v.as_string() == "drop_oldest") return QueuePolicy::kDropOldest;
    if (v.as_string() == "latest") return QueuePolicy::kLatest;
  }
  diags.error(v.where(), what + ": policy must be one of block, drop_oldest, latest; got " + v.to_string());
  return std::nullopt;
}

bool parse_from(const Value& v, EdgeSpec& e, const std::string& what, Diagnostics& diags) {
  if (!v.is_string()) {
    diags.error(v.where(), what + ": expected 'node.port', got " + std::string(Value::kind_name(v.kind())) + " " +
                               v.to_string());
    return false;
  }
  const std::string& s = v.as_string();
  const auto dot = s.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == s.size() || s.find('.', dot + 1) != std::string::npos) {
    diags.error(v.where(), what + ": expected 'node.port', got '" + s + "'");
    return false;
  }
  e.from_node = s.substr(0, dot);
  e.from_port = s.substr(dot + 1);
  e.where = v.where();
  return true;
}

void parse_input(const std::string& node_id, const std::string& port, const Value& v, NodeDecl& node,
                 Diagnostics& diags) {
  InputBinding b;
  b.port = port;
  b.where = v.where();
  const std::string what = "input '" + port + "' of node '" + node_id + "'";
  if (v.is_map()) {
    check_keys(v, {"from", "queue", "policy", "latched"}, what, diags);
    const Value* from = v.find("from");
    if (from == nullptr) {
      diags.error(v.where(), what + ": missing 'from: node.port'");
      return;
    }
    if (!parse_from(*from, b.edge, what, diags)) return;
    if (const Value* q = v.find("queue")) {
      if (!q->is_int() || q->as_int() < 1 || q->as_int() > 1'000'000) {
        diags.error(q->where(), what + ": queue must be an integer from 1 to 1000000, got " + q->to_string());
      } else {
        b.edge.queue_size = static_cast<std::size_t>(q->as_int());
      }
    }
    if (const Value* p = v.find("policy")) b.edge.policy = parse_policy(*p, what, diags);
    if (const Value* l = v.find("latched")) {
      if (!l->is_bool())
        diags.error(l->where(), what + ": latched must be true or false, got " + l->to_string());
      else
        b.edge.latched = l->as_bool();
    }
  } else if (!parse_from(v, b.edge, what, diags)) {
    return;
  }
  node.inputs.push_back(std::move(b));
}

void parse_node(const std::string& id, const Value& v, GraphSpec& g, Diagnostics& diags) {
  NodeDecl n;
  n.id = id;
  n.where = v.where();
  if (!valid_id(id)) diags.error(v.where(), "invalid node id '" + id + "': use letters, digits, '_' and '-', not starting with a digit");
  if (!v.is_map()) {
    diags.error(v.where(), "node '" + id + "' must be a map with at least 'type'");
    return;
  }
  check_keys(v, {"type", "params", "inputs", "resources", "on_error", "sync", "doc"}, "node '" + id + "'", diags);
  const Value* type = v.find("type");
  if (type == nullptr || !type->is_string() || type->as_string().empty()) {
    diags.error(type != nullptr ? type->where() : v.where(), "node '" + id + "' has no 'type' (a node type name)");
  } else {
    n.type = type->as_string();
    n.type_where = type->where();
  }
  if (const Value* p = v.find("params")) {
    if (p->is_map()) {
      n.params = *p;
    } else if (!p->is_null()) {
      diags.error(p->where(), "params of node '" + id + "' must be a map of name: value");
    }
  }
  if (const Value* in = v.find("inputs")) {
    if (in->is_map()) {
      std::set<std::string> seen;
      for (const auto& [port, e] : in->as_map()) {
        if (!seen.insert(port).second) {
          diags.error(e.where(), "input '" + port + "' of node '" + id + "' is connected twice");
          continue;
        }
        parse_input(id, port, e, n, diags);
      }
    } else if (!in->is_null()) {
      diags.error(in->where(), "inputs of node '" + id + "' must be a map of port: node.port");
    }
  }
  if (const Value* r = v.find("resources")) {
    if (r->is_map()) {
      for (const auto& [slot, e] : r->as_map()) {
        if (!e.is_string()) {
          diags.error(e.where(), "resource slot '" + slot + "' of node '" + id + "' must name a resource id");
          continue;
        }
        n.resources.push_back({slot, e.as_string(), e.where()});
      }
    } else if (!r->is_null()) {
      diags.error(r->where(), "resources of node '" + id + "' must be a map of slot: resource id");
    }
  }
  if (const Value* oe = v.find("on_error")) {
    if (oe->is_string() && oe->as_string() == "stop") {
      n.on_error = OnError::kStop;
    } else if (oe->is_string() && oe->as_string() == "skip") {
      n.on_error = OnError::kSkip;
    } else {
      diags.error(oe->where(), "on_error of node '" + id + "' must be 'stop' or 'skip', got " + oe->to_string());
    }
  }
  if (const Value* s = v.find("sync")) {
    n.sync_where = s->where();
    const Value* tol = s->find("tolerance_ms");
    if (!s->is_map() || tol == nullptr) {
      diags.error(s->where(), "sync of node '" + id + "' must be {tolerance_ms: N}");
    } else {
      check_keys(*s, {"tolerance_ms"}, "sync of node '" + id + "'", diags);
      if (!tol->is_number() || tol->as_double() < 0 || tol->as_double() > 1e9)
        diags.error(tol->where(), "sync tolerance_ms of node '" + id + "' must be a number >= 0, got " + tol->to_string());
      else
        n.sync_tolerance = seconds_to_duration(tol->as_double() * 1e-3);
    }
  }
  g.nodes.push_back(std::move(n));
}


void merge_params(Value& into, const Value& overlay) {
  auto& m = into.mutable_map();
  for (const auto& [k, v] : overlay.as_map()) {
    auto it = std::find_if(m.begin(), m.end(), [&key = k](const auto& e) { return e.first == key; });
    if (it != m.end())
      it->second = v;
    else
      m.emplace_back(k, v);
  }
}

std::vector<std::string> node_and_resource_ids(const GraphSpec& g) {
  std::vector<std::string> ids;
  for (const NodeDecl& n : g.nodes) ids.push_back(n.id);
  for (const ResourceDecl& r : g.resources) ids.push_back(r.id);
  return ids;
}

Value* params_of(GraphSpec& g, const std::string& id) {
  if (NodeDecl* n = g.find_node(id)) return &n->params;
  for (ResourceDecl& r : g.resources)
    if (r.id == id) return &r.params;
  return nullptr;
}

struct Overlay {
  std::string id;
  Value params;
  SourceLocation where;
  std::string file;
};

std::vector<std::string> as_path_list(const Value& v, const std::string& what, Diagnostics& diags) {
  std::vector<std::string> out;
  if (v.is_string()) {
    out.push_back(v.as_string());
  } else if (v.is_list()) {
    for (const Value& e : v.as_list()) {
      if (e.is_string())
        out.push_back(e.as_string());
      else
        diags.error(e.where(), what + " entries must be paths (text), got " + e.to_string());
    }
  } else if (!v.is_null()) {
    diags.error(v.where(), what + " must be a list of paths");
  }
  return out;
}

void check_version(const Value& root, const std::string& file, bool required, Diagnostics& diags) {
  const Value* ver = root.find("pipekit");
  if (ver == nullptr) {
    if (required)
      diags.error(SourceLocation{file, 1, 1}, "missing format version: the file must start with 'pipekit: 1'");
    return;
  }
  if (!ver->is_int() || ver->as_int() != 1)
    diags.error(ver->where(), "unsupported format version " + ver->to_string() + " (this pipe-run reads 'pipekit: 1')");
}

void load_include(const std::string& path, const SourceLocation& from, int depth, std::vector<std::string>& stack,
                  GraphSpec& g, std::vector<Overlay>& overlays, Diagnostics& diags) {
  if (depth > kMaxIncludeDepth) {
    diags.error(from, "includes nested deeper than " + std::to_string(kMaxIncludeDepth));
    return;
  }
  if (std::find(stack.begin(), stack.end(), path) != stack.end()) {
    diags.error(from, "include cycle: '" + path + "' includes itself");
    return;
  }
  std::string text, err;
  if (!read_file(path, true, text, err)) {
    diags.error(from, "cannot read include '" + path + "': " + err);
    return;
  }
  Value root;
  if (!parse_yaml(text, path, root, diags)) return;
  if (root.is_null()) return;
  if (!root.is_map()) {
    diags.error(root.where(), "an include must be a map with 'params' and/or 'resources'");
    return;
  }
  check_keys(root, {"pipekit", "params", "resources", "include"}, "include file", diags);
  check_version(root, path, false, diags);
  stack.push_back(path);
  if (const Value* inc = root.find("include"))
    for (const std::string& p : as_path_list(*inc, "include", diags))
      load_include(resolve(path, p), inc->where(), depth + 1, stack, g, overlays, diags);
  stack.pop_back();
  if (const Value* r = root.find("resources")) parse_resources(*r, g, diags);
  if (const Value* p = root.find("params")) {
    if (!p->is_map()) {
      diags.error(p->where(), "params of an include must be a map of node id: {param: value}");
    } else {
      for (const auto& [id, v] : p->as_map()) {
        if (!v.is_map()) {
          diags.error(v.where(), "params for '" + id + "' must be a map of param: value");
          continue;
        }
        overlays.push_back({id, v, v.where(), path});
      }
    }
  }
}

void apply_override(const Override& o, GraphSpec& g, Diagnostics& diags) {
  const SourceLocation where{"--set '" + o.text + "'", 0, 0};
  const auto eq = o.text.find('=');
  const auto dot = o.text.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 || dot + 1 == eq) {
    diags.error(where, "expected --set node.param=value");
    return;
  }
  const std::string id = o.text.substr(0, dot);
  const std::string param = o.text.substr(dot + 1, eq - dot - 1);
  Value* params = params_of(g, id);
  if (params == nullptr) {
    diags.error(where, "no node or resource '" + id + "'" + suggest(id, node_and_resource_ids(g), "nodes"));
    return;
  }
  Value v;
  Diagnostics local;
  if (!parse_yaml(o.text.substr(eq + 1), where.file, v, local)) {
    diags.error(where, "the value is not valid YAML");
    return;
  }
  // Every part of the value is attributed to the command line.
  struct Relocate {
    static void run(Value& x, const SourceLocation& w) {
      x.set_where(w);
      if (x.is_list())
        for (Value& e : x.mutable_list()) run(e, w);
      if (x.is_map())
        for (auto& [k, e] : x.mutable_map()) run(e, w);
    }
  };
  Relocate::run(v, where);
  Value::Map m;
  m.emplace_back(param, std::move(v));
  merge_params(*params, Value(std::move(m)));
}

void load_root(const Value& root, const std::string& file, const std::vector<Override>& overrides, GraphSpec& g,
               Diagnostics& diags) {
  if (!root.is_map()) {
    diags.error(root.is_null() ? SourceLocation{file, 1, 1} : root.where(),
                "a pipeline must be a YAML map starting with 'pipekit: 1'");
    return;
  }
  check_keys(root, {"pipekit", "name", "description", "plugin_paths", "include", "resources", "nodes", "executor"},
             "pipeline", diags);
  check_version(root, file, true, diags);
  g.name = fs::path(file).stem().string();
  if (const Value* n = root.find("name")) {
    if (n->is_string())
      g.name = n->as_string();
    else
      diags.error(n->where(), "name must be text");
  }
  if (const Value* pp = root.find("plugin_paths")) {
    for (const std::string& p : as_path_list(*pp, "plugin_paths", diags)) {
      const std::string abs = resolve(file, p);
      std::error_code ec;
      if (!fs::is_directory(abs, ec))
        diags.error(pp->where(), "plugin path '" + p + "' does not exist or is not a folder (resolved to " + abs + ")");
      else
        g.plugin_paths.push_back({abs, pp->where()});
    }
  }
  if (const Value* r = root.find("resources")) parse_resources(*r, g, diags);
  if (const Value* ex = root.find("executor")) {
    if (!ex->is_map()) {
      diags.error(ex->where(), "executor must be a map {threads, inline, queue}");
    } else {
      check_keys(*ex, {"threads", "inline", "queue"}, "executor", diags);
      if (const Value* t = ex->find("threads")) {
        if (!t->is_int() || t->as_int() < 0 || t->as_int() > 256)
          diags.error(t->where(), "executor threads must be an integer from 0 (one per core) to 256, got " + t->to_string());
        else
          g.executor.threads = static_cast<int>(t->as_int());
      }
      if (const Value* i = ex->find("inline")) {
        if (!i->is_bool())
          diags.error(i->where(), "executor inline must be true or false, got " + i->to_string());
        else
          g.executor.inline_calls = i->as_bool();
      }
      if (const Value* q = ex->find("queue")) {
        if (!q->is_int() || q->as_int() < 1 || q->as_int() > 1'000'000)
          diags.error(q->where(), "executor queue must be an integer from 1 to 1000000, got " + q->to_string());
        else
          g.executor.default_queue = static_cast<std::size_t>(q->as_int());
      }
    }
  }
  const Value* nodes = root.find("nodes");
  if (nodes == nullptr || nodes->is_null()) {
    diags.error(nodes != nullptr ? nodes->where() : SourceLocation{file, 1, 1}, "pipeline has no 'nodes'");
  } else if (!nodes->is_map()) {
    diags.error(nodes->where(), "nodes must be a map of id: {type, params, inputs}");
  } else {
    std::set<std::string> seen;
    for (const auto& [id, v] : nodes->as_map()) {
      if (!seen.insert(id).second) {
        const NodeDecl* first = g.find_node(id);
        diags.error(v.where(), "duplicate node id '" + id + "'" +
                                   (first != nullptr ? " (first declared at " + first->where.str() + ")" : ""));
        continue;
      }
      parse_node(id, v, g, diags);
    }
  }
  std::vector<Overlay> overlays;
  if (const Value* inc = root.find("include")) {
    std::vector<std::string> stack{fs::absolute(file).lexically_normal().string()};
    for (const std::string& p : as_path_list(*inc, "include", diags))
      load_include(resolve(file, p), inc->where(), 1, stack, g, overlays, diags);
  }
  for (const Overlay& o : overlays) {
    Value* params = params_of(g, o.id);
    if (params == nullptr) {
      diags.error(o.where, "include sets parameters of unknown node '" + o.id + "'" +
                               suggest(o.id, node_and_resource_ids(g), "nodes"));
      continue;
    }
    merge_params(*params, o.params);
  }
  for (const Override& o : overrides) apply_override(o, g, diags);
}

}  // namespace

void parse_resources(const Value& v, GraphSpec& g, Diagnostics& diags) {
  if (!v.is_map()) {
    if (!v.is_null()) diags.error(v.where(), "resources must be a map of id: {type, params}");
    return;
  }
  for (const auto& [id, r] : v.as_map()) {
    if (!valid_id(id)) diags.error(r.where(), "invalid resource id '" + id + "'");
    bool dup = false;
    for (const ResourceDecl& other : g.resources) {
      if (other.id == id) {
        diags.error(r.where(), "duplicate resource id '" + id + "' (first declared at " + other.where.str() + ")");
        dup = true;
      }
    }
    if (dup) continue;
    if (!r.is_map()) {
      diags.error(r.where(), "resource '" + id + "' must be a map with at least 'type'");
      continue;
    }
    check_keys(r, {"type", "params", "doc"}, "resource '" + id + "'", diags);
    ResourceDecl d;
    d.id = id;
    d.where = r.where();
    const Value* type = r.find("type");
    if (type == nullptr || !type->is_string()) {
      diags.error(r.where(), "resource '" + id + "' has no 'type'");
    } else {
      d.type = type->as_string();
      d.type_where = type->where();
    }
    if (const Value* p = r.find("params")) {
      if (p->is_map())
        d.params = *p;
      else if (!p->is_null())
        diags.error(p->where(), "params of resource '" + id + "' must be a map");
    }
    g.resources.push_back(std::move(d));
  }
}

bool parse_yaml(std::string_view text, const std::string& file, Value& out, Diagnostics& diags) {
  if (text.size() > kMaxFileBytes) {
    diags.error(SourceLocation{file, 0, 0}, "file larger than " + std::to_string(kMaxFileBytes >> 20) + " MiB");
    return false;
  }
  if (!nesting_ok(text, file, diags)) return false;
  YAML::Node doc;
  try {
    doc = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    diags.error(at(file, e.mark), "YAML syntax error: " + e.msg);
    return false;
  } catch (const std::exception& e) {
    diags.error(SourceLocation{file, 0, 0}, std::string("YAML syntax error: ") + e.what());
    return false;
  }
  try {
    Converter c{file, diags};
    c.max_values = std::min(kMaxValues, kMinValueBudget + text.size());
    c.max_scalar_bytes = kMinScalarBudget + 2 * text.size();
    out = c.convert(doc, 0);
    return !c.failed;
  } catch (const std::exception& e) {
    diags.error(SourceLocation{file, 0, 0}, std::string("cannot read YAML: ") + e.what());
    return false;
  }
}

GraphSpec load_graph_text(std::string_view text, const std::string& file, const std::vector<Override>& overrides,
                          Diagnostics& diags) {
  GraphSpec g;
  g.file = file;
  Value root;
  if (!parse_yaml(text, file, root, diags)) return g;
  load_root(root, file, overrides, g, diags);
  return g;
}

GraphSpec load_graph_file(const std::string& path, const std::vector<Override>& overrides, Diagnostics& diags) {
  std::string text, err;
  if (!read_file(path, false, text, err)) {
    GraphSpec g;
    g.file = path;
    diags.error(SourceLocation{path, 0, 0}, "cannot read pipeline: " + err);
    return g;
  }
  return load_graph_text(text, path, overrides, diags);
}

}  // namespace pipekit::engine
