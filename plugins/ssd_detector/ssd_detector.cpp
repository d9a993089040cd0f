#include "ssd_detector.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include "pipekit/error.hpp"

namespace pipekit::ssd {
namespace {

namespace fs = std::filesystem;

// --- model_config: a YAML file of parameters, turned into Values that remember their place --------

Value to_value(const YAML::Node& n, const std::string& file) {
  Value v;
  switch (n.Type()) {
    case YAML::NodeType::Scalar: {
      const std::string& s = n.Scalar();
      bool b = false;
      std::int64_t i = 0;
      double d = 0;
      if (n.Tag() == "!") {
        v = Value(s);  // quoted: a string
      } else if (YAML::convert<bool>::decode(n, b)) {
        v = Value(b);
      } else if (YAML::convert<std::int64_t>::decode(n, i)) {
        v = Value(i);
      } else if (YAML::convert<double>::decode(n, d)) {
        v = Value(d);
      } else {
        v = Value(s);
      }
      break;
    }
    case YAML::NodeType::Sequence: {
      Value::List l;
      for (const auto& e : n) l.push_back(to_value(e, file));
      v = Value(std::move(l));
      break;
    }
    case YAML::NodeType::Map: {
      Value::Map m;
      for (const auto& kv : n) m.emplace_back(kv.first.as<std::string>(), to_value(kv.second, file));
      v = Value(std::move(m));
      break;
    }
    default: break;
  }
  v.set_where({file, n.Mark().line + 1, n.Mark().column + 1});
  return v;
}

// The merged parameter map: model_config's entries, then the pipeline's (which win).
Value merged_params(const Config& cfg) {
  const Value& given = cfg.param_values();
  const Value* mc = given.find("model_config");
  if (mc == nullptr || mc->is_null()) return given;
  Value::Map out;
  // Resolve the file like any path parameter.
  const auto path_params = load_params<SsdDetector::Params>(Value(Value::Map{{"model_config", *mc}}));
  const fs::path file = path_params.model_config.value;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) cfg.fail("model_config", "'" + file.string() + "' does not exist or is not a file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw ConfigError({file.string(), e.mark.line + 1, e.mark.column + 1},
                      "model_config '" + file.string() + "': " + e.msg);
  }
  if (!root.IsMap() && !root.IsNull())
    throw ConfigError({file.string(), 1, 1}, "model_config '" + file.string() + "' must be a map of ssd_detector parameters");
  const std::vector<ParamInfo> known = describe_params<SsdDetector::Params>();
  if (root.IsMap()) {
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      const bool is_known = std::any_of(known.begin(), known.end(), [&](const ParamInfo& p) { return p.name == key; });
      if (!is_known || key == "model_config")
        throw ConfigError({file.string(), kv.first.Mark().line + 1, kv.first.Mark().column + 1},
                          "model_config '" + file.string() + "': '" + key + "' is not an ssd_detector parameter");
      out.emplace_back(key, to_value(kv.second, file.string()));
    }
  }
  for (const auto& [key, value] : given.as_map()) {
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& kv) { return kv.first == key; });
    if (it != out.end()) it->second = value;
    else out.emplace_back(key, value);
  }
  Value merged(std::move(out));
  merged.set_where(given.where());
  return merged;
}

// Throws a ConfigError at the parameter's value (in the pipeline or in model_config).
[[noreturn]] void fail_at(const Config& cfg, const Value& params, std::string_view name, const std::string& msg) {
  const Value* v = params.find(name);
  SourceLocation where = v != nullptr && v->where().known() ? v->where() : cfg.location();
  throw ConfigError(std::move(where), "parameter '" + std::string(name) + "': " + msg);
}

// --- priors ----------------------------------------------------------------------------------------

std::vector<double> number_list(const Value& v, const std::string& what) {
  std::vector<double> out;
  if (v.is_number()) {
    out.push_back(v.as_double());
    return out;
  }
  if (!v.is_list()) throw ConfigError(v.where(), "parameter 'priors': " + what + " must be a number or a list of numbers");
  for (const Value& e : v.as_list()) {
    if (!e.is_number()) throw ConfigError(e.where(), "parameter 'priors': " + what + " must hold numbers");
    out.push_back(e.as_double());
  }
  return out;
}

std::vector<std::vector<double>> per_head(const Value& v, const std::string& what) {
  if (!v.is_list()) throw ConfigError(v.where(), "parameter 'priors': " + what + " must be a list, one entry per head");
  std::vector<std::vector<double>> out;
  std::size_t k = 0;
  for (const Value& e : v.as_list()) out.push_back(number_list(e, what + " [" + std::to_string(k++) + "]"));
  return out;
}

PriorConfig parse_priors(const Value& v) {
  if (!v.is_map()) throw ConfigError(v.where(), "parameter 'priors': must be a map (steps, feature_maps, min_sizes, ...)");
  PriorConfig c;
  for (const auto& [key, e] : v.as_map()) {
    if (key == "steps") {
      c.steps = number_list(e, "steps");
    } else if (key == "feature_maps") {
      if (!e.is_list()) throw ConfigError(e.where(), "parameter 'priors': feature_maps must be a list of [w, h]");
      for (const Value& fm : e.as_list()) {
        if (!fm.is_list() || fm.as_list().size() != 2 || !fm.as_list()[0].is_int() || !fm.as_list()[1].is_int())
          throw ConfigError(fm.where(), "parameter 'priors': each feature map is [w, h] in cells (two integers)");
        c.feature_maps.push_back({static_cast<int>(fm.as_list()[0].as_int()), static_cast<int>(fm.as_list()[1].as_int())});
      }
    } else if (key == "min_sizes") {
      c.min_sizes = per_head(e, "min_sizes");
    } else if (key == "max_sizes") {
      if (!e.is_null()) c.max_sizes = per_head(e, "max_sizes");
    } else if (key == "aspect_ratios") {
      c.aspect_ratios = per_head(e, "aspect_ratios");
    } else if (key == "clip") {
      if (!e.is_bool()) throw ConfigError(e.where(), "parameter 'priors': clip must be true or false");
      c.clip = e.as_bool();
    } else if (key == "flip") {
      if (!e.is_bool()) throw ConfigError(e.where(), "parameter 'priors': flip must be true or false");
      c.flip = e.as_bool();
    } else {
      throw ConfigError(e.where(), "parameter 'priors': unknown key '" + key +
                                       "' (known: steps, feature_maps, min_sizes, max_sizes, aspect_ratios, clip, flip)");
    }
  }
  if (const std::string why = check_priors(c); !why.empty())
    throw ConfigError(v.where(), "parameter '" + why.substr(0, why.find(':')) + "'" + why.substr(why.find(':')));
  return c;
}

// --- OpenCV DNN enums ------------------------------------------------------------------------------

int backend_of(const std::string& name) {
  using namespace cv::dnn;
  if (name == "default") return DNN_BACKEND_DEFAULT;
  if (name == "opencv") return DNN_BACKEND_OPENCV;
  if (name == "openvino") return DNN_BACKEND_INFERENCE_ENGINE;
  if (name == "halide") return DNN_BACKEND_HALIDE;
  if (name == "vulkan") return DNN_BACKEND_VKCOM;
  if (name == "cuda") return DNN_BACKEND_CUDA;
  if (name == "webnn") return DNN_BACKEND_WEBNN;
  if (name == "timvx") return DNN_BACKEND_TIMVX;
  return -1;
}

int target_of(const std::string& name) {
  using namespace cv::dnn;
  if (name == "cpu") return DNN_TARGET_CPU;
  if (name == "opencl") return DNN_TARGET_OPENCL;
  if (name == "opencl_fp16") return DNN_TARGET_OPENCL_FP16;
  if (name == "myriad") return DNN_TARGET_MYRIAD;
  if (name == "vulkan") return DNN_TARGET_VULKAN;
  if (name == "fpga") return DNN_TARGET_FPGA;
  if (name == "cuda") return DNN_TARGET_CUDA;
  if (name == "cuda_fp16") return DNN_TARGET_CUDA_FP16;
  if (name == "hddl") return DNN_TARGET_HDDL;
  if (name == "npu") return DNN_TARGET_NPU;
  return -1;
}

std::string first_line(const std::string& s) {
  std::string t = s;
  // OpenCV's messages: "OpenCV(4.6.0) /path/file.cpp:123: error: (-2:Unspecified error) what in function 'f'".
  const std::size_t e = t.find("error: ");
  if (e != std::string::npos) t = t.substr(e + 7);
  const std::size_t nl = t.find('\n');
  if (nl != std::string::npos) t = t.substr(0, nl);
  const std::size_t in_function = t.rfind(" in function '");
  if (in_function != std::string::npos) t = t.substr(0, in_function);
  return t;
}

std::string shape_text(const cv::Mat& m) {
  std::string s = "[";
  for (int i = 0; i < m.dims; ++i) s += (i ? ", " : "") + std::to_string(m.size[i]);
  return s + "]";
}

bool is_detection_output(const cv::Mat& m) {
  return m.dims == 4 && m.size[0] == 1 && m.size[1] == 1 && m.size[3] == 7;
}
bool is_head(const cv::Mat& m) { return m.dims == 3 && m.size[0] == 1 && m.size[1] >= 1 && m.size[2] >= 1; }

std::string article_name(const std::string& format) {
  if (format == "onnx") return "an ONNX";
  if (format == "caffe") return "a Caffe";
  return "a TensorFlow";
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

void SsdDetector::configure(Config& cfg) {
  const Value merged = merged_params(cfg);
  params_ = load_params<Params>(merged);
  const Params& p = params_;
  const auto fail = [&](std::string_view name, const std::string& msg) { fail_at(cfg, merged, name, msg); };

  // Choices (the pipeline's values were checked by the validator, model_config's were not).
  if (backend_of(p.backend) < 0)
    fail("backend", "unknown backend '" + p.backend + "' (known: default, opencv, openvino, halide, vulkan, cuda, webnn, timvx)");
  if (target_of(p.target) < 0)
    fail("target", "unknown target '" + p.target +
                       "' (known: cpu, opencl, opencl_fp16, myriad, vulkan, fpga, cuda, cuda_fp16, hddl, npu)");
  if (p.output_layout != "auto" && p.output_layout != "detection_output" && p.output_layout != "raw_heads")
    fail("output_layout", "unknown layout '" + p.output_layout + "' (known: auto, detection_output, raw_heads)");

  // Numbers.
  if (p.input_size.empty()) fail("input_size", "required: the network input [W, H] in px (here or in model_config)");
  if (p.input_size.size() != 2 || p.input_size[0] < 1 || p.input_size[1] < 1 || p.input_size[0] > 8192 ||
      p.input_size[1] > 8192)
    fail("input_size", "must be [W, H] with 1 <= W, H <= 8192");
  width_ = static_cast<int>(p.input_size[0]);
  height_ = static_cast<int>(p.input_size[1]);
  if (p.mean.size() == 1) {
    mean_[0] = mean_[1] = mean_[2] = static_cast<float>(p.mean[0]);
  } else if (p.mean.size() == 3) {
    for (int c = 0; c < 3; ++c) mean_[c] = static_cast<float>(p.mean[static_cast<std::size_t>(c)]);
  } else {
    fail("mean", "must be one value or three (one per channel), not " + std::to_string(p.mean.size()));
  }
  if (!(p.scale > 0) || !std::isfinite(p.scale)) fail("scale", "must be a finite number > 0");
  if (!p.roi.empty() && (p.roi.size() != 4 || p.roi[0] < 0 || p.roi[1] < 0 || p.roi[2] < 1 || p.roi[3] < 1))
    fail("roi", "must be [x, y, w, h] with x, y >= 0 and w, h >= 1 (colour-image px), or empty for the whole image");
  if (p.variances.size() != 2 || !(p.variances[0] > 0) || !(p.variances[1] > 0))
    fail("variances", "must be [v0, v1], both > 0");
  if (!(p.score_threshold >= 0 && p.score_threshold <= 1)) fail("score_threshold", "must be in 0 ... 1");
  if (!(p.nms_threshold >= 0 && p.nms_threshold <= 1)) fail("nms_threshold", "must be in 0 ... 1");
  if (!(p.cross_class_nms_threshold >= 0 && p.cross_class_nms_threshold <= 1))
    fail("cross_class_nms_threshold", "must be in 0 ... 1 (1: off)");
  if (p.top_k < 0) fail("top_k", "must be >= 0 (0: all)");
  if (p.candidates_per_class < 0) fail("candidates_per_class", "must be >= 0 (0: all)");

  // Files.
  const auto check_file = [&](std::string_view name, const fs::path& f) {
    std::error_code ec;
    if (!fs::exists(f, ec)) fail(name, "file '" + f.string() + "' does not exist");
    if (!fs::is_regular_file(f, ec)) fail(name, "'" + f.string() + "' is not a file");
    std::ifstream in(f, std::ios::binary);
    if (!in) fail(name, "cannot read '" + f.string() + "'");
  };
  if (p.model.value.empty()) fail("model", "required: the model file (.onnx, .caffemodel or .pb), here or in model_config");
  check_file("model", p.model.value);
  std::string format = p.format;
  const std::string ext = p.model.value.extension().string();
  if (format == "auto") {
    if (ext == ".onnx") format = "onnx";
    else if (ext == ".caffemodel") format = "caffe";
    else if (ext == ".pb") format = "tensorflow";
    else
      fail("model", "cannot tell the format of '" + p.model.string() +
                        "' from its extension (.onnx, .caffemodel, .pb); set format: onnx | caffe | tensorflow");
  } else if (format != "onnx" && format != "caffe" && format != "tensorflow") {
    fail("format", "unknown format '" + format + "' (known: auto, onnx, caffe, tensorflow)");
  }
  if (format == "caffe" && p.config.value.empty())
    fail("config", "a Caffe model needs its network description: config: <file>.prototxt");
  if (format == "onnx" && !p.config.value.empty()) fail("config", "an ONNX model has no separate config file");
  if (!p.config.value.empty()) check_file("config", p.config.value);

  labels_.clear();
  if (!p.labels.value.empty()) {
    check_file("labels", p.labels.value);
    std::ifstream in(p.labels.value);
    std::string line;
    std::vector<std::string> lines;
    while (std::getline(in, line)) lines.push_back(trim(line));
    while (!lines.empty() && lines.back().empty()) lines.pop_back();
    for (std::size_t i = 0; i < lines.size(); ++i)
      if (lines[i].empty())
        fail("labels", "'" + p.labels.string() + "' line " + std::to_string(i + 1) +
                           " is empty (line i names class id i; there can be no gaps)");
    if (lines.empty()) fail("labels", "'" + p.labels.string() + "' names no class");
    labels_ = std::move(lines);
  }

  // The network.
  try {
    if (format == "onnx") net_ = cv::dnn::readNetFromONNX(p.model.string());
    else if (format == "caffe") net_ = cv::dnn::readNetFromCaffe(p.config.string(), p.model.string());
    else net_ = cv::dnn::readNetFromTensorflow(p.model.string(), p.config.string());
  } catch (const cv::Exception& e) {
    const std::string why = first_line(e.what());
    // OpenCV names the file it could not parse: blame the config file when it is that one.
    if (!p.config.value.empty() && why.find(p.config.string()) != std::string::npos)
      fail("config", "cannot load '" + p.config.string() + "' as the network description of " + article_name(format) +
                         " model: " + why);
    fail("model", "cannot load '" + p.model.string() + "' as " + article_name(format) + " model: " + why);
  }
  if (net_.empty()) fail("model", "cannot load '" + p.model.string() + "' as " + article_name(format) + " model: it holds no network");

  const int backend = backend_of(p.backend);
  const int target = target_of(p.target);
  {
    const int b = backend == cv::dnn::DNN_BACKEND_DEFAULT ? cv::dnn::DNN_BACKEND_OPENCV : backend;
    bool available = false;
    std::string pairs;
    for (const auto& [ab, at] : cv::dnn::getAvailableBackends()) {
      if (ab == b && at == target) available = true;
    }
    if (!available) {
      for (const char* bn : {"opencv", "openvino", "halide", "vulkan", "cuda", "webnn", "timvx"})
        for (const char* tn : {"cpu", "opencl", "opencl_fp16", "myriad", "vulkan", "fpga", "cuda", "cuda_fp16", "hddl", "npu"})
          for (const auto& [ab, at] : cv::dnn::getAvailableBackends())
            if (ab == backend_of(bn) && at == target_of(tn)) pairs += std::string(pairs.empty() ? "" : ", ") + bn + "/" + tn;
      fail(p.backend != "default" ? "backend" : "target",
           "backend '" + p.backend + "' with target '" + p.target + "' is not available in this OpenCV build (available: " +
               pairs + ")");
    }
  }
  net_.setPreferableBackend(backend);
  net_.setPreferableTarget(target);
  out_names_ = net_.getUnconnectedOutLayersNames();

  // One forward on a blank input: checks the outputs, and makes the first frame as fast as the rest.
  const int blob_shape[] = {1, 3, height_, width_};
  blob_.create(4, blob_shape, CV_32F);
  blob_.setTo(0);
  try {
    net_.setInput(blob_);
    net_.forward(outs_, out_names_);
  } catch (const cv::Exception& e) {
    fail("model", "'" + p.model.string() + "' does not run on a [1, 3, " + std::to_string(height_) + ", " +
                      std::to_string(width_) + "] input (input_size [" + std::to_string(width_) + ", " +
                      std::to_string(height_) + "]): " + first_line(e.what()));
  }
  std::string shapes;
  for (std::size_t i = 0; i < outs_.size(); ++i)
    shapes += (i ? ", " : "") + out_names_[i] + " " + shape_text(outs_[i]);

  const bool fits_do = outs_.size() == 1 && is_detection_output(outs_[0]);
  bool fits_raw = false;
  if (outs_.size() == 2 && is_head(outs_[0]) && is_head(outs_[1]) && outs_[0].size[1] == outs_[1].size[1]) {
    // loc and conf by name, else by the last axis (4 for loc).
    int li = -1;
    for (int i = 0; i < 2; ++i)
      if (out_names_[static_cast<std::size_t>(i)] == "loc") li = i;
    if (li < 0) {
      const bool a = outs_[0].size[2] == 4;
      const bool b = outs_[1].size[2] == 4;
      if (a != b) li = a ? 0 : 1;
    }
    if (li >= 0 && outs_[static_cast<std::size_t>(li)].size[2] == 4 && outs_[static_cast<std::size_t>(1 - li)].size[2] >= 2) {
      fits_raw = true;
      loc_index_ = li;
      conf_index_ = 1 - li;
    }
  }
  const std::string do_text = "a DetectionOutput tensor [1, 1, N, 7]";
  const std::string raw_text = "raw heads loc [1, P, 4] and conf [1, P, C+1]";
  const std::string layouts = do_text + ", or " + raw_text + " (outputs named loc and conf)";
  if (p.output_layout == "detection_output") {
    if (!fits_do) fail("output_layout", "'" + p.model.string() + "' has outputs " + shapes + ", not " + do_text);
    layout_ = Layout::kDetectionOutput;
  } else if (p.output_layout == "raw_heads") {
    if (!fits_raw) fail("output_layout", "'" + p.model.string() + "' has outputs " + shapes + ", not " + raw_text);
    layout_ = Layout::kRawHeads;
  } else {
    if (fits_do) layout_ = Layout::kDetectionOutput;
    else if (fits_raw) layout_ = Layout::kRawHeads;
    else fail("model", "'" + p.model.string() + "' has outputs " + shapes + ", which fit neither layout: " + layouts);
  }

  priors_.clear();
  num_classes_with_bg_ = 0;
  if (layout_ == Layout::kRawHeads) {
    const Value* pv = merged.find("priors");
    if (pv == nullptr || pv->is_null())
      fail("priors", "a raw-heads model needs its prior boxes (steps, feature_maps, min_sizes, ...)");
    const PriorConfig pc = parse_priors(*pv);
    priors_ = make_priors(pc, width_, height_);
    const int P = outs_[static_cast<std::size_t>(loc_index_)].size[1];
    if (static_cast<std::size_t>(P) != priors_.size())
      fail("priors", "give " + std::to_string(priors_.size()) + " priors for a " + std::to_string(width_) + " x " +
                         std::to_string(height_) + " input, but the model's loc has " + std::to_string(P) +
                         " (check feature_maps, min_sizes, max_sizes and aspect_ratios against the model)");
    num_classes_with_bg_ = outs_[static_cast<std::size_t>(conf_index_)].size[2];
  } else {
    // The class count of a DetectionOutput model: its conf input is [1, P * (C + 1)], its loc [1, P * 4].
    try {
      const int id = net_.getLayerId(out_names_[0]);
      std::vector<cv::dnn::MatShape> in_shapes;
      std::vector<cv::dnn::MatShape> out_shapes;
      net_.getLayerShapes(cv::dnn::MatShape{1, 3, height_, width_}, id, in_shapes, out_shapes);
      if (in_shapes.size() >= 2) {
        const auto total = [](const cv::dnn::MatShape& s) {
          std::int64_t t = 1;
          for (int d : s) t *= d;
          return t;
        };
        const std::int64_t loc = total(in_shapes[0]);
        const std::int64_t conf = total(in_shapes[1]);
        if (loc > 0 && loc % 4 == 0 && conf % (loc / 4) == 0) num_classes_with_bg_ = static_cast<int>(conf / (loc / 4));
      }
    } catch (const cv::Exception&) {
      num_classes_with_bg_ = 0;  // unknown: the labels cannot be checked against the model
    }
  }
  if (num_classes_with_bg_ != 0 && num_classes_with_bg_ < 2)
    fail("model", "'" + p.model.string() + "' scores " + std::to_string(num_classes_with_bg_) +
                      " class (background only); an SSD needs background + at least one class");
  if (!labels_.empty() && num_classes_with_bg_ != 0 &&
      labels_.size() != static_cast<std::size_t>(num_classes_with_bg_ - 1))
    fail("labels", "'" + p.labels.string() + "' names " + std::to_string(labels_.size()) + " classes, the model has " +
                       std::to_string(num_classes_with_bg_ - 1) + " (" + std::to_string(num_classes_with_bg_) +
                       " scores per box, background first)");

  // Classes to keep, by name or id.
  keep_.clear();
  if (!p.classes.empty()) {
    const int n = num_classes_with_bg_ != 0 ? num_classes_with_bg_ - 1 : static_cast<int>(labels_.size());
    std::vector<std::uint8_t> keep(static_cast<std::size_t>(std::max(n, 0)) + 1, 0);
    for (const std::string& c : p.classes) {
      int id = 0;
      const auto it = std::find(labels_.begin(), labels_.end(), c);
      if (it != labels_.end()) {
        id = static_cast<int>(it - labels_.begin()) + 1;
      } else {
        std::size_t used = 0;
        try {
          id = std::stoi(c, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != c.size() || id < 1 || (n > 0 && id > n)) {
          std::string names;
          for (const auto& l : labels_) names += (names.empty() ? "" : ", ") + l;
          fail("classes", "'" + c + "' is not a class of the model (" +
                              (labels_.empty() ? "ids 1 ... " + std::to_string(n) : "classes: " + names) + ")");
        }
      }
      if (static_cast<std::size_t>(id) >= keep.size()) keep.resize(static_cast<std::size_t>(id) + 1, 0);
      keep[static_cast<std::size_t>(id)] = 1;
    }
    keep_ = std::move(keep);
  }
}

std::string SsdDetector::preprocess(const Image& image, const RoiPx& roi) {
  int type = CV_8UC3;
  bool swap = params_.swap_rb;
  switch (image.format) {
    case PixelFormat::kBgr8: break;
    case PixelFormat::kRgb8: swap = !swap; break;
    case PixelFormat::kBgra8: type = CV_8UC4; break;
    case PixelFormat::kGray8: type = CV_8UC1; break;
    default:
      return std::string("input image is ") + pixel_format_name(image.format) +
             "; ssd_detector takes bgr8, rgb8, bgra8 or gray8";
  }
  if (image.empty()) return "input image is empty";
  const std::size_t row_bytes = static_cast<std::size_t>(image.width) * bytes_per_pixel(image.format);
  if (image.stride < row_bytes)
    return "input image: the stride (" + std::to_string(image.stride) + " bytes) is shorter than a row";
  const cv::Mat src(image.height, image.width, type, const_cast<std::uint8_t*>(image.data()), image.stride);
  cv::resize(src(cv::Rect(roi.x, roi.y, roi.w, roi.h)), resized_, cv::Size(width_, height_), 0, 0, cv::INTER_AREA);

  // HWC uint8 → NCHW float: (pixel − mean[c]) · scale, in the network's channel order.
  const int channels = resized_.channels();
  const auto scale = static_cast<float>(params_.scale);
  const std::size_t plane = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  auto* out = blob_.ptr<float>();
  // Source channel of network channel n: BGR order keeps 0, 1, 2; swapped takes 2, 1, 0.
  const int src_ch[3] = {swap ? 2 : 0, 1, swap ? 0 : 2};
  const float m0 = mean_[0], m1 = mean_[1], m2 = mean_[2];
  float* o0 = out;
  float* o1 = out + plane;
  float* o2 = out + 2 * plane;
  for (int y = 0; y < height_; ++y) {
    const std::uint8_t* r = resized_.ptr<std::uint8_t>(y);
    const std::size_t base = static_cast<std::size_t>(y) * static_cast<std::size_t>(width_);
    if (channels == 1) {
      for (int x = 0; x < width_; ++x) {
        const float v = r[x];
        o0[base + x] = (v - m0) * scale;
        o1[base + x] = (v - m1) * scale;
        o2[base + x] = (v - m2) * scale;
      }
    } else {
      for (int x = 0; x < width_; ++x) {
        const std::uint8_t* px = r + static_cast<std::ptrdiff_t>(x) * channels;
        o0[base + x] = (static_cast<float>(px[src_ch[0]]) - m0) * scale;
        o1[base + x] = (static_cast<float>(px[src_ch[1]]) - m1) * scale;
        o2[base + x] = (static_cast<float>(px[src_ch[2]]) - m2) * scale;
      }
    }
  }
  return {};
}

void SsdDetector::collect_detection_output(const cv::Mat& out, std::vector<Candidate>& cands) const {
  const int n = out.size[2];
  const auto* d = out.ptr<float>();
  for (int i = 0; i < n; ++i, d += 7) {
    if (d[0] < 0) continue;  // padding rows
    const int cls = static_cast<int>(std::lround(d[1]));
    if (cls < 1 || d[2] < params_.score_threshold) continue;
    if (!keep_.empty() && (static_cast<std::size_t>(cls) >= keep_.size() || keep_[static_cast<std::size_t>(cls)] == 0))
      continue;
    Candidate c;
    c.class_id = cls;
    c.score = d[2];
    c.x1 = d[3];
    c.y1 = d[4];
    c.x2 = d[5];
    c.y2 = d[6];
    cands.push_back(c);
  }
}

Status SsdDetector::process(Context& ctx) {
  const Image& image = ctx.get(kImage);
  RoiPx roi{0, 0, image.width, image.height};
  if (!params_.roi.empty()) {
    roi = {static_cast<int>(params_.roi[0]), static_cast<int>(params_.roi[1]), static_cast<int>(params_.roi[2]),
           static_cast<int>(params_.roi[3])};
    if (static_cast<std::int64_t>(roi.x) + roi.w > image.width || static_cast<std::int64_t>(roi.y) + roi.h > image.height)
      return Status::error("roi [" + std::to_string(roi.x) + ", " + std::to_string(roi.y) + ", " + std::to_string(roi.w) +
                           ", " + std::to_string(roi.h) + "] does not fit in the " + std::to_string(image.width) + " x " +
                           std::to_string(image.height) + " input image");
  }
  if (const std::string why = preprocess(image, roi); !why.empty()) return Status::error(why);
  net_.setInput(blob_);
  net_.forward(outs_, out_names_);

  cands_.clear();
  std::vector<Candidate> kept;
  if (layout_ == Layout::kRawHeads) {
    const cv::Mat& loc = outs_[static_cast<std::size_t>(loc_index_)];
    const cv::Mat& conf = outs_[static_cast<std::size_t>(conf_index_)];
    decode_raw_heads(loc.ptr<float>(), conf.ptr<float>(), loc.size[1], conf.size[2], priors_,
                     static_cast<float>(params_.variances[0]), static_cast<float>(params_.variances[1]),
                     static_cast<float>(params_.score_threshold), keep_, cands_);
    kept = nms_per_class(cands_, static_cast<float>(params_.nms_threshold), 0,
                         static_cast<int>(params_.candidates_per_class));
  } else {
    collect_detection_output(outs_[0], cands_);
    std::stable_sort(cands_.begin(), cands_.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
    kept.swap(cands_);
  }
  suppress_across_classes(kept, static_cast<float>(params_.cross_class_nms_threshold));
  if (params_.top_k > 0 && kept.size() > static_cast<std::size_t>(params_.top_k))
    kept.resize(static_cast<std::size_t>(params_.top_k));

  Detections out;
  out.frame_id = image.frame_id;
  out.image_width = image.width;
  out.image_height = image.height;
  out.items.reserve(kept.size());
  const auto W = static_cast<float>(image.width);
  const auto H = static_cast<float>(image.height);
  for (const Candidate& c : kept) {
    const BoxImg b = to_image(c, roi);
    Detection d;
    d.class_id = c.class_id;
    d.label = static_cast<std::size_t>(c.class_id) <= labels_.size() ? labels_[static_cast<std::size_t>(c.class_id) - 1]
                                                                     : "class_" + std::to_string(c.class_id);
    d.score = c.score;
    d.box = {std::clamp(b.x1, 0.0F, W), std::clamp(b.y1, 0.0F, H), std::clamp(b.x2, 0.0F, W), std::clamp(b.y2, 0.0F, H)};
    if (d.box.width() <= 0 || d.box.height() <= 0) continue;  // wholly outside the image
    out.items.push_back(std::move(d));
  }
  if (layout_ == Layout::kDetectionOutput) cands_.swap(kept);  // keep the buffer for the next frame
  ctx.emit(kDetections, std::move(out));
  return Status::ok();
}

}  // namespace pipekit::ssd
