#include "pipekit/params.hpp"

#include <cmath>
#include <limits>

namespace pipekit {

ParamVisitor::~ParamVisitor() = default;

Field ParamVisitor::field(std::string_view name, int& v, std::string_view doc) {
  // An int field is an integer parameter whose range cannot exceed 32 bits. The describing visitor
  // sees a temporary 64-bit copy; the loading visitor writes it back.
  std::int64_t wide = v;
  Field f = on_field(name, ParamType::kInt, &wide, doc);
  v = static_cast<int>(wide);
  f.min(std::numeric_limits<int>::min()).max(std::numeric_limits<int>::max());
  return f;
}

const char* param_type_name(ParamType t) {
  switch (t) {
    case ParamType::kBool: return "bool";
    case ParamType::kInt: return "int";
    case ParamType::kFloat: return "float";
    case ParamType::kString: return "string";
    case ParamType::kPath: return "path";
    case ParamType::kIntList: return "list of int";
    case ParamType::kFloatList: return "list of float";
    case ParamType::kStringList: return "list of string";
    case ParamType::kValue: return "any";
  }
  return "?";
}

namespace {

Value to_value(ParamType t, const void* ref) {
  switch (t) {
    case ParamType::kBool: return Value(*static_cast<const bool*>(ref));
    case ParamType::kInt: return Value(*static_cast<const std::int64_t*>(ref));
    case ParamType::kFloat: return Value(*static_cast<const double*>(ref));
    case ParamType::kString: return Value(*static_cast<const std::string*>(ref));
    case ParamType::kPath: return Value(static_cast<const Path*>(ref)->value.string());
    case ParamType::kIntList: {
      Value::List l;
      for (auto x : *static_cast<const std::vector<std::int64_t>*>(ref)) l.emplace_back(x);
      return Value(std::move(l));
    }
    case ParamType::kFloatList: {
      Value::List l;
      for (auto x : *static_cast<const std::vector<double>*>(ref)) l.emplace_back(x);
      return Value(std::move(l));
    }
    case ParamType::kStringList: {
      Value::List l;
      for (const auto& x : *static_cast<const std::vector<std::string>*>(ref)) l.emplace_back(x);
      return Value(std::move(l));
    }
    case ParamType::kValue: return *static_cast<const Value*>(ref);
  }
  return {};
}

class Describer final : public ParamVisitor {
 public:
  std::vector<ParamInfo> params;

 protected:
  Field on_field(std::string_view name, ParamType type, void* ref, std::string_view doc) override {
    ParamInfo& p = params.emplace_back();
    p.name = name;
    p.type = type;
    p.doc = doc;
    p.default_value = to_value(type, ref);
    return Field(&p);
  }
};

std::filesystem::path base_dir_of(const Value& v) {
  // Values from no file ("<inline>") or from the command line ("--set 'a.b=c'") are relative to the
  // working directory, as the operator who typed them means.
  const std::string& f = v.where().file;
  if (f.empty() || f.front() == '<' || f.rfind("--", 0) == 0) return std::filesystem::current_path();
  return std::filesystem::absolute(std::filesystem::path(v.where().file)).parent_path();
}

class Loader final : public ParamVisitor {
 public:
  explicit Loader(const Value& values) : values_(values) {}

 protected:
  Field on_field(std::string_view name, ParamType type, void* ref, std::string_view) override {
    const Value* v = values_.find(name);
    if (v == nullptr || v->is_null()) return Field(nullptr);
    switch (type) {
      case ParamType::kBool: *static_cast<bool*>(ref) = v->as_bool(); break;
      case ParamType::kInt: *static_cast<std::int64_t*>(ref) = v->as_int(); break;
      case ParamType::kFloat: *static_cast<double*>(ref) = v->as_double(); break;
      case ParamType::kString: *static_cast<std::string*>(ref) = v->as_string(); break;
      case ParamType::kPath: {
        std::filesystem::path p(v->as_string());
        static_cast<Path*>(ref)->value = p.is_absolute() ? p : (base_dir_of(*v) / p).lexically_normal();
        break;
      }
      case ParamType::kIntList: {
        auto& out = *static_cast<std::vector<std::int64_t>*>(ref);
        out.clear();
        for (const Value& e : v->as_list()) out.push_back(e.as_int());
        break;
      }
      case ParamType::kFloatList: {
        auto& out = *static_cast<std::vector<double>*>(ref);
        out.clear();
        for (const Value& e : v->as_list()) out.push_back(e.as_double());
        break;
      }
      case ParamType::kStringList: {
        auto& out = *static_cast<std::vector<std::string>*>(ref);
        out.clear();
        for (const Value& e : v->as_list()) out.push_back(e.as_string());
        break;
      }
      case ParamType::kValue: *static_cast<Value*>(ref) = *v; break;
    }
    return Field(nullptr);
  }

 private:
  const Value& values_;
};

}  // namespace

std::vector<ParamInfo> describe_params_of(void (*visit)(ParamVisitor&, void*), void* instance) {
  Describer d;
  visit(d, instance);
  return std::move(d.params);
}

void load_params_into(void (*visit)(ParamVisitor&, void*), void* instance, const Value& values) {
  if (!values.is_null() && !values.is_map()) throw ConfigError(values.where(), "params must be a map");
  Loader l(values);
  visit(l, instance);
}

}  // namespace pipekit
