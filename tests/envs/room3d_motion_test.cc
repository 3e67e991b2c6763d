// room3d's pure rules: movement, wall and flag contact, placements, and the parameter
// checks of the task schema.
#include "envs/room3d/room3d_motion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/job.h"
#include "envs/room3d/room3d_config.h"
#include "envs/task_registry.h"

namespace dpw {
namespace room3d {
namespace {

constexpr double kPi = 3.14159265358979323846;
const Vec<2> kFarFlag{9.0, 9.0};

TEST(Room3dMotion, MovesForwardAlongTheHeading) {
  Room3dConfig c;
  Pose p{5.0, 2.0, 0.5 * kPi};
  const MoveOutcome m = Move(c, kFarFlag, 0.0, 0.5, &p);
  EXPECT_FALSE(m.hit_wall);
  EXPECT_FALSE(m.touched_flag);
  EXPECT_NEAR(p.x, 5.0, 1e-12);
  EXPECT_NEAR(p.y, 2.5, 1e-12);
}

TEST(Room3dMotion, TurnsFirstAndKeepsTheHeadingInRange) {
  Room3dConfig c;
  Pose p{5.0, 5.0, 0.1};
  Move(c, kFarFlag, -0.2, 0.0, &p);
  EXPECT_NEAR(p.theta, 2 * kPi - 0.1, 1e-12);
  Move(c, kFarFlag, 0.3, 0.0, &p);
  EXPECT_NEAR(p.theta, 0.2, 1e-12);
  // Turn then move: facing +x after turning by +90° from −y.
  Pose q{5.0, 5.0, 1.5 * kPi};
  Move(c, kFarFlag, 0.5 * kPi, 0.4, &q);
  EXPECT_NEAR(q.x, 5.4, 1e-12);
  EXPECT_NEAR(q.y, 5.0, 1e-12);
}

TEST(Room3dMotion, AWallStopsTheRobotAtContact) {
  Room3dConfig c;         // robot radius 0.25
  Pose p{0.4, 5.0, kPi};  // facing −x, 0.15 m from contact
  const MoveOutcome m = Move(c, kFarFlag, 0.0, 0.5, &p);
  EXPECT_TRUE(m.hit_wall);
  EXPECT_FALSE(m.touched_flag);
  EXPECT_DOUBLE_EQ(p.x, 0.25);
  EXPECT_NEAR(p.y, 5.0, 1e-12);
  // Pushing again into the wall hits again; moving away does not.
  EXPECT_TRUE(Move(c, kFarFlag, 0.0, 0.1, &p).hit_wall);
  EXPECT_FALSE(Move(c, kFarFlag, kPi, 0.3, &p).hit_wall);
  EXPECT_NEAR(p.x, 0.55, 1e-12);
  // Standing still at a wall is not a hit.
  Pose s{0.25, 5.0, kPi};
  EXPECT_FALSE(Move(c, kFarFlag, 0.0, 0.0, &s).hit_wall);
}

TEST(Room3dMotion, ADiagonalIntoACornerStopsOnBothWalls) {
  Room3dConfig c;
  Pose p{9.6, 9.6, 0.25 * kPi};
  EXPECT_TRUE(Move(c, {1.0, 1.0}, 0.0, 0.5, &p).hit_wall);
  EXPECT_LE(p.x, 9.75);
  EXPECT_LE(p.y, 9.75);
  EXPECT_TRUE(p.x == 9.75 || p.y == 9.75);
}

TEST(Room3dMotion, TouchingTheFlagStopsTheMove) {
  Room3dConfig c;  // contact at centre distance 0.25 + 0.25
  Pose p{4.35, 5.0, 0.0};
  const MoveOutcome m = Move(c, {5.0, 5.0}, 0.0, 0.5, &p);
  EXPECT_TRUE(m.touched_flag);
  EXPECT_FALSE(m.hit_wall);
  // Sub-steps of 0.1 m: stopped at the first one within 0.5 m, not 0.5 m further.
  EXPECT_NEAR(p.x, 4.55, 1e-9);
  // Passing beside the flag, more than 0.5 m away, does not touch it.
  Pose q{4.0, 5.6, 0.0};
  EXPECT_FALSE(Move(c, {5.0, 5.0}, 0.0, 0.5, &q).touched_flag);
  EXPECT_FALSE(Move(c, {5.0, 5.0}, 0.0, 0.5, &q).touched_flag);
  EXPECT_FALSE(Move(c, {5.0, 5.0}, 0.0, 0.5, &q).touched_flag);
}

TEST(Room3dMotion, ContactIsCheckedAfterEverySubStep) {
  Room3dConfig c;  // sub-steps of 0.1 m
  Pose p{3.05, 5.0, 0.0};
  // A 2 m move straight through the flag stops at the first contact instead.
  EXPECT_TRUE(Move(c, {5.0, 5.0}, 0.0, 2.0, &p).touched_flag);
  EXPECT_NEAR(p.x, 4.55, 1e-9);
}

void ExpectPlacementsValid(const Room3dConfig& c, uint64_t seed, int n) {
  Rng rng(seed);
  for (int i = 0; i < n; ++i) {
    const Placement p = Place(c, rng);
    const double lo = c.wall_margin, hi = c.room_size - c.wall_margin;
    ASSERT_GE(p.flag[0], lo);
    ASSERT_LE(p.flag[0], hi);
    ASSERT_GE(p.flag[1], lo);
    ASSERT_LE(p.flag[1], hi);
    ASSERT_GE(p.robot.x, lo);
    ASSERT_LE(p.robot.x, hi);
    ASSERT_GE(p.robot.y, lo);
    ASSERT_LE(p.robot.y, hi);
    ASSERT_GE(std::hypot(p.robot.x - p.flag[0], p.robot.y - p.flag[1]), c.flag_distance);
    ASSERT_GE(p.robot.theta, 0.0);
    ASSERT_LT(p.robot.theta, 2 * kPi);
  }
}

TEST(Room3dPlacement, RespectsTheDistancesToWallsAndFlag) {
  Room3dConfig c;
  ExpectPlacementsValid(c, 1, 20000);
  c.flag_distance = 5.9;  // nearly the largest Validate allows: the fallback is used
  ASSERT_TRUE(c.Validate().ok());
  ExpectPlacementsValid(c, 2, 20000);
}

TEST(Room3dPlacement, IsAFunctionOfTheStream) {
  Room3dConfig c;
  Rng a(7), b(7), d(8);
  const Placement pa = Place(c, a), pb = Place(c, b), pd = Place(c, d);
  EXPECT_EQ(pa.robot.x, pb.robot.x);
  EXPECT_EQ(pa.robot.theta, pb.robot.theta);
  EXPECT_EQ(pa.flag[1], pb.flag[1]);
  EXPECT_NE(pa.robot.x, pd.robot.x);
}

TEST(Room3dPlacement, PlacesUniformlyOverTheFreeSquare) {
  Room3dConfig c;
  Rng rng(3);
  int flag_left = 0, robot_left = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Placement p = Place(c, rng);
    flag_left += p.flag[0] < 5.0;
    robot_left += p.robot.x < 5.0;
  }
  EXPECT_NEAR(flag_left / double(n), 0.5, 0.02);
  EXPECT_NEAR(robot_left / double(n), 0.5, 0.02);
}

std::string JobError(const std::map<std::string, ParamValue>& given) {
  auto job = MakeJob(Room3dSchema(), given, 0, 1);
  return job.ok() ? std::string("ok") : job.status().message();
}

TEST(Room3dSchema, IsRegisteredWithItsDefaults) {
  ASSERT_EQ(FindTask("room3d"), &Room3dSchema());
  auto job = MakeJob(Room3dSchema(), {}, 0, 1);
  ASSERT_TRUE(job.ok()) << job.status().message();
  const Room3dConfig c = Room3dConfig::FromParamSet(job->params);
  EXPECT_EQ(c.width, 80);
  EXPECT_EQ(c.height, 60);
  EXPECT_EQ(c.max_steps, 100);
  EXPECT_DOUBLE_EQ(c.flag_reward, 10.0);
  EXPECT_DOUBLE_EQ(c.wall_reward, -1.0);
  EXPECT_TRUE(c.shaping);
  EXPECT_DOUBLE_EQ(c.shaping_side, 2.5);
  EXPECT_DOUBLE_EQ(c.shaping_middle, 5.0);
  EXPECT_DOUBLE_EQ(c.wall_margin, 0.8);
  EXPECT_DOUBLE_EQ(c.flag_distance, 2.0);
  EXPECT_DOUBLE_EQ(c.fov_y, 45.0);
}

TEST(Room3dSchema, RejectsParametersThatDoNotFit) {
  EXPECT_NE(JobError({{"width", int64_t{321}}}).find("width"), std::string::npos);
  EXPECT_NE(JobError({{"height", int64_t{0}}}).find("height"), std::string::npos);
  EXPECT_NE(JobError({{"eye_height", 2.0}}).find("eye_height"), std::string::npos);
  EXPECT_NE(JobError({{"wall_height", 1.2}, {"eye_height", 1.5}}).find("below the walls"),
            std::string::npos);
  EXPECT_NE(JobError({{"wall_margin", 0.2}}).find("robot_radius"), std::string::npos);
  EXPECT_NE(JobError({{"flag_distance", 0.4}}).find("touching the flag"), std::string::npos);
  EXPECT_NE(JobError({{"room_size", 4.0}}).find("placed"), std::string::npos);
  EXPECT_NE(JobError({{"flag_height", 3.0}}).find("flag_height"), std::string::npos);
  EXPECT_NE(JobError({{"width", int64_t{2}}, {"height", int64_t{1}}}).find("min_area"),
            std::string::npos);
  EXPECT_NE(JobError({{"robot_radius", 0.05}}).find("robot_radius"), std::string::npos);
  EXPECT_NE(JobError({{"max_turn", 0.0}}).find("max_turn"), std::string::npos);
  EXPECT_NE(JobError({{"shaping", std::string("maybe")}}).find("shaping"), std::string::npos);
  EXPECT_EQ(JobError({{"width", int64_t{320}}, {"height", int64_t{240}}}), "ok");
}

}  // namespace
}  // namespace room3d
}  // namespace dpw
