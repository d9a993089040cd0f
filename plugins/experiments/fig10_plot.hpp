#pragma once
// The paper's Fig. 10, drawn with OpenCV: the table seen from above with the true positions (+) and
// each trial's measured position (x), coloured by position, and each position enlarged below.

#include <filesystem>
#include <string>
#include <vector>

#include "localisation_report.hpp"

namespace pipekit::experiments {

/// Draws the figure of `in.trials` (their mean positions) and writes it as PNG; throws
/// std::runtime_error naming the file when it cannot be written.
void write_fig10_png(const std::filesystem::path& file, const ReportInput& in);

}  // namespace pipekit::experiments
