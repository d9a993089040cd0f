#include "voc_writer.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <system_error>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "pipekit_dataset/atomic_file.hpp"
#include "pipekit_dataset/labels.hpp"
#include "pipekit_dataset/split.hpp"
#include "pipekit_dataset/voc_format.hpp"

namespace pipekit::dataset {
namespace {

namespace fs = std::filesystem;

/// The entries of <root> the writer owns: what overwrite replaces.
const char* const kOwnedEntries[] = {"JPEGImages", "Annotations", "ImageSets", "labels.txt", "label_map.pbtxt",
                                     "summary.txt"};

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

/// "1 original", "5 originals".
std::string originals(std::size_t n) { return std::to_string(n) + (n == 1 ? " original" : " originals"); }

std::string fixed(double v, int decimals) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

}  // namespace

void VocWriter::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  node_id_ = cfg.node_id();
  const fs::path& folder = params_.folder.value;
  if (folder.empty()) cfg.fail("folder", "is empty");

  if (params_.layout == "devkit") {
    if (params_.year.empty() || params_.year.find_first_not_of("0123456789") != std::string::npos)
      cfg.fail("year", "'" + params_.year + "' is not a year such as 2007 or 2012");
    root_ = folder / "VOCdevkit" / ("VOC" + params_.year);
    xml_folder_ = "VOC" + params_.year;
  } else {
    root_ = folder;
    xml_folder_ = (folder.filename().empty() ? folder.parent_path() : folder).filename().string();
  }

  try {
    group_suffix_ = std::regex(params_.group_suffix, std::regex::ECMAScript);
  } catch (const std::regex_error& e) {
    cfg.fail("group_suffix", "'" + params_.group_suffix + "' is not a regular expression: " + e.what());
  }

  for (std::size_t i = 0; i < params_.classes.size(); ++i) {
    const std::string& name = params_.classes[i];
    if (const std::string why = class_name_problem(name); !why.empty())
      cfg.fail("classes", "entry " + std::to_string(i + 1) + ": " + why);
    if (!id_by_class_.emplace(name, static_cast<int>(i) + 1).second)
      cfg.fail("classes", "'" + name + "' is listed twice");
    class_by_id_.emplace(static_cast<int>(i) + 1, name);
  }

  std::error_code ec;
  fs::create_directories(folder, ec);
  if (!ec && !fs::is_directory(folder, ec)) ec = std::make_error_code(std::errc::not_a_directory);
  if (ec) cfg.fail("folder", "cannot create folder '" + folder.string() + "': " + ec.message());
  const bool empty = fs::is_empty(folder, ec);
  if (ec) cfg.fail("folder", "cannot read folder '" + folder.string() + "': " + ec.message());
  if (!empty && !params_.overwrite)
    cfg.fail("folder", "'" + folder.string() +
                           "' is not empty; write into an empty folder, or set overwrite: true to replace the "
                           "dataset there");
  // Find out now, not after the first image has been made, that nothing can be written there.
  const fs::path probe = folder / ".voc_writer_probe";
  if (const std::string why = write_file_atomically(probe, std::string_view()); !why.empty())
    cfg.fail("folder", "cannot write into folder '" + folder.string() + "': " + why);
  fs::remove(probe, ec);

  Progress::Mode mode = Progress::Mode::kOff;
  if (params_.progress == "auto") mode = Progress::automatic(stderr, static_cast<std::uint64_t>(params_.expected_images));
  if (params_.progress == "bar") mode = Progress::Mode::kBar;
  if (params_.progress == "lines") mode = Progress::Mode::kLines;
  progress_mode_ = mode;
}

Status VocWriter::start(Context& /*ctx*/) {
  std::error_code ec;
  if (params_.overwrite) {
    for (const char* entry : kOwnedEntries) {
      fs::remove_all(root_ / entry, ec);
      if (ec) return Status::error("cannot remove '" + (root_ / entry).string() + "' to overwrite it: " + ec.message());
    }
  }
  for (const fs::path& dir : {root_ / "JPEGImages", root_ / "Annotations", root_ / "ImageSets" / "Main"}) {
    fs::create_directories(dir, ec);
    if (ec) return Status::error("cannot create folder '" + dir.string() + "': " + ec.message());
  }
  // The clock of the rate and the ETA starts with the run, not when the pipeline was loaded.
  progress_ = std::make_unique<Progress>(stderr, progress_mode_, static_cast<std::uint64_t>(params_.expected_images),
                                         static_cast<std::uint64_t>(params_.progress_every), node_id_ + ": ");
  started_ = true;
  return Status::ok();
}

std::string VocWriter::check_class(std::size_t index, const Detection& d, const std::string& who) {
  const std::string box = who + ": " + box_name(index, d);
  if (const std::string why = class_name_problem(d.label); !why.empty()) return box + ": " + why;
  if (d.class_id <= 0)
    return box + " has class_id " + std::to_string(d.class_id) + "; class ids start at 1 (0 is the background)";
  if (!params_.classes.empty()) {
    const auto it = id_by_class_.find(d.label);
    if (it == id_by_class_.end())
      return box + ": unknown class label '" + d.label + "'; the classes are: " + join(params_.classes);
    if (it->second != d.class_id)
      return box + " has class_id " + std::to_string(d.class_id) + " but '" + d.label + "' is class " +
             std::to_string(it->second) + " in classes";
    return {};
  }
  const auto by_id = class_by_id_.find(d.class_id);
  if (by_id != class_by_id_.end() && by_id->second != d.label)
    return box + ": class_id " + std::to_string(d.class_id) + " is '" + by_id->second + "' in earlier images";
  const auto by_name = id_by_class_.find(d.label);
  if (by_name != id_by_class_.end() && by_name->second != d.class_id)
    return box + " has class_id " + std::to_string(d.class_id) + " but '" + d.label + "' had class_id " +
           std::to_string(by_name->second) + " in earlier images";
  class_by_id_.emplace(d.class_id, d.label);
  id_by_class_.emplace(d.label, d.class_id);
  return {};
}

Status VocWriter::process(Context& ctx) {
  const AnnotatedImage& in = ctx.get(kAnnotated);
  if (const std::string why = image_name_problem(in.name); !why.empty()) return Status::error(why);
  const std::string who = "image '" + in.name + "'";
  if (names_.count(in.name) != 0) return Status::error(who + " was already written (names must be unique)");
  const Image& im = in.image;
  if (im.empty()) return Status::error(who + ": the image is empty");
  if (im.format != PixelFormat::kBgr8)
    return Status::error(who + ": the image is " + pixel_format_name(im.format) + "; voc_writer needs bgr8");

  VocAnnotation a;
  a.folder = xml_folder_;
  a.filename = in.name + ".jpg";
  a.database = params_.database;
  a.width = im.width;
  a.height = im.height;
  Record rec;
  rec.name = in.name;
  rec.group = group_of(in.name, group_suffix_);
  std::uint64_t skipped = 0;
  for (std::size_t k = 0; k < in.boxes.items.size(); ++k) {
    const Detection& d = in.boxes.items[k];
    if (const std::string why = check_class(k, d, who); !why.empty()) return Status::error(why);
    if (const std::string why = box_problem(d.box, im.width, im.height); !why.empty())
      return Status::error(who + ": " + box_name(k, d) + ": " + why);
    const std::optional<VocBox> box = to_voc_box(d.box, im.width, im.height);
    if (!box) {
      ++skipped;  // thinner than a pixel: nothing a detector could learn
      continue;
    }
    VocObject o;
    o.name = d.label;
    o.difficult = is_difficult(d);
    o.truncated = d.truncated || touches_border(d.box, im.width, im.height);
    o.box = *box;
    a.objects.push_back(std::move(o));
    rec.boxes.emplace_back(d.class_id, is_difficult(d));
  }

  std::vector<unsigned char> jpeg;
  const cv::Mat mat(im.height, im.width, CV_8UC3, const_cast<std::uint8_t*>(im.data()), im.stride);
  try {
    if (!cv::imencode(".jpg", mat, jpeg, {cv::IMWRITE_JPEG_QUALITY, params_.jpeg_quality}))
      return Status::error(who + ": the JPEG encoder failed");
  } catch (const cv::Exception& e) {
    return Status::error(who + ": the JPEG encoder failed: " + e.what());
  }
  if (const std::string why = write_file_atomically(root_ / "JPEGImages" / a.filename, jpeg.data(), jpeg.size());
      !why.empty())
    return Status::error(why);
  if (const std::string why = write_file_atomically(root_ / "Annotations" / (in.name + ".xml"), to_xml(a));
      !why.empty())
    return Status::error(why);

  names_.insert(in.name);
  boxes_written_ += a.objects.size();
  boxes_skipped_ += skipped;
  records_.push_back(std::move(rec));
  progress_->update(records_.size());
  return Status::ok();
}

Status VocWriter::end_of_stream(Context& ctx) {
  // After Ctrl-C (or --duration) the stream ends early: say so in the summary.
  const std::string why = finish(!ctx.stop_requested());
  return why.empty() ? Status::ok() : Status::error(why);
}

void VocWriter::stop() {
  if (!started_ || finished_) return;
  // The run ended before the stream did (Ctrl-C, an error elsewhere): the images written so far
  // still make a consistent dataset.
  if (const std::string why = finish(false); !why.empty())
    std::fprintf(stderr, "%s: %s\n", node_id_.c_str(), why.c_str());
}

std::string VocWriter::finish(bool complete) {
  finished_ = true;
  progress_->finish(records_.size());

  std::vector<std::string> groups;
  groups.reserve(records_.size());
  for (const Record& r : records_) groups.push_back(r.group);
  const std::map<std::string, bool> is_train =
      split_groups(groups, params_.train_fraction, static_cast<std::uint64_t>(params_.seed));

  // Images of each set, sorted by name as the VOC lists are.
  std::vector<const Record*> sorted;
  for (const Record& r : records_) sorted.push_back(&r);
  std::sort(sorted.begin(), sorted.end(), [](const Record* a, const Record* b) { return a->name < b->name; });
  struct Set {
    const char* name;
    std::vector<const Record*> records;
  };
  Set sets[3] = {{"train", {}}, {"val", {}}, {"trainval", {}}};
  for (const Record* r : sorted) {
    sets[is_train.at(r->group) ? 0 : 1].records.push_back(r);
    sets[2].records.push_back(r);
  }

  const fs::path main = root_ / "ImageSets" / "Main";
  for (const Set& s : sets) {
    std::string list;
    for (const Record* r : s.records) list += r->name + "\n";
    if (std::string why = write_file_atomically(main / (std::string(s.name) + ".txt"), list); !why.empty()) return why;
    for (const auto& [id, cls] : class_by_id_) {
      std::string lines;
      for (const Record* r : s.records) {
        int flag = -1;
        for (const auto& [box_class, difficult] : r->boxes)
          if (box_class == id) flag = std::max(flag, difficult ? 0 : 1);
        lines += class_list_line(r->name, flag);
      }
      if (std::string why = write_file_atomically(main / (cls + "_" + s.name + ".txt"), lines); !why.empty())
        return why;
    }
  }

  // Label maps: line k of labels.txt is class k; ids never seen (and not in `classes`) are held by
  // a placeholder so that the numbering stays right.
  std::string labels;
  std::string pbtxt;
  const int max_id = class_by_id_.empty() ? 0 : class_by_id_.rbegin()->first;
  for (int id = 1; id <= max_id; ++id) {
    const auto it = class_by_id_.find(id);
    labels += (it != class_by_id_.end() ? it->second : "unused_" + std::to_string(id)) + "\n";
  }
  for (const auto& [id, cls] : class_by_id_)
    pbtxt += "item {\n  id: " + std::to_string(id) + "\n  name: '" + cls + "'\n}\n";
  if (std::string why = write_file_atomically(root_ / "labels.txt", labels); !why.empty()) return why;
  if (std::string why = write_file_atomically(root_ / "label_map.pbtxt", pbtxt); !why.empty()) return why;

  // The summary.
  struct Counts {
    std::uint64_t train = 0, val = 0, difficult = 0;
  };
  std::map<int, Counts> per_class;
  std::uint64_t train_groups = 0;
  for (const auto& [g, train] : is_train) train_groups += train ? 1 : 0;
  for (const Record& r : records_) {
    const bool train = is_train.at(r.group);
    for (const auto& [id, difficult] : r.boxes) {
      Counts& c = per_class[id];
      (train ? c.train : c.val) += 1;
      c.difficult += difficult ? 1 : 0;
    }
  }
  const double elapsed = progress_->elapsed_s();
  std::string s;
  s += "wrote " + std::to_string(records_.size()) + " images (" + originals(is_train.size()) + ") with " +
       std::to_string(boxes_written_) + " boxes to " + root_.string() + " in " + duration_text(elapsed) + " (" +
       fixed(elapsed > 0 ? static_cast<double>(records_.size()) / elapsed : 0.0, 1) + " images/s)" +
       (complete ? "" : "; the run was stopped before the end of the stream") + "\n";
  s += "  train: " + std::to_string(sets[0].records.size()) + " images (" + originals(train_groups) +
       "); val: " + std::to_string(sets[1].records.size()) + " images (" +
       originals(is_train.size() - train_groups) + "); split by original, train_fraction " +
       fixed(params_.train_fraction, 2) + ", seed " + std::to_string(params_.seed) + "\n";
  if (boxes_skipped_ != 0)
    s += "  " + std::to_string(boxes_skipped_) + " boxes thinner than a pixel were left out\n";
  std::size_t width = 5;
  for (const auto& [id, cls] : class_by_id_) width = std::max(width, cls.size());
  char line[256];
  std::snprintf(line, sizeof line, "  %3s  %-*s  %7s  %7s  %9s\n", "id", static_cast<int>(width), "class", "train",
                "val", "difficult");
  s += line;
  for (const auto& [id, cls] : class_by_id_) {
    const Counts c = per_class.count(id) != 0 ? per_class.at(id) : Counts{};
    std::snprintf(line, sizeof line, "  %3d  %-*s  %7llu  %7llu  %9llu\n", id, static_cast<int>(width), cls.c_str(),
                  static_cast<unsigned long long>(c.train), static_cast<unsigned long long>(c.val),
                  static_cast<unsigned long long>(c.difficult));
    s += line;
  }
  if (records_.empty()) s += "  warning: no image reached the writer\n";
  else if (sets[1].records.empty()) s += "  warning: the validation set is empty\n";
  else if (sets[0].records.empty()) s += "  warning: the training set is empty\n";
  if (std::string why = write_file_atomically(root_ / "summary.txt", s); !why.empty()) return why;

  // Every line with the node's id, like the rest of the run's messages.
  std::string printed;
  std::size_t pos = 0;
  while (pos < s.size()) {
    const std::size_t end = s.find('\n', pos);
    printed += node_id_ + ": " + s.substr(pos, end - pos) + "\n";
    pos = end + 1;
  }
  std::fputs(printed.c_str(), stderr);
  std::fflush(stderr);
  return {};
}

}  // namespace pipekit::dataset
