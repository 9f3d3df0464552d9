#include <gtest/gtest.h>

#include <fstream>

#include "test_paths.hpp"
#include "toy_body.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/fit/actor.hpp"

using namespace usolver;
using namespace usolver::fit;

namespace {

Actor toy_actor() {
  Actor a;
  a.name = "toy";
  a.skeleton = "toy-7";
  a.layout = "toy28";
  a.body = toy::body();
  for (int j = 0; j < a.body.joints(); ++j) a.joints.push_back("j" + std::to_string(j));
  for (int m = 0; m < a.body.markers(); ++m) a.markers.push_back("M" + std::to_string(m));
  a.residual_mm.assign(a.body.markers(), 1.5);
  a.poorly_constrained.assign(a.body.markers(), false);
  a.poorly_constrained[3] = true;
  a.bone_poorly_constrained.assign(a.body.joints(), false);
  a.rms_mm = 1.25;
  a.source = "by hand";
  return a;
}

std::string load_error(const std::string& path) {
  try {
    load_actor(path);
  } catch (const BadInputError& e) {
    return e.what();
  }
  return "(loaded)";
}

}  // namespace

TEST(Actor, SavesAndLoadsTheSameActor) {
  test::ScratchDir dir;
  const Actor a = toy_actor();
  save_actor(a, dir / "a.json");
  const Actor b = load_actor(dir / "a.json");
  EXPECT_EQ(b.name, "toy");
  EXPECT_EQ(b.skeleton, "toy-7");
  EXPECT_EQ(b.joints, a.joints);
  EXPECT_EQ(b.markers, a.markers);
  EXPECT_EQ(b.body.parents, a.body.parents);
  EXPECT_EQ(b.body.marker_joint, a.body.marker_joint);
  for (int j = 0; j < a.body.joints(); ++j) EXPECT_LT((b.body.bone_mm[j] - a.body.bone_mm[j]).norm(), 0.01);
  for (int m = 0; m < a.body.markers(); ++m) EXPECT_LT((b.body.marker_mm[m] - a.body.marker_mm[m]).norm(), 0.01);
  EXPECT_TRUE(b.poorly_constrained[3]);
  EXPECT_DOUBLE_EQ(b.residual_mm[0], 1.5);
}

TEST(Actor, BadFilesSayWhatIsWrong) {
  test::ScratchDir dir;
  save_actor(toy_actor(), dir / "good.json");
  std::ifstream in(dir / "good.json");
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto variant = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
    std::ofstream(dir / name) << s;
    return load_error(dir / name);
  };
  EXPECT_NE(variant("v.json", "\"version\": 1", "\"version\": 7").find("expected version 1, got 7"), std::string::npos);
  EXPECT_NE(variant("f.json", "\"usolver-actor\"", "\"layout\"").find("expected \"format\": \"usolver-actor\""), std::string::npos);
  EXPECT_NE(variant("p.json", "\"parent\": \"j1\"", "\"parent\": \"j9\"").find("joint j2: parent 'j9' is not an earlier joint"),
            std::string::npos);
  EXPECT_NE(variant("d.json", "\"name\": \"M1\"", "\"name\": \"M0\"").find("marker M0: appears twice"), std::string::npos);
  EXPECT_NE(variant("j.json", "\"joint\": \"j6\"", "\"joint\": \"tail\"").find("rides joint 'tail'"), std::string::npos);
  const std::string huge = variant("h.json", "\"offset_mm\": [\n    0.0,\n    0.0,\n    150.0", "\"offset_mm\": [\n    0.0,\n    0.0,\n    1e9");
  EXPECT_NE(huge.find("joint j1: offset_mm: expected a finite offset under 1500 mm"), std::string::npos) << huge;
  std::ofstream(dir / "t.json") << "{\"format\": \"usolver-actor\", \"version\": 1";
  EXPECT_NE(load_error(dir / "t.json").find("expected an actor file"), std::string::npos);
  EXPECT_NE(load_error(dir / "none.json").find("cannot open"), std::string::npos);
}

TEST(Actor, ABodyForASolverTakesItsMarkersByNameAndRefusesAnotherSkeleton) {
  const Actor a = toy_actor();
  KinematicBody fallback = toy::body();
  for (auto& o : fallback.marker_mm) o += Vec3(100, 0, 0);
  std::vector<std::string> markers = a.markers;
  markers.push_back("EXTRA");  // a solver slot the actor lacks keeps the template's placement
  fallback.marker_joint.push_back(0);
  fallback.marker_mm.push_back(Vec3(1, 2, 3));
  fallback.marker_sigma_mm.push_back(Vec3::Constant(10));
  const KinematicBody b = body_for(a, a.joints, a.body.parents, markers, fallback, "test");
  EXPECT_EQ(b.marker_mm[0], a.body.marker_mm[0]);
  EXPECT_EQ(b.marker_mm.back(), Vec3(1, 2, 3));
  std::vector<std::string> other = a.joints;
  other[2] = "chest";
  EXPECT_THROW(body_for(a, other, a.body.parents, markers, fallback, "test"), BadInputError);
}

// Issue 30, the small findings: an actor with every bone 1,499 mm was accepted silently, and a
// message about an unnamed actor printed "actor : ...".
TEST(Actor, ABodyForASolverRefusesBonesNoPersonHasAndNamesTheActor) {
  Actor a = toy_actor();
  for (auto& b : a.body.bone_mm)
    if (b.norm() > 0) b = b.normalized() * 1499;
  const KinematicBody templ = toy::body();
  try {
    (void)body_for(a, a.joints, a.body.parents, a.markers, templ, actor_label(a));
    FAIL() << "an actor of 1,499 mm bones was used";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a person's skeleton: bone"), std::string::npos) << e.what();
  }
  a.name.clear();
  EXPECT_EQ(actor_label(a), "the unnamed actor");
  a.name = "cmu-01";
  EXPECT_EQ(actor_label(a), "actor 'cmu-01'");
}
