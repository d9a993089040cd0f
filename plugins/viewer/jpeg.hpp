#pragma once
// JPEG encoding of a bgr8 buffer into memory, with libjpeg-turbo directly (OpenCV's imgcodecs would
// bring some 140 shared libraries into every process that loads the plugin).

#include <cstdint>
#include <string>
#include <vector>

namespace pipekit::viewer {

/// Encodes `height` rows of `width` bgr8 pixels, `stride` bytes apart. Returns false with `error` set
/// when libjpeg refuses.
bool encode_jpeg_bgr(const std::uint8_t* pixels, int width, int height, std::size_t stride, int quality,
                     std::vector<std::uint8_t>& out, std::string& error);

}  // namespace pipekit::viewer
