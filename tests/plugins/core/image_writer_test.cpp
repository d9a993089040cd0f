#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <random>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <system_error>
#include <utility>

#include "harness_util.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/image.hpp"

namespace pipekit::core::test {
using namespace pipekit::test_support;
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::NodeHarness;

/// An image whose rows are `padding` bytes longer than its pixels, with a pattern that differs in
/// every channel; the padding holds a value the pattern never takes at the row start, so a writer
/// that ignored the stride would be caught.
Image patterned(int w, int h, PixelFormat f, std::size_t padding = 6) {
  Image im;
  im.width = w;
  im.height = h;
  im.format = f;
  const std::size_t row_bytes = static_cast<std::size_t>(w) * bytes_per_pixel(f);
  im.stride = row_bytes + padding;
  im.buffer = std::make_shared<std::uint8_t[]>(im.stride * static_cast<std::size_t>(h));
  for (int y = 0; y < h; ++y) {
    std::uint8_t* row = im.mutable_row(y);
    for (std::size_t i = 0; i < row_bytes; ++i) row[i] = static_cast<std::uint8_t>((y * 31 + i * 7) % 251);
    std::memset(row + row_bytes, 0xFF, padding);
  }
  return im;
}

/// A smooth bgr8 picture, which jpg reproduces closely.
Image gradient(int w, int h) {
  Image im = Image::allocate(w, h, PixelFormat::kBgr8);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* px = im.mutable_row(y) + static_cast<std::size_t>(x) * 3;
      px[0] = static_cast<std::uint8_t>(x * 255 / (w - 1));
      px[1] = static_cast<std::uint8_t>(y * 255 / (h - 1));
      px[2] = 128;
    }
  return im;
}

/// A smooth picture in any 8-bit format, every channel a different gradient (gray8: the first one).
Image gradient(int w, int h, PixelFormat f) {
  Image im = Image::allocate(w, h, f);
  const std::size_t bpp = bytes_per_pixel(f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* px = im.mutable_row(y) + static_cast<std::size_t>(x) * bpp;
      const std::array<int, 4> channels = {x * 255 / (w - 1), y * 255 / (h - 1), 200 - x * 150 / (w - 1), 77};
      for (std::size_t c = 0; c < bpp; ++c) px[c] = static_cast<std::uint8_t>(channels[c]);
    }
  return im;
}

/// Random bytes, which no encoder can shrink much: a big file from a small image.
Image noise(int w, int h, PixelFormat f) {
  Image im = Image::allocate(w, h, f);
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> byte(0, 255);
  for (std::size_t i = 0; i < im.size_bytes(); ++i) im.mutable_data()[i] = static_cast<std::uint8_t>(byte(rng));
  return im;
}

/// The number of entries in `dir` (a failed write must leave no temporary file behind).
std::ptrdiff_t entries(const fs::path& dir) { return std::distance(fs::directory_iterator(dir), fs::directory_iterator()); }

/// Checks that `read` (as cv::imread returned it) holds exactly the pixels of `written`; rgb8 is
/// stored as colour, so it comes back in OpenCV's bgr order.
void expect_same_pixels(const Image& written, const cv::Mat& read) {
  ASSERT_FALSE(read.empty());
  ASSERT_EQ(read.cols, written.width);
  ASSERT_EQ(read.rows, written.height);
  const std::size_t bpp = bytes_per_pixel(written.format);
  ASSERT_EQ(read.elemSize(), bpp);
  const bool swap_red_blue = written.format == PixelFormat::kRgb8;
  for (int y = 0; y < written.height; ++y) {
    const std::uint8_t* want = written.row(y);
    const std::uint8_t* got = read.ptr<std::uint8_t>(y);
    for (int x = 0; x < written.width; ++x)
      for (std::size_t c = 0; c < bpp; ++c) {
        const std::size_t wc = swap_red_blue ? 2 - c : c;
        ASSERT_EQ(got[x * bpp + c], want[x * bpp + wc]) << "x " << x << " y " << y << " channel " << c;
      }
  }
}

class ImageWriter : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "pipekit_image_writer_XXXXXX").string();
    ASSERT_NE(mkdtemp(tmpl.data()), nullptr) << std::strerror(errno);
    dir_ = tmpl;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  /// The node's YAML, writing into `folder` (the test's own folder by default).
  [[nodiscard]] std::string yaml(const std::string& extra = "", const fs::path& folder = {}) const {
    const fs::path f = folder.empty() ? dir_ : folder;
    return "{folder: \"" + f.string() + "\"" + (extra.empty() ? "" : ", " + extra) + "}";
  }
  /// Runs the writer on one image sent as packet `sequence`.
  static Status write(const std::string& node_yaml, Image im, std::uint64_t sequence = 0) {
    NodeHarness h("image_writer", node_yaml);
    h.push("image", Packet::make<Image>(Timestamp(0), sequence, std::move(im)));
    return h.run();
  }

  fs::path dir_;
};

TEST_F(ImageWriter, NamesFilesAfterThePacketSequence) {
  NodeHarness h("image_writer", yaml());
  h.push("image", Packet::make<Image>(Timestamp(0), 7, gradient(16, 8)));
  h.push("image", Packet::make<Image>(Timestamp(1), 1234567, gradient(16, 8)));
  ASSERT_TRUE(ran_ok(h.run()));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "frame_000007.png"));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "frame_1234567.png"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 2);
}

TEST_F(ImageWriter, EveryNthKeepsOnlyThoseSequenceNumbers) {
  NodeHarness h("image_writer", yaml("every: 15"));
  for (std::uint64_t seq = 0; seq < 40; ++seq) h.push("image", Packet::make<Image>(Timestamp(seq), seq, gradient(16, 8)));
  ASSERT_TRUE(ran_ok(h.run()));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "frame_000000.png"));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "frame_000015.png"));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "frame_000030.png"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 3);
}

TEST_F(ImageWriter, PngKeepsEveryPixelOfEveryFormat) {
  for (const PixelFormat f :
       {PixelFormat::kGray8, PixelFormat::kGray16, PixelFormat::kBgr8, PixelFormat::kRgb8, PixelFormat::kBgra8}) {
    SCOPED_TRACE(pixel_format_name(f));
    const Image im = patterned(37, 23, f);
    ASSERT_TRUE(ran_ok(write(yaml(std::string("prefix: ") + pixel_format_name(f) + "_"), im)));
    const fs::path file = dir_ / (std::string(pixel_format_name(f)) + "_000000.png");
    expect_same_pixels(im, cv::imread(file.string(), cv::IMREAD_UNCHANGED));
  }
}

TEST_F(ImageWriter, WritesJpgsCloseToTheOriginal) {
  const Image im = gradient(64, 48);
  ASSERT_TRUE(ran_ok(write(yaml("format: jpg, jpeg_quality: 95"), im)));
  const cv::Mat read = cv::imread((dir_ / "frame_000000.jpg").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(read.empty());
  ASSERT_EQ(read.cols, 64);
  ASSERT_EQ(read.rows, 48);
  const cv::Mat original(im.height, im.width, CV_8UC3, const_cast<std::uint8_t*>(im.data()), im.stride);
  // Quality 95 on a smooth gradient: well under 2 grey levels per channel on average.
  const double mean_abs_error = cv::norm(original, read, cv::NORM_L1) / static_cast<double>(original.total() * 3);
  EXPECT_LT(mean_abs_error, 2.0);
}

TEST_F(ImageWriter, JpgKeepsGrayAsGrayAndDropsTheAlpha) {
  ASSERT_TRUE(ran_ok(write(yaml("format: jpg, prefix: gray_"), patterned(16, 8, PixelFormat::kGray8))));
  ASSERT_TRUE(ran_ok(write(yaml("format: jpg, prefix: bgra_"), patterned(16, 8, PixelFormat::kBgra8))));
  const cv::Mat gray = cv::imread((dir_ / "gray_000000.jpg").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat bgra = cv::imread((dir_ / "bgra_000000.jpg").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(gray.channels(), 1);
  EXPECT_EQ(bgra.channels(), 3);
  EXPECT_EQ(bgra.cols, 16);
  EXPECT_EQ(bgra.rows, 8);
}

TEST_F(ImageWriter, JpgKeepsTheColourOrderOfEveryFormat) {
  for (const PixelFormat f : {PixelFormat::kGray8, PixelFormat::kBgr8, PixelFormat::kRgb8, PixelFormat::kBgra8}) {
    SCOPED_TRACE(pixel_format_name(f));
    const Image im = gradient(64, 48, f);
    ASSERT_TRUE(ran_ok(write(yaml(std::string("format: jpg, prefix: ") + pixel_format_name(f) + "_"), im)));
    const cv::Mat read =
        cv::imread((dir_ / (std::string(pixel_format_name(f)) + "_000000.jpg")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(read.empty());
    ASSERT_EQ(read.cols, im.width);
    ASSERT_EQ(read.rows, im.height);
    const int colours = f == PixelFormat::kGray8 ? 1 : 3;
    ASSERT_EQ(read.channels(), colours);
    const std::size_t bpp = bytes_per_pixel(f);
    // Read back in OpenCV's bgr order: channel c of the file is channel c of a bgr8/bgra8 image and
    // channel 2 - c of an rgb8 one. A swapped red and blue would be off by ~100 grey levels.
    for (int c = 0; c < colours; ++c) {
      const std::size_t wc = f == PixelFormat::kRgb8 ? 2 - c : c;
      double error = 0;
      for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x)
          error += std::abs(int{read.ptr<std::uint8_t>(y)[x * colours + c]} - int{im.row(y)[x * bpp + wc]});
      EXPECT_LT(error / (im.width * im.height), 3.0) << "channel " << c;
    }
  }
}

TEST_F(ImageWriter, UsesTheJpegQuality) {
  const Image im = noise(64, 64, PixelFormat::kBgr8);
  ASSERT_TRUE(ran_ok(write(yaml("format: jpg, jpeg_quality: 10, prefix: low_"), im)));
  ASSERT_TRUE(ran_ok(write(yaml("format: jpg, jpeg_quality: 100, prefix: high_"), im)));
  EXPECT_LT(fs::file_size(dir_ / "low_000000.jpg") * 3, fs::file_size(dir_ / "high_000000.jpg"));
}

TEST_F(ImageWriter, ReplacesAnExistingFileAndLeavesOnlyTheFile) {
  ASSERT_TRUE(ran_ok(write(yaml(), patterned(8, 8, PixelFormat::kGray8))));
  const Image second = patterned(12, 10, PixelFormat::kBgr8);
  ASSERT_TRUE(ran_ok(write(yaml(), second)));
  expect_same_pixels(second, cv::imread((dir_ / "frame_000000.png").string(), cv::IMREAD_UNCHANGED));
  EXPECT_EQ(entries(dir_), 1);
}

TEST_F(ImageWriter, GivesFilesTheUsualPermissions) {
  // Written under a temporary name first, but with the mode (0666 less the umask) any new file gets.
  ASSERT_TRUE(ran_ok(write(yaml(), gradient(8, 8))));
  std::ofstream(dir_ / "reference") << "x";
  EXPECT_EQ(fs::status(dir_ / "frame_000000.png").permissions(), fs::status(dir_ / "reference").permissions());
}

TEST_F(ImageWriter, UsesThePrefixAndTheFormatsExtension) {
  ASSERT_TRUE(ran_ok(write(yaml("prefix: img_, format: jpg"), gradient(8, 8), 42)));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "img_000042.jpg"));
}

TEST_F(ImageWriter, CreatesMissingFolders) {
  const fs::path nested = dir_ / "a" / "b" / "c";
  ASSERT_TRUE(ran_ok(write(yaml("", nested), gradient(8, 8))));
  EXPECT_TRUE(fs::is_regular_file(nested / "frame_000000.png"));
}

TEST_F(ImageWriter, ReportsAFolderThatCannotBeCreated) {
  const fs::path blocker = dir_ / "blocker";
  std::ofstream(blocker) << "a file, not a folder";
  const fs::path folder = blocker / "frames";
  const Status s = write(yaml("", folder), gradient(8, 8));
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("cannot create folder '" + folder.string() + "': "));
}

TEST_F(ImageWriter, RefusesGray16AsJpgNamingTheFile) {
  const Status s = write(yaml("format: jpg"), patterned(8, 8, PixelFormat::kGray16));
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr((dir_ / "frame_000000.jpg").string()));
  EXPECT_THAT(s.message(), HasSubstr("gray16 images cannot be written as jpg"));
  EXPECT_FALSE(fs::exists(dir_ / "frame_000000.jpg"));
}

TEST_F(ImageWriter, RefusesFloat32Images) {
  const Status s = write(yaml(), Image::allocate(8, 8, PixelFormat::kFloat32));
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("float32 images cannot be written"));
}

TEST_F(ImageWriter, ReportsAFailedWriteNamingTheFile) {
  // The prefix points into a folder that does not exist, so the encoder cannot open the file.
  const Status s = write(yaml("prefix: missing/frame_"), gradient(8, 8));
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("cannot write '" + (dir_ / "missing" / "frame_000000.png").string() + "'"));
}

TEST_F(ImageWriter, ReportsAFolderItMayNotWriteIn) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes into read-only folders; see ReportsAFolderNoFileCanBeMadeIn";
  // The folder exists, so configure() accepts it; the write is what fails.
  const fs::path folder = dir_ / "read_only";
  fs::create_directory(folder);
  fs::permissions(folder, fs::perms::owner_read | fs::perms::owner_exec);
  const Status s = write(yaml("", folder), gradient(8, 8));
  fs::permissions(folder, fs::perms::owner_all);
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("cannot write '" + (folder / "frame_000000.png").string() + "'"));
  EXPECT_THAT(s.message(), HasSubstr("Permission denied"));
  EXPECT_EQ(entries(folder), 0);
}

TEST_F(ImageWriter, ReportsAFolderNoFileCanBeMadeIn) {
  // Nobody, root included, can create a file in /proc.
  for (const char* format : {"png", "jpg"}) {
    SCOPED_TRACE(format);
    const Status s = write(yaml(std::string("format: ") + format, "/proc"), gradient(8, 8));
    ASSERT_TRUE(s.is_error());
    EXPECT_THAT(s.message(), HasSubstr(std::string("cannot write '/proc/frame_000000.") + format + "': "));
  }
}

/// While alive, files may not grow beyond `bytes`: a write past that fails with EFBIG, as one on a full
/// disk would with ENOSPC, even for root. (SIGXFSZ, which would kill the process, is ignored.)
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit = saved_;
    limit.rlim_cur = std::min(bytes, saved_.rlim_max);
    setrlimit(RLIMIT_FSIZE, &limit);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, old_handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit saved_{};
  void (*old_handler_)(int) = SIG_DFL;
};

TEST_F(ImageWriter, ReportsAWriteThatFailsMidFileAndLeavesNothing) {
  // ~750 KB of noise, in either format far more than the 64 KB the files may hold.
  const Image im = noise(512, 512, PixelFormat::kBgr8);
  for (const char* format : {"png", "jpg"}) {
    SCOPED_TRACE(format);
    Status s;
    {
      const FileSizeLimit limit(64 * 1024);
      s = write(yaml(std::string("format: ") + format), im);
    }
    ASSERT_TRUE(s.is_error());
    EXPECT_THAT(s.message(), HasSubstr("cannot write '" + (dir_ / "frame_000000.").string() + format + "': "));
    EXPECT_THAT(s.message(), HasSubstr("write failed: File too large"));
    EXPECT_EQ(entries(dir_), 0);
  }
}

TEST_F(ImageWriter, TurnsAnEncoderErrorIntoAnErrorNamingTheFile) {
  // libpng refuses rows wider than 1,000,000 pixels, libjpeg images wider than 65,500: each reports
  // it with a longjmp, which must come back as an error, not a crash (nor libjpeg's exit()).
  const Status png = write(yaml(), Image::allocate(1'000'001, 1, PixelFormat::kGray8));
  ASSERT_TRUE(png.is_error());
  EXPECT_THAT(png.message(), HasSubstr("cannot write '" + (dir_ / "frame_000000.png").string() + "': libpng: "));
  const Status jpg = write(yaml("format: jpg"), Image::allocate(70'000, 1, PixelFormat::kGray8));
  ASSERT_TRUE(jpg.is_error());
  EXPECT_THAT(jpg.message(), HasSubstr("cannot write '" + (dir_ / "frame_000000.jpg").string() + "': libjpeg: "));
  EXPECT_THAT(jpg.message(), HasSubstr("65500"));
  EXPECT_EQ(entries(dir_), 0);
}

TEST_F(ImageWriter, RequiresAFolderAndAKnownFormat) {
  EXPECT_THAT(configure_error("image_writer", "{}"), HasSubstr("folder"));
  EXPECT_THAT(configure_error("image_writer", yaml("format: bmp")), HasSubstr("format"));
  EXPECT_THAT(configure_error("image_writer", yaml("jpeg_quality: 101")), HasSubstr("jpeg_quality"));
}

}  // namespace
}  // namespace pipekit::core::test
