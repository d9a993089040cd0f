#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "pipekit_dataset/split.hpp"
#include "test_util.hpp"

namespace pipekit::dataset::test {
namespace {

using testing::NodeHarness;

std::vector<std::string> scene_names(int n) {
  std::vector<std::string> v;
  for (int i = 0; i < n; ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "%06d", i);
    v.emplace_back(name);
  }
  return v;
}

TEST(Split, PutsSeventyPercentOfTheOriginalsInTrainingExactlyToRounding) {
  for (const int n : {1, 2, 10, 449, 1000}) {
    const std::map<std::string, bool> split = split_groups(scene_names(n), 0.7, 1);
    ASSERT_EQ(split.size(), static_cast<std::size_t>(n));
    const auto train = std::count_if(split.begin(), split.end(), [](const auto& kv) { return kv.second; });
    EXPECT_EQ(train, std::llround(0.7 * n)) << n << " originals";
  }
  // The paper's 449: 314 training, 135 validation.
  const std::map<std::string, bool> split = split_groups(scene_names(449), 0.7, 1);
  EXPECT_EQ(std::count_if(split.begin(), split.end(), [](const auto& kv) { return kv.second; }), 314);
}

TEST(Split, IsReproducibleSeededAndIndependentOfOrder) {
  std::vector<std::string> names = scene_names(100);
  const auto a = split_groups(names, 0.7, 5);
  std::mt19937 rng(3);
  std::shuffle(names.begin(), names.end(), rng);
  names.insert(names.end(), names.begin(), names.begin() + 10);  // duplicates count once
  EXPECT_EQ(split_groups(names, 0.7, 5), a);
  EXPECT_NE(split_groups(names, 0.7, 6), a);
}

TEST(Split, GroupsAugmentedCopiesWithTheirOriginal) {
  const std::regex suffix(kAugmentSuffixPattern);
  for (const std::string s : {"", "_noise", "_blur", "_r+10", "_r+10_noise", "_r+10_blur", "_r-10", "_r-10_noise",
                              "_r-7.5_blur"})
    EXPECT_EQ(group_of("000123" + s, suffix), "000123") << s;
  EXPECT_EQ(group_of("cell_a_noise", suffix), "cell_a");
  // A name that is nothing but a suffix keeps its name.
  EXPECT_EQ(group_of("_noise", suffix), "_noise");
}

TEST(Split, TheWriterNeverSplitsTheCopiesOfAnOriginal) {
  ScratchDir dir;
  {
    NodeHarness h("voc_writer", "{folder: '" + dir.path().string() + "', seed: 2, progress: off}");
    std::int64_t t = 0;
    const std::vector<std::string> suffixes = {"", "_noise", "_blur", "_r+10", "_r+10_noise", "_r+10_blur",
                                               "_r-10", "_r-10_noise", "_r-10_blur"};
    for (const std::string& scene : scene_names(20))
      for (const std::string& s : suffixes)
        h.push("annotated", sample(scene + s, solid(16, 12, cv::Scalar::all(90)), {detection(1, "can", {2, 2, 9, 9})}),
               Timestamp(t++));
    ::testing::internal::CaptureStderr();
    const Status st = h.run();
    ::testing::internal::GetCapturedStderr();
    ASSERT_TRUE(ran_ok(st));
  }
  const fs::path main = dir.path() / "ImageSets" / "Main";
  const std::regex suffix(kAugmentSuffixPattern);
  std::map<std::string, std::set<std::string>> sides;  // original -> sets it appears in
  std::size_t train_images = 0;
  for (const std::string set : {"train", "val"})
    for (const std::string& name : read_lines(main / (set + ".txt"))) {
      sides[group_of(name, suffix)].insert(set);
      train_images += set == "train" ? 1 : 0;
    }
  ASSERT_EQ(sides.size(), 20U);
  for (const auto& [original, sets] : sides) EXPECT_EQ(sets.size(), 1U) << original << " is on both sides";
  EXPECT_EQ(train_images, 14U * 9U);
  EXPECT_EQ(read_lines(main / "val.txt").size(), 6U * 9U);
}

}  // namespace
}  // namespace pipekit::dataset::test
