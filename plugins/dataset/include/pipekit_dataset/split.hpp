#pragma once
// The train/validation split, by original scene.
//
// The nine augmented copies of a photograph are near-duplicates: put some in training and others in
// validation and the validation score measures memory, not generalisation. So images are grouped by
// their original (the name with augment's suffix removed) and whole groups are assigned.
//
// The assignment is seeded and does not depend on the order images arrive in: every group gets a
// hash of (seed, group name); groups sorted by that hash, the first round(train_fraction * groups)
// are training, the rest validation. The fraction of groups is therefore exact to rounding, and a
// group keeps its side when other groups are added or removed, as long as the ranks allow.

#include <cstdint>
#include <map>
#include <regex>
#include <string>
#include <vector>

namespace pipekit::dataset {

/// The default `group_suffix` of voc_writer: what augment appends to an original's name.
inline constexpr const char* kAugmentSuffixPattern = "(_r[+-][0-9]+(\\.[0-9]+)?)?(_noise|_blur)?$";

/// The group (original) of an image name: the name with the first match of `suffix` removed (the
/// pattern should be anchored at the end); the name itself when nothing matches or all of it would go.
[[nodiscard]] std::string group_of(const std::string& name, const std::regex& suffix);

/// Which groups are training (true) and which validation (false). `groups` in any order, duplicates
/// ignored.
[[nodiscard]] std::map<std::string, bool> split_groups(const std::vector<std::string>& groups, double train_fraction,
                                                       std::uint64_t seed);

}  // namespace pipekit::dataset
