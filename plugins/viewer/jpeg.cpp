#include "jpeg.hpp"

#include <csetjmp>
#include <cstdio>  // before jpeglib.h, which uses FILE without including it
#include <cstdlib>
#include <cstring>

#include <jpeglib.h>

#ifndef JCS_EXTENSIONS
#error "the viewer needs libjpeg-turbo's JCS_EXT_BGR (Debian: libjpeg62-turbo-dev)"
#endif

namespace pipekit::viewer {

namespace {

struct JpegError {
  jpeg_error_mgr pub;  // first: libjpeg's jpeg_error_mgr* is also a JpegError*
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

[[noreturn]] void on_error(j_common_ptr cinfo) {
  auto* e = reinterpret_cast<JpegError*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, e->message);
  std::longjmp(e->jump, 1);
}
void on_message(j_common_ptr /*cinfo*/) {}

struct State {
  JpegError error;
  jpeg_compress_struct cinfo;
  unsigned char* buffer = nullptr;
  unsigned long size = 0;  // NOLINT(google-runtime-int): libjpeg's type
};

// Kept apart from the caller's frame: libjpeg changes `state` between setjmp and longjmp.
bool encode_protected(const std::uint8_t* pixels, int width, int height, std::size_t stride, int quality, State* state) {
  jpeg_compress_struct* cinfo = &state->cinfo;
  cinfo->err = jpeg_std_error(&state->error.pub);
  state->error.pub.error_exit = on_error;
  state->error.pub.output_message = on_message;
  if (setjmp(state->error.jump) != 0) {
    jpeg_destroy_compress(cinfo);
    return false;
  }
  jpeg_create_compress(cinfo);
  jpeg_mem_dest(cinfo, &state->buffer, &state->size);
  cinfo->image_width = static_cast<JDIMENSION>(width);
  cinfo->image_height = static_cast<JDIMENSION>(height);
  cinfo->input_components = 3;
  cinfo->in_color_space = JCS_EXT_BGR;
  jpeg_set_defaults(cinfo);
  jpeg_set_quality(cinfo, quality, TRUE);
  jpeg_start_compress(cinfo, TRUE);
  for (int y = 0; y < height; ++y) {
    auto* row = const_cast<JSAMPROW>(pixels + stride * static_cast<std::size_t>(y));  // read only
    jpeg_write_scanlines(cinfo, &row, 1);
  }
  jpeg_finish_compress(cinfo);
  jpeg_destroy_compress(cinfo);
  return true;
}

}  // namespace

bool encode_jpeg_bgr(const std::uint8_t* pixels, int width, int height, std::size_t stride, int quality,
                     std::vector<std::uint8_t>& out, std::string& error) {
  State state{};
  const bool ok = encode_protected(pixels, width, height, stride, quality, &state);
  if (ok) out.assign(state.buffer, state.buffer + state.size);
  else error = state.error.message;
  std::free(state.buffer);  // jpeg_mem_dest's buffer is malloc'd
  return ok;
}

}  // namespace pipekit::viewer
