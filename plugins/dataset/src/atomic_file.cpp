#include "pipekit_dataset/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <system_error>

namespace pipekit::dataset {
namespace {

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

}  // namespace

std::string write_file_atomically(const std::filesystem::path& target, std::string_view bytes) {
  return write_file_atomically(target, reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
}

std::string write_file_atomically(const std::filesystem::path& target, const unsigned char* data, std::size_t size) {
  static std::atomic<unsigned> counter{0};
  const std::string stem =
      (target.parent_path() / ("." + target.filename().string() + "." + std::to_string(::getpid()) + "-")).string();
  std::string temp;
  int fd = -1;
  for (int attempt = 0; fd < 0 && attempt < 100; ++attempt) {
    temp = stem + std::to_string(counter.fetch_add(1, std::memory_order_relaxed)) + ".tmp";
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;  // EEXIST: a leftover of a crashed run; try the next name
  }
  if (fd < 0)
    return "cannot create a file in '" + target.parent_path().string() + "': " + errno_text(errno);
  std::size_t written = 0;
  int err = 0;
  while (written < size) {
    const ssize_t n = ::write(fd, data + written, size - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      err = errno;
      break;
    }
    written += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err == 0 && ::rename(temp.c_str(), target.c_str()) != 0) {
    err = errno;
    ::unlink(temp.c_str());
    return "cannot write '" + target.string() + "': cannot rename the finished file: " + errno_text(err);
  }
  if (err != 0) {
    ::unlink(temp.c_str());
    return "cannot write '" + target.string() + "': " + errno_text(err);
  }
  return {};
}

}  // namespace pipekit::dataset
