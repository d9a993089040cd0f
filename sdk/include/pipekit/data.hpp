#pragma once
// Where a node finds the project's shared data (configs/robots/..., configs/cameras/..., models/...)
// when the pipeline does not name a file: a default that works in the build tree and after install.
//
//   const std::filesystem::path robot = pipekit::find_data_file("configs/robots/epson_c4_a901s.yaml");
//   if (robot.empty()) cfg.fail("robot", "no default robot model found in " + pipekit::data_dirs_text());

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "pipekit/export.hpp"

namespace pipekit {

/// The folders searched, in order: each folder of $PIPEKIT_DATA_PATH (colon-separated); the install's
/// share/pipekit (found beside the lib/ folder holding libpipekit.so); the source tree of the build
/// that made libpipekit.so, when it still exists. Folders that do not exist are left out.
[[nodiscard]] PIPEKIT_EXPORT std::vector<std::filesystem::path> data_dirs();

/// The first dir/relative that exists, or an empty path.
[[nodiscard]] PIPEKIT_EXPORT std::filesystem::path find_data_file(std::string_view relative);

/// data_dirs() as one line for messages: "'/a', '/b'" or "(none)".
[[nodiscard]] PIPEKIT_EXPORT std::string data_dirs_text();

}  // namespace pipekit
