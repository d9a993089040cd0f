#pragma once
// Files that appear whole or not at all: written under a hidden temporary name in the target's
// folder (".<name>.<pid>-<n>.tmp"), closed, checked, then renamed over the target. A failed write
// leaves nothing behind.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace pipekit::dataset {

/// Writes `bytes` to `target`; "" on success, else why not (naming the file).
[[nodiscard]] std::string write_file_atomically(const std::filesystem::path& target, std::string_view bytes);
[[nodiscard]] std::string write_file_atomically(const std::filesystem::path& target, const unsigned char* data,
                                                std::size_t size);

}  // namespace pipekit::dataset
