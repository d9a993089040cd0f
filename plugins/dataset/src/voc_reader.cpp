#include "pipekit_dataset/voc_reader.hpp"

#include <tinyxml2.h>

#include <cerrno>
#include <charconv>
#include <fstream>
#include <set>
#include <sstream>
#include <string_view>

namespace pipekit::dataset {
namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(b, e - b + 1));
}

std::ifstream open_text(const std::filesystem::path& file, const char* what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw VocReadError(file.string() + ": no such " + what);
  std::ifstream in(file);
  if (!in) throw VocReadError(file.string() + ": cannot open the " + what);
  return in;
}

const tinyxml2::XMLElement* child(const tinyxml2::XMLElement* parent, const char* name, const std::string& where) {
  const tinyxml2::XMLElement* e = parent->FirstChildElement(name);
  if (e == nullptr) throw VocReadError(where + " has no <" + name + ">");
  return e;
}

std::string child_text(const tinyxml2::XMLElement* parent, const char* name, const std::string& where) {
  const char* t = child(parent, name, where)->GetText();
  return t == nullptr ? std::string() : trim(t);
}

/// VOC writes integers, some tools write "123.0": accept a finite number.
double number(const std::string& text, const std::string& where) {
  double v = 0.0;
  const char* b = text.data();
  const char* e = b + text.size();
  const auto [p, ec] = std::from_chars(b, e, v);
  if (text.empty() || ec != std::errc() || p != e) throw VocReadError(where + " is '" + text + "', not a number");
  return v;
}

bool flag(const tinyxml2::XMLElement* obj, const char* name, const std::string& where) {
  const tinyxml2::XMLElement* e = obj->FirstChildElement(name);
  if (e == nullptr || e->GetText() == nullptr) return false;  // optional in VOC
  const std::string t = trim(e->GetText());
  if (t == "0") return false;
  if (t == "1") return true;
  throw VocReadError(where + " <" + name + "> is '" + t + "', not 0 or 1");
}

}  // namespace

std::vector<std::string> read_split_list(const std::filesystem::path& file) {
  std::ifstream in = open_text(file, "split list");
  std::vector<std::string> names;
  std::set<std::string> seen;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    std::istringstream words(line);
    std::string name;
    if (!(words >> name)) continue;
    if (!seen.insert(name).second)
      throw VocReadError(file.string() + ":" + std::to_string(n) + ": '" + name + "' is listed twice");
    names.push_back(name);
  }
  if (names.empty()) throw VocReadError(file.string() + ": the split list is empty");
  return names;
}

std::vector<std::string> read_class_names(const std::filesystem::path& file) {
  std::ifstream in = open_text(file, "labels file");
  std::vector<std::string> names;
  std::set<std::string> seen;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::string name = trim(line);
    if (name.empty()) continue;
    if (!seen.insert(name).second)
      throw VocReadError(file.string() + ":" + std::to_string(n) + ": class '" + name + "' is listed twice");
    names.push_back(name);
  }
  if (names.empty()) throw VocReadError(file.string() + ": the labels file lists no class");
  return names;
}

VocImageAnnotation read_annotation(const std::filesystem::path& file, const std::map<std::string, int>& class_ids) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw VocReadError(file.string() + ": no such annotation file");
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(file.string().c_str()) != tinyxml2::XML_SUCCESS)
    throw VocReadError(file.string() + ": not valid XML: " + (doc.ErrorStr() != nullptr ? doc.ErrorStr() : "?"));
  const tinyxml2::XMLElement* root = doc.FirstChildElement("annotation");
  if (root == nullptr) throw VocReadError(file.string() + ": the root element is not <annotation>");
  const std::string f = file.string();
  VocImageAnnotation a;
  if (const auto* fn = root->FirstChildElement("filename"); fn != nullptr && fn->GetText() != nullptr)
    a.filename = trim(fn->GetText());
  const tinyxml2::XMLElement* size = child(root, "size", f);
  a.width = static_cast<int>(number(child_text(size, "width", f + ": <size>"), f + ": <size><width>"));
  a.height = static_cast<int>(number(child_text(size, "height", f + ": <size>"), f + ": <size><height>"));
  if (a.width <= 0 || a.height <= 0)
    throw VocReadError(f + ": <size> is " + std::to_string(a.width) + "x" + std::to_string(a.height));
  int k = 0;
  for (const tinyxml2::XMLElement* obj = root->FirstChildElement("object"); obj != nullptr;
       obj = obj->NextSiblingElement("object"), ++k) {
    const std::string where = f + ": object " + std::to_string(k);
    Detection d;
    d.label = child_text(obj, "name", where);
    const auto it = class_ids.find(d.label);
    if (it == class_ids.end()) throw VocReadError(where + " has class '" + d.label + "', which the class list does not have");
    d.class_id = it->second;
    d.score = 1.0F;
    d.difficult = flag(obj, "difficult", where);
    d.truncated = flag(obj, "truncated", where);
    const tinyxml2::XMLElement* bb = child(obj, "bndbox", where);
    const std::string bw = where + " (" + d.label + ") <bndbox>";
    const double xmin = number(child_text(bb, "xmin", bw), bw + "<xmin>");
    const double ymin = number(child_text(bb, "ymin", bw), bw + "<ymin>");
    const double xmax = number(child_text(bb, "xmax", bw), bw + "<xmax>");
    const double ymax = number(child_text(bb, "ymax", bw), bw + "<ymax>");
    if (xmin < 1 || ymin < 1 || xmax > a.width || ymax > a.height || xmax < xmin || ymax < ymin) {
      std::ostringstream m;
      m << bw << " [xmin " << xmin << ", ymin " << ymin << ", xmax " << xmax << ", ymax " << ymax
        << "] is empty or outside the " << a.width << "x" << a.height << " image (VOC pixels are 1 ... size)";
      throw VocReadError(m.str());
    }
    d.box = BoxPx{static_cast<float>(xmin - 1), static_cast<float>(ymin - 1), static_cast<float>(xmax),
                  static_cast<float>(ymax)};
    a.objects.push_back(std::move(d));
  }
  return a;
}

}  // namespace pipekit::dataset
