// Trajectory CSV checks, and the shared/data/ins readers against the values their README
// documents (units, axes, time stamps).
#include <gtest/gtest.h>

#include <cmath>

#include "ramanbench/calibration/constants.hpp"
#include "ramanbench/calibration/trajectory.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::calibration;

namespace {
const char* k_good =
    "# comment\n"
    "t,omega_x,omega_y,omega_z,f_x,f_y,f_z\n"
    "0.00,0.1,0.2,0.3,1,2,-9.8\n"
    "0.01,0.1,0.2,0.3,1,2,-9.8\n"
    "0.02,0.1,0.2,0.3,1,2,-9.8\n";
}

TEST(TrajectoryCsv, ParsesAndRoundTrips) {
  auto t = parse_trajectory_csv(k_good, "T.csv");
  ASSERT_TRUE(t) << t.error().message;
  ASSERT_EQ(t->size(), 3u);
  EXPECT_DOUBLE_EQ(t->omega_rad_s[1].z(), 0.3);
  EXPECT_DOUBLE_EQ(t->f_mps2[2].z(), -9.8);
  auto back = parse_trajectory_csv(format_trajectory_csv(*t), "back.csv");
  ASSERT_TRUE(back);
  EXPECT_DOUBLE_EQ(back->t_s[2], 0.02);
  EXPECT_DOUBLE_EQ(back->f_mps2[0].y(), 2.0);
}

TEST(TrajectoryCsv, ColumnsInAnyOrderWithAttitude) {
  auto t = parse_trajectory_csv(
      "f_z,t,omega_x,omega_y,omega_z,f_x,f_y,roll,pitch,yaw\n-9.8,0,1,2,3,4,5,0.1,0.2,0.3\n"
      "-9.8,1,1,2,3,4,5,0.1,0.2,0.3\n",
      "T.csv");
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_DOUBLE_EQ(t->omega_rad_s[0].x(), 1.0);
  ASSERT_EQ(t->rpy_rad.size(), 2u);
  EXPECT_DOUBLE_EQ(t->rpy_rad[1].z(), 0.3);
}

TEST(TrajectoryCsv, BadInputNamesFileLineAndColumn) {
  auto missing = parse_trajectory_csv("t,omega_x,omega_y,f_x,f_y,f_z\n0,1,2,3,4,5\n", "T.csv");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("T.csv:1: missing column 'omega_z'"), std::string::npos)
      << missing.error().message;
  auto nan =
      parse_trajectory_csv("t,omega_x,omega_y,omega_z,f_x,f_y,f_z\n0,1,2,3,4,5,6\n0.01,1,nan,3,4,5,6\n", "T.csv");
  ASSERT_FALSE(nan);
  EXPECT_NE(nan.error().message.find("T.csv:3: column 'omega_y'"), std::string::npos) << nan.error().message;
  auto back = parse_trajectory_csv(
      "t,omega_x,omega_y,omega_z,f_x,f_y,f_z\n0,1,2,3,4,5,6\n0.01,1,2,3,4,5,6\n"
      "0.005,1,2,3,4,5,6\n",
      "T.csv");
  ASSERT_FALSE(back);
  EXPECT_NE(back.error().message.find("T.csv:4: time not increasing"), std::string::npos) << back.error().message;
  auto gap = parse_trajectory_csv(
      "t,omega_x,omega_y,omega_z,f_x,f_y,f_z\n0,1,2,3,4,5,6\n0.01,1,2,3,4,5,6\n"
      "0.02,1,2,3,4,5,6\n0.5,1,2,3,4,5,6\n0.51,1,2,3,4,5,6\n",
      "T.csv");
  ASSERT_FALSE(gap);
  EXPECT_NE(gap.error().message.find("T.csv:5: gap"), std::string::npos) << gap.error().message;
  auto fields = parse_trajectory_csv("t,omega_x,omega_y,omega_z,f_x,f_y,f_z\n0,1,2,3,4,5\n", "T.csv");
  ASSERT_FALSE(fields);
  EXPECT_NE(fields.error().message.find("T.csv:2: 6 fields"), std::string::npos);
  EXPECT_FALSE(read_trajectory_csv("/nonexistent/T.csv"));
}

TEST(Mounting, GrovesMatrixAndDrive0708MountPart) {
  const double d = k_pi / 180;
  const Eigen::Matrix3d mount = euler_to_ctm(180 * d, 0, 180 * d);
  // README: x_b = -x_imu, y_b = y_imu, z_b = -z_imu.
  EXPECT_TRUE(mount.isApprox(Eigen::Vector3d(-1, 1, -1).asDiagonal().toDenseMatrix(), 1e-12));
  const Eigen::Matrix3d c = euler_to_ctm(0.1, -0.2, 0.3);
  EXPECT_NEAR(c(0, 2), -std::sin(-0.2), 1e-15);  // row 1 = [c_th c_psi, c_th s_psi, -s_th]
  EXPECT_TRUE((c * c.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
}

TEST(InsData, Drive0708ExcerptIsLevelInBodyAxes) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  auto t = read_drive0708_imu(shared / "data/ins/rtklibexplorer_drive0708/imu_drive0708_0-300s.txt");
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_EQ(t->size(), 30000u);
  EXPECT_NEAR(t->t_s.front(), 243261.854, 1e-6);
  // The first 20 s are static: the rotated specific force points up (-z in FRD) with |f| ~ g.
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < 2000; ++i) f += t->f_mps2[i];
  f /= 2000.0;
  EXPECT_NEAR(f.x(), 0.0, 0.1);
  EXPECT_NEAR(f.y(), 0.0, 0.25);  // the residual ~1 deg roll of the README's misalignment
  EXPECT_NEAR(f.z(), -9.93, 0.05);
}

TEST(InsData, RtkPosAndTruthNav) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  auto pos = read_rtk_pos(shared / "data/ins/rtklibexplorer_drive0708/gnss_drive0708_0-300s.pos");
  ASSERT_TRUE(pos) << pos.error().message;
  EXPECT_EQ(pos->size(), 1200u);
  // 2025/07/08 is a Tuesday: 2 days + 19:34:21.999 into GPS week 2374.
  EXPECT_NEAR(pos->front().t_s, 2 * 86400 + 19 * 3600 + 34 * 60 + 21.999, 1e-6);
  EXPECT_NEAR(pos->front().lat_rad, 40.0966268 * k_pi / 180, 1e-12);
  EXPECT_NEAR(pos->front().vel_ned_mps.z(), 0.021, 1e-12);  // vu = -0.021 up is vD = +0.021 down
  EXPECT_EQ(pos->front().quality, 1);
  auto nav = read_truth_nav(shared / "data/ins/kfgins_matlab_dataset2/truth.nav");
  ASSERT_TRUE(nav) << nav.error().message;
  EXPECT_EQ(nav->size(), 3882u);
  EXPECT_NEAR(nav->front().t_s, 116454.0, 1e-9);
  EXPECT_NEAR(nav->front().rpy_rad.z(), 179.50004 * k_pi / 180, 1e-12);
  EXPECT_NEAR(nav->front().lat_rad, 30.5284623915 * k_pi / 180, 1e-12);
}

TEST(InsData, TruthNavGivesABodyTrajectory) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  auto nav = read_truth_nav(shared / "data/ins/kfgins_matlab_dataset2/truth.nav");
  ASSERT_TRUE(nav);
  auto t = trajectory_from_truth_nav(*nav, 0.1);
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_TRUE(check_trajectory(*t, "truth"));
  EXPECT_NEAR(t->t_s.back() - t->t_s.front(), 352.7, 0.2);
  ASSERT_EQ(t->rpy_rad.size(), t->size());
  // A slow, level platform: the specific force is ~ -g along body z on average (Wuhan,
  // 30.5 N: 9.793 m/s^2), and the yaw rate integrates to the README's net -174 deg turn.
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  double yaw = 0, max_rate = 0;
  for (std::size_t i = 0; i < t->size(); ++i) {
    f += t->f_mps2[i];
    yaw += 0.1 * t->omega_rad_s[i].z();
    max_rate = std::max(max_rate, std::abs(t->omega_rad_s[i].z()));
  }
  f /= static_cast<double>(t->size());
  EXPECT_NEAR(f.z(), -9.793, 0.05);
  EXPECT_LT(std::hypot(f.x(), f.y()), 0.2);
  EXPECT_NEAR(yaw * 180 / k_pi, -174.0, 5.0);
  EXPECT_GT(max_rate, 0.3);  // up to 27 deg/s
  EXPECT_LT(max_rate, 0.6);
}

TEST(InsData, ShippedTrajectoryIsTheRotatedExcerpt) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  auto shipped = read_trajectory_csv("../../assets/trajectories/drive0708_0-300s.csv");
  ASSERT_TRUE(shipped) << shipped.error().message;
  auto raw = read_drive0708_imu(shared / "data/ins/rtklibexplorer_drive0708/imu_drive0708_0-300s.txt");
  ASSERT_TRUE(raw);
  ASSERT_EQ(shipped->size(), raw->size());
  for (std::size_t i = 0; i < raw->size(); i += 997) {
    EXPECT_NEAR(shipped->t_s[i], raw->t_s[i], 1e-6);
    EXPECT_TRUE(shipped->omega_rad_s[i].isApprox(raw->omega_rad_s[i], 1e-8));
    EXPECT_TRUE(shipped->f_mps2[i].isApprox(raw->f_mps2[i], 1e-8));
  }
}

TEST(GpsTime, SecondOfWeek) {
  EXPECT_DOUBLE_EQ(gps_second_of_week(1980, 1, 6, 0, 0, 0), 0.0);  // the GPS epoch, a Sunday
  EXPECT_DOUBLE_EQ(gps_second_of_week(2025, 7, 8, 19, 34, 21.854), 243261.854);
}
