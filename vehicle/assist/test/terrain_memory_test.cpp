// The terrain memory on hand-made estimates: what it traces, when, and what it ignores.
#include "rover/assist/terrain_memory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace rover::assist {
namespace {

EstimateSample Level(double v_mps, double dt_s = 0.01) {
  EstimateSample s;
  s.valid = true;
  s.dt_s = dt_s;
  s.v_forward_mps = v_mps;
  return s;
}

TEST(TerrainMemory, TheFirstEstimateSeedsTheGroundUnderTheThreeAxles) {
  const model::Geometry g;
  TerrainMemory m(g);
  EXPECT_FALSE(m.seeded());
  m.Update(Level(0.0));
  ASSERT_EQ(m.size(), 3u);
  EXPECT_NEAR(m.point(0).x_m, -0.55, 1e-12);  // rear, central, front axles
  EXPECT_NEAR(m.point(1).x_m, 0.0, 1e-12);
  EXPECT_NEAR(m.point(2).x_m, 0.55, 1e-12);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(m.point(i).z_m, 0.12, 1e-12);
}

TEST(TerrainMemory, TheFrontAxleTracesEveryCentimetreDrivingForwardOnly) {
  TerrainMemory m(model::Geometry{});
  m.Update(Level(0.0));
  for (int k = 0; k < 100; ++k) m.Update(Level(0.3));  // 0.3 m in 1 s
  EXPECT_NEAR(m.origin_m().x(), 0.30, 1e-9);
  const std::size_t forward = m.size();
  EXPECT_GE(forward, 3u + 25u);
  EXPECT_LE(forward, 3u + 31u);
  EXPECT_NEAR(m.point(forward - 1).x_m, 0.55 + 0.30, 0.011);
  for (int k = 0; k < 50; ++k) m.Update(Level(-0.3));  // backward: nothing new
  EXPECT_EQ(m.size(), forward);
  EXPECT_NEAR(m.origin_m().x(), 0.15, 1e-9);
  EXPECT_NEAR(m.travelled_m(), 0.45, 1e-9);
  // The uncertainty grows with the distance driven since a point was traced.
  EXPECT_GT(m.SigmaM(0), m.SigmaM(forward - 1));
}

TEST(TerrainMemory, APitchedFrontPodTracesItsAxleAboveTheBody) {
  TerrainMemory m(model::Geometry{});
  m.Update(Level(0.0));
  EstimateSample s = Level(0.3);
  s.config.front.alpha_rad = -0.5;  // nose up: the front pod on a riser
  for (int k = 0; k < 10; ++k) m.Update(s);
  const TerrainPoint& p = m.point(m.size() - 1);
  // C1 from O: Ry(-0.5) (0.55, 0.12): up by 0.55 sin 0.5 + 0.12 cos 0.5.
  EXPECT_NEAR(p.z_m, 0.55 * std::sin(0.5) + 0.12 * std::cos(0.5), 1e-9);
}

TEST(TerrainMemory, InvalidOrNonFiniteEstimatesChangeNothing) {
  TerrainMemory m(model::Geometry{});
  m.Update(Level(0.0));
  for (int k = 0; k < 20; ++k) m.Update(Level(0.3));
  const std::size_t n = m.size();
  const Eigen::Vector2d o = m.origin_m();
  EstimateSample bad = Level(0.3);
  bad.valid = false;
  m.Update(bad);
  bad = Level(std::numeric_limits<double>::quiet_NaN());
  m.Update(bad);
  bad = Level(0.3, -1.0);
  m.Update(bad);
  bad = Level(0.3);
  bad.config.front.alpha_rad = std::numeric_limits<double>::infinity();
  m.Update(bad);
  EXPECT_EQ(m.size(), n);
  EXPECT_EQ(m.origin_m(), o);
}

TEST(TerrainMemory, TheRingKeepsTheNewestTenMetres) {
  TerrainMemory m(model::Geometry{});
  m.Update(Level(0.0));
  for (int k = 0; k < 1200; ++k) m.Update(Level(0.5, 0.03));  // 18 m, a point every 1.5 cm
  EXPECT_EQ(m.size(), TerrainMemory::kCapacity);
  EXPECT_NEAR(m.point(m.size() - 1).x_m - m.point(0).x_m, 0.015 * (TerrainMemory::kCapacity - 1), 1e-6);
  m.Reset();
  EXPECT_FALSE(m.seeded());
}

}  // namespace
}  // namespace rover::assist
