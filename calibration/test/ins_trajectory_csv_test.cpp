// The trajectory CSV that simulate-ai reads: header, column count and value formatting.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "ramanbench/calibration/ins/ins_trajectory_csv.hpp"

namespace ramanbench::calibration::ins {
namespace {

TEST(InsTrajectoryCsv, HeaderColumnsAndValues) {
  TrajectoryRow r;
  r.t_s = 243261.729;
  r.omega_b_rad_s = Eigen::Vector3d(0.01, -0.02, 0.5);
  r.f_b_m_s2 = Eigen::Vector3d(0.1, 0.2, -9.8);
  r.euler_rad = Eigen::Vector3d(0.001, -0.002, 3.0);
  r.lat_rad = 0.699818156604;
  r.lon_rad = -1.835169162676;
  r.h_m = 1601.476;
  r.v_ned_m_s = Eigen::Vector3d(1, 2, 3);
  r.gyro_bias_rad_s = Eigen::Vector3d::Constant(1e-4);
  r.accel_bias_m_s2 = Eigen::Vector3d::Constant(-0.13);
  r.gyro_bias_sigma_rad_s = Eigen::Vector3d::Constant(5e-4);
  r.accel_bias_sigma_m_s2 = Eigen::Vector3d::Constant(0.05);
  const std::vector<TrajectoryRow> rows{r, r};
  const std::string csv = format_trajectory_csv(rows);
  std::istringstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t,omega_x,omega_y,omega_z,f_x,f_y,f_z,roll,pitch,yaw,lat,lon,h,v_n,v_e,v_d,", 0), 0u);
  std::getline(in, line);
  std::vector<double> v;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
  ASSERT_EQ(v.size(), 28u);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 27);
  EXPECT_DOUBLE_EQ(v[0], 243261.729);
  EXPECT_DOUBLE_EQ(v[3], 0.5);
  EXPECT_DOUBLE_EQ(v[9], 3.0);
  EXPECT_NEAR(v[10], 0.699818156604, 1e-12);
  EXPECT_NEAR(v[12], 1601.476, 1e-4);
  EXPECT_DOUBLE_EQ(v[21], -0.13);
  EXPECT_DOUBLE_EQ(v[27], 0.05);
  int lines = 0;
  for (char c : csv) lines += c == '\n';
  EXPECT_EQ(lines, 3);
}

}  // namespace
}  // namespace ramanbench::calibration::ins
