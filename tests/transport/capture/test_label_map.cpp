#include "usolver/capture/label_map.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "test_paths.hpp"

using namespace usolver;

TEST(LabelMap, RenamesSubjectsAndMarkersAndReportsAnUnknownNameOnce) {
  LabelMap map({{"Skeleton 002", "actor1"}}, {{"WaistLFront", "LFWT"}, {"HeadTop", "LFHD"}});
  MarkerFrame f;
  f.subject = "Skeleton 002";
  f.names = {"Skeleton 002:WaistLFront", "headtop", "Elbow"};
  map.apply(f);
  EXPECT_EQ(f.subject, "actor1");
  EXPECT_EQ(f.names, (std::vector<std::string>{"LFWT", "LFHD", "Elbow"}));
  EXPECT_EQ(map.take_unknown(), std::vector<std::string>{"Elbow"});
  f.names = {"Elbow"};
  f.subject = "Other";
  map.apply(f);
  EXPECT_EQ(map.take_unknown(), std::vector<std::string>{"Other"});  // the marker was reported already
}

TEST(LabelMap, ABrokenMapFileSaysWhatIsWrong) {
  test::ScratchDir dir;
  auto write = [&](const std::string& text) {
    std::ofstream(dir / "map.json") << text;
    return dir / "map.json";
  };
  for (const auto& [text, says] : std::vector<std::pair<std::string, std::string>>{
           {"{", "not JSON"}, {"{\"markers\": [1]}", "must be an object"}, {"{\"marker\": {}}", "unknown key \"marker\""},
           {"{\"markers\": {\"A\": 3}}", "non-empty name"}, {"{}", "maps nothing"}}) {
    try {
      LabelMap::load(write(text));
      FAIL() << text;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(LabelMap::load(write("{\"markers\": {\"A\": \"B\"}}")).marker("x:a"), "B");
}
