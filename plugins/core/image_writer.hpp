#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "pipekit/node.hpp"
#include "pipekit/types/image.hpp"

namespace pipekit::core {

/// image_writer: writes every image to a file in a folder, named after the packet's sequence number
/// (prefix + 6-digit zero-padded sequence + extension, e.g. frame_000042.png).
///
/// Formats: gray8, bgr8, rgb8 (written as colour) and bgra8 (png keeps the alpha, jpg drops it) in
/// both; gray16 in png only; float32 in neither.
///
/// Each file is written under a hidden temporary name in the same folder and renamed when complete,
/// so a reader watching the folder never sees half a file; a failed write leaves nothing behind.
///
/// Inputs:
///   image         pipekit/Image  frames to write
/// Params:
///   folder        path    required   where the files go; created (with its parents) if missing;
///                                    relative to the YAML file
///   format        string  "png"      png | jpg
///   prefix        string  "frame_"   start of every file name
///   jpeg_quality  int     95         jpg only, 0..100
///   every         int     1          write every Nth image (by sequence number: 0, N, 2N ...)
/// Example:
///   writer:
///     type: image_writer
///     params: {folder: ../out/frames, format: jpg, jpeg_quality: 90}
///     inputs: {image: camera.image}
class ImageWriter final : public Node {
 public:
  struct Params {
    Path folder;
    std::string format = "png";
    std::string prefix = "frame_";
    int jpeg_quality = 95;
    std::int64_t every = 1;
    void visit(ParamVisitor& v) {
      v.field("folder", folder, "folder to write the files to; created if missing").required();
      v.field("format", format, "file format").choices({"png", "jpg"});
      v.field("prefix", prefix, "start of every file name");
      v.field("jpeg_quality", jpeg_quality, "jpg quality").range(0, 100);
      v.field("every", every, "write every Nth image (sequence numbers 0, N, 2N ...)").range(1, 1000000);
    }
  };
  static constexpr auto kImage = Input<Image>{"image", "frames to write"};

  static NodeSpec spec() { return NodeSpec::make<Params>("Writes images to png or jpg files").input(kImage); }
  void configure(Config& cfg) override;
  Status process(Context& ctx) override;

 private:
  [[nodiscard]] std::filesystem::path file_for(std::uint64_t sequence) const;

  Params params_;
  bool jpg_ = false;  ///< format is "jpg" (else "png")
};

}  // namespace pipekit::core
