#pragma once
// The grasping experiment's figures, drawn with OpenCV: success by region (the table from above, the
// regions shaded by their success rate, every trial's placement as a dot) and success by object (a bar
// chart, ours beside the paper's Table 5).

#include <filesystem>

#include "grasp_report.hpp"

namespace pipekit::experiments {

/// Sizes of the figures [px].
inline constexpr int kRegionsFigureWidth = 1200, kRegionsFigureHeight = 900;
inline constexpr int kObjectsFigureWidth = 1200, kObjectsFigureHeight = 640;

/// The table from above in the base frame {0} (x to the right, y up, equal scales, 0.1 m grid): each
/// region of `in.regions` shaded red ... yellow ... green by its success rate (grey without trials)
/// with its number, rate and count written in it; every trial's placement as a dot (green success,
/// red failed, orange skipped, grey not detected); the robot base's origin and axes; a legend.
/// Throws std::runtime_error naming the file when it cannot be written.
void write_regions_png(const std::filesystem::path& file, const GraspReportInput& in);

/// One bar per object (the classes with trials, and objects 1 ... 20 when the objects are the
/// paper's): our success rate with its 95 % interval as a whisker, the paper's rate as a marker,
/// y from 0 to 100 % with labelled ticks, the object's number and label below, a legend.
/// Throws std::runtime_error naming the file when it cannot be written.
void write_objects_png(const std::filesystem::path& file, const GraspReportInput& in);

}  // namespace pipekit::experiments
