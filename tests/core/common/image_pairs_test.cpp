// Stereo pairs as files: the three layouts of common/image_pairs.h (prefixes, two folders,
// endings), what is left without a partner, and the bad arguments.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "common/image_pairs.h"
#include "../../support/temp_dir.h"

namespace rovis {
namespace {

namespace fs = std::filesystem;

void touch(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "x";  // only the names matter here
}

std::vector<std::string> names(const ImagePairListing& l) {
  std::vector<std::string> n;
  for (const auto& p : l.pairs) n.push_back(p.name);
  return n;
}

TEST(ImagePairs, OneFolderWithPrefixes) {
  const test::TempDir t("pairs");
  for (const char* f : {"left02.png", "right02.png", "left01.jpg", "right01.jpg", "left03.png", "notes.txt"})
    touch(t.path() / f);
  const ImagePairListing l = listImagePairs(t.path().string(), "left", "right");
  EXPECT_EQ(l.layout, ImagePairListing::Layout::kPrefixes);
  EXPECT_EQ(names(l), (std::vector<std::string>{"01.jpg", "02.png"}));
  EXPECT_EQ(l.pairs[0].left, (t.path() / "left01.jpg").string());
  EXPECT_EQ(l.pairs[0].right, (t.path() / "right01.jpg").string());
  EXPECT_EQ(l.unmatched, (std::vector<std::string>{"left03.png"}));
}

TEST(ImagePairs, TwoFoldersMatchedByNameWithOrWithoutTheirPrefix) {
  const test::TempDir t("pairs");
  // MATLAB's and many rigs' layout: left/ and right/ with the same file names.
  for (const char* f : {"Left/0001.png", "Right/0001.png", "Left/0002.png", "Right/0002.png", "Right/0003.png"})
    touch(t.path() / f);
  ImagePairListing l = listImagePairs(t.path().string(), "left", "right");
  EXPECT_EQ(l.layout, ImagePairListing::Layout::kTwoFolders);
  EXPECT_EQ(names(l), (std::vector<std::string>{"0001.png", "0002.png"}));
  EXPECT_EQ(l.pairs[1].left, (t.path() / "Left" / "0002.png").string());
  EXPECT_EQ(l.pairs[1].right, (t.path() / "Right" / "0002.png").string());
  EXPECT_EQ(l.unmatched, (std::vector<std::string>{"Right/0003.png"}));

  const test::TempDir u("pairs");
  for (const char* f : {"cam0/cam0_17.png", "cam1/cam1_17.png"}) touch(u.path() / f);
  l = listImagePairs(u.path().string(), "cam0", "cam1");
  EXPECT_EQ(names(l), (std::vector<std::string>{"_17.png"}));
  // Files of the one-folder layout come first: the folders are not looked into.
  touch(u.path() / "cam0_01.png");
  touch(u.path() / "cam1_01.png");
  l = listImagePairs(u.path().string(), "cam0", "cam1");
  EXPECT_EQ(l.layout, ImagePairListing::Layout::kPrefixes);
  EXPECT_EQ(names(l), (std::vector<std::string>{"_01.png"}));
}

TEST(ImagePairs, NamesThatEndWithTheSides) {
  const test::TempDir t("pairs");
  for (const char* f : {"01_left.png", "01_right.png", "02_LEFT.png", "02_RIGHT.png", "03_left.png", "left.txt"})
    touch(t.path() / f);
  const ImagePairListing l = listImagePairs(t.path().string(), "left", "right");
  EXPECT_EQ(l.layout, ImagePairListing::Layout::kSuffixes);
  EXPECT_EQ(names(l), (std::vector<std::string>{"01_.png", "02_.png"}));
  EXPECT_EQ(l.pairs[1].right, (t.path() / "02_RIGHT.png").string());
  EXPECT_EQ(l.unmatched, (std::vector<std::string>{"03_left.png"}));
  // With "L" and "R": "frame_L.png" and "frame_R.png".
  const test::TempDir u("pairs");
  for (const char* f : {"frame_L.png", "frame_R.png"}) touch(u.path() / f);
  EXPECT_EQ(names(listImagePairs(u.path().string(), "L", "R")), (std::vector<std::string>{"frame_.png"}));
}

TEST(ImagePairs, BadFoldersAndPrefixes) {
  const test::TempDir t("pairs");
  auto code = [](const auto& f) {
    try {
      f();
    } catch (const Error& e) {
      return e.code();
    }
    return ErrorCode::kDevice;
  };
  EXPECT_EQ(code([&] { listImagePairs((t.path() / "none").string(), "left", "right"); }), ErrorCode::kFileNotFound);
  EXPECT_EQ(code([&] { listImagePairs(t.path().string(), "left", "LEFT"); }), ErrorCode::kBadArgument);
  EXPECT_EQ(code([&] { listImagePairs(t.path().string(), "", "right"); }), ErrorCode::kBadArgument);
  // An empty folder, or one folder of the two: no pairs, no error (the callers say so).
  EXPECT_TRUE(listImagePairs(t.path().string(), "left", "right").pairs.empty());
  touch(t.path() / "left" / "01.png");
  const ImagePairListing l = listImagePairs(t.path().string(), "left", "right");
  EXPECT_TRUE(l.pairs.empty());
}

}  // namespace
}  // namespace rovis
