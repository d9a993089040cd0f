#include "pipekit_dataset/split.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "pipekit_dataset/augmentation.hpp"

namespace pipekit::dataset {

std::string group_of(const std::string& name, const std::regex& suffix) {
  std::smatch m;
  if (!std::regex_search(name, m, suffix) || m.length(0) == 0) return name;
  const auto cut = static_cast<std::size_t>(m.position(0));
  if (cut == 0) return name;
  return name.substr(0, cut);
}

std::map<std::string, bool> split_groups(const std::vector<std::string>& groups, double train_fraction,
                                         std::uint64_t seed) {
  const std::set<std::string> unique(groups.begin(), groups.end());
  std::vector<std::pair<std::uint64_t, const std::string*>> ranked;
  ranked.reserve(unique.size());
  for (const std::string& g : unique) ranked.emplace_back(hash64(g, seed), &g);
  std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : *a.second < *b.second;
  });
  const auto n_train = static_cast<std::size_t>(std::llround(train_fraction * static_cast<double>(ranked.size())));
  std::map<std::string, bool> out;
  for (std::size_t i = 0; i < ranked.size(); ++i) out.emplace(*ranked[i].second, i < n_train);
  return out;
}

}  // namespace pipekit::dataset
