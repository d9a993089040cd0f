// color-blob-stats: learns color_blob_detector's class statistics from a Pascal VOC dataset (as
// voc_writer writes it), segmenting every image exactly as the node does and measuring the blob
// pixels inside each labelled box.
//
//   color-blob-stats --voc datasets/sim_voc/VOCdevkit/VOC2007 --set train --out models/color_blob/class_stats.yaml
//
// Difficult boxes are skipped. The output is deterministic for a given dataset.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "color_blob_core.hpp"

namespace {

using namespace pipekit::ssd::blob;

struct Box {
  std::string name;
  int x1, y1, x2, y2;
  bool difficult;
};

std::string tag(const std::string& xml, const std::string& t, std::size_t from, std::size_t to) {
  const std::string open = "<" + t + ">";
  const std::size_t a = xml.find(open, from);
  if (a == std::string::npos || a >= to) return {};
  const std::size_t b = xml.find("</" + t + ">", a);
  if (b == std::string::npos || b > to) return {};
  return xml.substr(a + open.size(), b - a - open.size());
}

std::vector<Box> read_annotation(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read '" + file + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string xml = ss.str();
  std::vector<Box> boxes;
  std::size_t pos = 0;
  while ((pos = xml.find("<object>", pos)) != std::string::npos) {
    const std::size_t end = xml.find("</object>", pos);
    if (end == std::string::npos) throw std::runtime_error(file + ": unterminated <object>");
    Box b;
    b.name = tag(xml, "name", pos, end);
    b.difficult = tag(xml, "difficult", pos, end) == "1";
    try {
      b.x1 = std::stoi(tag(xml, "xmin", pos, end));
      b.y1 = std::stoi(tag(xml, "ymin", pos, end));
      b.x2 = std::stoi(tag(xml, "xmax", pos, end));
      b.y2 = std::stoi(tag(xml, "ymax", pos, end));
    } catch (const std::exception&) {
      throw std::runtime_error(file + ": an object without a valid bndbox");
    }
    if (b.name.empty()) throw std::runtime_error(file + ": an object without a name");
    boxes.push_back(b);
    pos = end;
  }
  return boxes;
}

int usage() {
  std::fprintf(stderr,
               "usage: color-blob-stats --voc VOC2007_DIR --out FILE [--set train|val|trainval] [--downscale N] [--open-px N]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string voc;
  std::string out;
  std::string set = "train";
  StatsFile s;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--voc") voc = next();
    else if (a == "--out") out = next();
    else if (a == "--set") set = next();
    else if (a == "--downscale") s.downscale = std::atoi(next().c_str());
    else if (a == "--open-px") s.open_px = std::atoi(next().c_str());
    else return usage();
  }
  if (voc.empty() || out.empty() || s.downscale < 1) return usage();
  try {
    std::vector<std::string> labels;
    {
      std::ifstream in(voc + "/labels.txt");
      if (!in) throw std::runtime_error("cannot read '" + voc + "/labels.txt'");
      for (std::string l; std::getline(in, l);)
        if (!l.empty()) labels.push_back(l);
    }
    std::vector<std::string> names;
    {
      const std::string list = voc + "/ImageSets/Main/" + set + ".txt";
      std::ifstream in(list);
      if (!in) throw std::runtime_error("cannot read '" + list + "'");
      for (std::string l; std::getline(in, l);)
        if (!l.empty()) names.push_back(l);
    }
    struct Acc {
      std::vector<Features> samples;
    };
    std::vector<Acc> acc(labels.size());
    Segmentation seg;
    cv::Mat lab;
    std::size_t done = 0;
    for (const std::string& name : names) {
      const std::vector<Box> boxes = read_annotation(voc + "/Annotations/" + name + ".xml");
      const cv::Mat im = cv::imread(voc + "/JPEGImages/" + name + ".jpg", cv::IMREAD_COLOR);
      if (im.empty()) throw std::runtime_error("cannot read '" + voc + "/JPEGImages/" + name + ".jpg'");
      segment(im, s.table, s.downscale, s.open_px, seg);
      for (const Box& b : boxes) {
        if (b.difficult) continue;
        const auto it = std::find(labels.begin(), labels.end(), b.name);
        if (it == labels.end()) throw std::runtime_error(name + ": class '" + b.name + "' is not in labels.txt");
        const int d = seg.downscale;
        cv::Rect box(b.x1 / d, b.y1 / d, std::max(1, (b.x2 - b.x1) / d), std::max(1, (b.y2 - b.y1) / d));
        box &= cv::Rect(0, 0, seg.small.cols, seg.small.rows);
        if (box.area() <= 0) continue;
        Features f{};
        if (!features(seg.small, seg.foreground(box), box, lab, f)) continue;
        acc[static_cast<std::size_t>(it - labels.begin())].samples.push_back(f);
      }
      if (++done % 500 == 0) std::fprintf(stderr, "%zu / %zu images\n", done, names.size());
    }
    // Floors on the spread: a class seen under one light only must not become infinitely strict.
    const Features floor_sd = {2.0, 1.0, 1.0, 1.0, 0.5, 0.5, 0.05};
    std::size_t total = 0;
    for (std::size_t c = 0; c < labels.size(); ++c) {
      const auto& v = acc[c].samples;
      if (v.size() < 2) throw std::runtime_error("class '" + labels[c] + "' has " + std::to_string(v.size()) + " samples; need 2+");
      ClassStats cs;
      cs.id = static_cast<int>(c) + 1;
      cs.label = labels[c];
      cs.samples = static_cast<int>(v.size());
      for (int k = 0; k < kFeatures; ++k) {
        const auto i = static_cast<std::size_t>(k);
        double m = 0;
        for (const auto& f : v) m += f[i];
        m /= static_cast<double>(v.size());
        double q = 0;
        for (const auto& f : v) q += (f[i] - m) * (f[i] - m);
        cs.mean[i] = m;
        cs.stddev[i] = std::max(floor_sd[i], std::sqrt(q / static_cast<double>(v.size() - 1)));
      }
      total += v.size();
      s.classes.push_back(cs);
    }
    std::string comment =
        "# color_blob_detector's class statistics: per class, mean and standard deviation of the blob features\n"
        "# (L*a*b* in OpenCV's 8-bit scale, log of box height / width), and the table colour used to segment.\n"
        "# Written by color-blob-stats from the '" + set + "' set of a pipelines/make_dataset.yaml dataset\n"
        "# (" + std::to_string(names.size()) + " images, " + std::to_string(total) + " non-difficult boxes); do not edit by hand:\n"
        "#   color-blob-stats --voc datasets/sim_voc/VOCdevkit/VOC2007 --set " + set + " --out models/color_blob/class_stats.yaml\n";
    save_stats(out, s, comment);
    std::fprintf(stderr, "wrote %s: %zu classes from %zu boxes in %zu images\n", out.c_str(), s.classes.size(), total,
                 names.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "color-blob-stats: %s\n", e.what());
    return 1;
  }
  return 0;
}
