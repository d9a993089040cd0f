#include "image_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <cerrno>
#include <csetjmp>
#include <cstddef>
#include <cstdint>
#include <cstdio>  // before jpeglib.h, which uses FILE without including it
#include <string>
#include <system_error>
#include <type_traits>

#include <jerror.h>
#include <jpeglib.h>
#include <png.h>
#include <zlib.h>  // Z_RLE only; libpng does the compressing

// The jpg encoder hands libjpeg bgr/bgrx rows as they are, which only libjpeg-turbo understands.
#ifndef JCS_EXTENSIONS
#error "image_writer needs libjpeg-turbo's JCS_EXT_* colour spaces (Debian: libjpeg62-turbo-dev)"
#endif

// The encoding is done with libpng and libjpeg(-turbo) directly rather than OpenCV's imgcodecs:
// loading imgcodecs drags in some 140 shared libraries (GDAL among them) and costs every pipeline
// that loads the core plugin ~100 ms at start, whether it writes images or not.

namespace pipekit::core {
namespace {

namespace fs = std::filesystem;

std::string errno_message(int err) { return std::error_code(err, std::generic_category()).message(); }

// Why `im` cannot be written (as jpg if `jpg`, else png), or "" if it can.
std::string unwritable(const Image& im, bool jpg) {
  if (im.empty()) return "the image is empty";
  if (im.stride < static_cast<std::size_t>(im.width) * bytes_per_pixel(im.format))
    return "the stride (" + std::to_string(im.stride) + " bytes) is shorter than a row";
  switch (im.format) {
    case PixelFormat::kGray8:
    case PixelFormat::kBgr8:
    case PixelFormat::kRgb8:
    case PixelFormat::kBgra8:
      return {};
    case PixelFormat::kGray16:
      if (jpg) return "gray16 images cannot be written as jpg (JPEG holds 8-bit samples); use format: png";
      return {};
    case PixelFormat::kFloat32:
      return "float32 images cannot be written as png or jpg";
  }
  return "unknown pixel format";
}

// ---------------------------------------------------------------------------------------------------
// The encoders. libpng and libjpeg report errors by longjmp()ing out of the library back to a
// setjmp() in the caller. A longjmp must not skip over a C++ object with a non-trivial destructor
// (that is undefined behaviour, and in practice a leak), so each function that calls setjmp, and every
// callback a longjmp leaves, holds plain C data only: the image, the FILE and a buffer for the message,
// all in an EncodeJob. The C++ side (names, Status, cleanup) stays in process(), which calls them.

struct EncodeJob {
  std::FILE* file;
  const std::uint8_t* pixels;  // row y starts at pixels + y * stride
  std::size_t stride;
  int width;
  int height;
  PixelFormat format;
  int jpeg_quality;
  int write_errno;                 // set when writing to the file failed; then `message` is moot
  char message[JMSG_LENGTH_MAX];   // what the library said went wrong
};
static_assert(std::is_trivially_destructible_v<EncodeJob>);

void set_message(EncodeJob* job, const char* text) { std::snprintf(job->message, sizeof job->message, "%s", text); }

// --- png ---

[[noreturn]] void on_png_error(png_structp png, png_const_charp text) {
  set_message(static_cast<EncodeJob*>(png_get_error_ptr(png)), text);
  png_longjmp(png, 1);
}

void on_png_warning(png_structp /*png*/, png_const_charp /*text*/) {}  // nothing the caller could act on

void on_png_write(png_structp png, png_bytep data, png_size_t size) {
  auto* job = static_cast<EncodeJob*>(png_get_io_ptr(png));
  if (std::fwrite(data, 1, size, job->file) != size) {
    job->write_errno = errno != 0 ? errno : EIO;
    png_error(png, "write failed");
  }
}

void on_png_flush(png_structp /*png*/) {}  // the file is flushed, and checked, when it is closed

bool encode_png(EncodeJob* job) {
  job->message[0] = '\0';
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, job, on_png_error, on_png_warning);
  if (png == nullptr) {
    set_message(job, "cannot allocate the encoder");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    set_message(job, "cannot allocate the encoder");
    return false;
  }
  // A libpng error from here on comes back here, with setjmp() returning 1. `png` and `info` are not
  // changed after this point, so they still hold their values then.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, job, on_png_write, on_png_flush);

  int colour = PNG_COLOR_TYPE_GRAY;
  int depth = 8;
  switch (job->format) {
    case PixelFormat::kGray16: depth = 16; break;
    case PixelFormat::kBgr8:
    case PixelFormat::kRgb8: colour = PNG_COLOR_TYPE_RGB; break;
    case PixelFormat::kBgra8: colour = PNG_COLOR_TYPE_RGB_ALPHA; break;
    default: break;  // gray8; unwritable() turned the others away
  }
  png_set_IHDR(png, info, static_cast<png_uint_32>(job->width), static_cast<png_uint_32>(job->height), depth,
               colour, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // Speed over size, the same choice as OpenCV's imwrite default (which this node used before): zlib
  // level 1, the "sub" filter only and zlib's run-length strategy. A camera frame then takes a fraction
  // of the time that libpng's defaults (level 6, every filter tried on every row) take, for files only a
  // few percent larger; with Z_RLE higher levels gain almost nothing anyway. A writer has to keep up
  // with the frame rate; anyone short of disk can recompress offline.
  png_set_compression_level(png, 1);
  png_set_compression_strategy(png, Z_RLE);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_write_info(png, info);
  if (job->format == PixelFormat::kBgr8 || job->format == PixelFormat::kBgra8) png_set_bgr(png);
  // PNG stores 16-bit samples big-endian.
  if (job->format == PixelFormat::kGray16 && std::endian::native == std::endian::little) png_set_swap(png);

  // Row by row straight from the image's buffer: no copy, and the padding at the end of a row is
  // never read.
  for (int y = 0; y < job->height; ++y) png_write_row(png, job->pixels + job->stride * static_cast<std::size_t>(y));
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

// --- jpg ---

struct JpegError {
  jpeg_error_mgr pub;  // first, so that libjpeg's jpeg_error_mgr* is also a JpegError*
  std::jmp_buf jump;
  EncodeJob* job;
};

// Kept out of the frame of the function that calls setjmp: libjpeg changes the struct after the
// setjmp, and automatic variables of that function changed after it are indeterminate after longjmp.
struct JpegState {
  jpeg_compress_struct cinfo;
  JpegError error;
};
static_assert(std::is_trivially_destructible_v<JpegState>);

// libjpeg's default error_exit prints the message and calls exit(); this one jumps back instead.
[[noreturn]] void on_jpeg_error(j_common_ptr cinfo) {
  const int err = errno;  // before anything else can change it
  auto* error = reinterpret_cast<JpegError*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, error->job->message);
  if (cinfo->err->msg_code == JERR_FILE_WRITE) error->job->write_errno = err != 0 ? err : EIO;
  std::longjmp(error->jump, 1);
}

void on_jpeg_message(j_common_ptr /*cinfo*/) {}  // warnings and traces: not printed

bool encode_jpeg_protected(EncodeJob* job, JpegState* state) {
  jpeg_compress_struct* cinfo = &state->cinfo;
  cinfo->err = jpeg_std_error(&state->error.pub);
  state->error.pub.error_exit = on_jpeg_error;
  state->error.pub.output_message = on_jpeg_message;
  state->error.job = job;
  // A libjpeg error from here on comes back here, with setjmp() returning 1.
  if (setjmp(state->error.jump)) {
    jpeg_destroy_compress(cinfo);  // safe on a half-made cinfo: the state was zeroed
    return false;
  }
  jpeg_create_compress(cinfo);
  jpeg_stdio_dest(cinfo, job->file);  // checks its writes, and flushes and checks the file at the end
  cinfo->image_width = static_cast<JDIMENSION>(job->width);
  cinfo->image_height = static_cast<JDIMENSION>(job->height);
  switch (job->format) {
    case PixelFormat::kBgr8:
      cinfo->input_components = 3;
      cinfo->in_color_space = JCS_EXT_BGR;
      break;
    case PixelFormat::kRgb8:
      cinfo->input_components = 3;
      cinfo->in_color_space = JCS_RGB;
      break;
    case PixelFormat::kBgra8:  // JPEG has no alpha: the fourth byte is skipped
      cinfo->input_components = 4;
      cinfo->in_color_space = JCS_EXT_BGRX;
      break;
    default:  // gray8; unwritable() turned the others away
      cinfo->input_components = 1;
      cinfo->in_color_space = JCS_GRAYSCALE;
      break;
  }
  jpeg_set_defaults(cinfo);
  jpeg_set_quality(cinfo, job->jpeg_quality, TRUE);
  jpeg_start_compress(cinfo, TRUE);
  while (cinfo->next_scanline < cinfo->image_height) {
    // libjpeg only reads the rows; JSAMPROW is not const for historical reasons.
    JSAMPROW row = const_cast<JSAMPROW>(job->pixels + job->stride * cinfo->next_scanline);
    jpeg_write_scanlines(cinfo, &row, 1);
  }
  jpeg_finish_compress(cinfo);
  jpeg_destroy_compress(cinfo);
  return true;
}

bool encode_jpeg(EncodeJob* job) {
  JpegState state{};
  return encode_jpeg_protected(job, &state);
}

// ---------------------------------------------------------------------------------------------------

/// A hidden temporary file beside the target (".frame_000042.png.<pid>-<n>.tmp"), renamed over the
/// target when complete and removed otherwise. The file is made with mode 0666 less the umask, as any
/// other new file would be.
class TempFile {
 public:
  TempFile() = default;
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (file_ != nullptr) std::fclose(file_);
    if (!path_.empty()) ::unlink(path_.c_str());
  }

  /// Creates the file; 0 or the errno.
  int open(const fs::path& target) {
    static std::atomic<unsigned> counter{0};
    const std::string stem =
        (target.parent_path() / ("." + target.filename().string() + "." + std::to_string(::getpid()) + "-")).string();
    int fd = -1;
    for (int attempt = 0; fd < 0 && attempt < 100; ++attempt) {
      path_ = stem + std::to_string(counter.fetch_add(1, std::memory_order_relaxed)) + ".tmp";
      fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd < 0 && errno != EEXIST) break;  // a leftover of a crashed run: try the next name
    }
    if (fd < 0) {
      const int err = errno;
      path_.clear();  // nothing was created
      return err;
    }
    file_ = ::fdopen(fd, "wb");
    if (file_ == nullptr) {
      const int err = errno;
      ::close(fd);
      return err;  // the destructor removes the file
    }
    return 0;
  }
  [[nodiscard]] std::FILE* get() const { return file_; }
  /// Flushes and closes the file; 0 or the errno. A full disk (or a failing network file system) may
  /// only show here.
  int close() {
    std::FILE* f = file_;
    file_ = nullptr;
    return std::fclose(f) == 0 ? 0 : (errno != 0 ? errno : EIO);
  }
  /// Renames the closed file to `target`, replacing any file of that name; 0 or the errno. Not
  /// fsync()ed: readers see a whole file or none, but a power cut may still lose the latest frames.
  int rename_to(const fs::path& target) {
    if (::rename(path_.c_str(), target.c_str()) != 0) return errno;
    path_.clear();
    return 0;
  }

 private:
  std::string path_;  ///< "" once renamed (or if never created)
  std::FILE* file_ = nullptr;
};

}  // namespace

void ImageWriter::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  const std::filesystem::path& folder = params_.folder.value;
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (!ec && !std::filesystem::is_directory(folder, ec)) ec = std::make_error_code(std::errc::not_a_directory);
  if (ec) cfg.fail("folder", "cannot create folder '" + folder.string() + "': " + ec.message());
  jpg_ = params_.format == "jpg";
}

Status ImageWriter::process(Context& ctx) {
  const Packet& packet = ctx.packet(kImage);
  if (packet.sequence() % static_cast<std::uint64_t>(params_.every) != 0) return Status::ok();
  const Image& image = packet.get<Image>();
  const std::filesystem::path file = file_for(packet.sequence());
  const auto fail = [&](const std::string& why) {
    return Status::error("cannot write '" + file.string() + "': " + why);
  };

  if (const std::string why = unwritable(image, jpg_); !why.empty()) return fail(why);

  TempFile temp;
  if (const int err = temp.open(file); err != 0)
    return fail("cannot create a file in '" + file.parent_path().string() + "': " + errno_message(err));

  EncodeJob job{};
  job.file = temp.get();
  job.pixels = image.data();
  job.stride = image.stride;
  job.width = image.width;
  job.height = image.height;
  job.format = image.format;
  job.jpeg_quality = params_.jpeg_quality;
  if (!(jpg_ ? encode_jpeg(&job) : encode_png(&job))) {
    if (job.write_errno != 0) return fail("write failed: " + errno_message(job.write_errno));
    return fail(std::string(jpg_ ? "libjpeg: " : "libpng: ") + job.message);
  }
  if (const int err = temp.close(); err != 0) return fail("write failed: " + errno_message(err));
  if (const int err = temp.rename_to(file); err != 0) return fail("cannot rename the finished file: " + errno_message(err));
  return Status::ok();
}

std::filesystem::path ImageWriter::file_for(std::uint64_t sequence) const {
  char number[24];
  std::snprintf(number, sizeof number, "%06llu", static_cast<unsigned long long>(sequence));
  return params_.folder.value / (params_.prefix + number + "." + params_.format);
}

}  // namespace pipekit::core
