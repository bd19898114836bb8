// Reciprocal screws: reciprocity (MODEL.md check 5), geometric vs numeric
// construction, and paper eq. 9 for beta = 0 (MODEL.md check 2).
#include <gtest/gtest.h>

#include <cmath>

#include "rover/model/screws.hpp"
#include "test_util.hpp"

namespace rover::model {
namespace {

// Unit screws with O(1 m) moment arms: products are exact to a few ulp of 1.
constexpr double kTol = 1e-12;

int ActuatedScrewOfRow(int row) { return row % 2 == 0 ? 3 : 4; }
int PodOfRow(int row) { return row < 2 ? kFrontPod : (row < 4 ? kCentralPod : kRearPod); }

void ExpectReciprocal(const Geometry& g, const Configuration& c, const ReciprocalSystem& rs) {
  for (int row = 0; row < 6; ++row) {
    const int pod = PodOfRow(row);
    const LimbScrews limb = ComputeLimbScrews(g, c, pod);
    const Wrench& W = rs.rows[static_cast<std::size_t>(row)];
    for (int k = 1; k <= limb.count; ++k) {
      const double p = ReciprocalProduct(W, limb.screws[static_cast<std::size_t>(k - 1)]);
      if (k == ActuatedScrewOfRow(row)) {
        EXPECT_NEAR(p, rs.b_diag(row), kTol) << "row " << row;
        EXPECT_GT(p, 0.0) << "row " << row;
      } else {
        EXPECT_NEAR(p, 0.0, kTol) << "row " << row << " screw $" << k;
      }
    }
    EXPECT_TRUE(rs.D.row(row).transpose().isApprox(W.coeffs(), 0.0));
  }
}

TEST(ReciprocalScrews, AnnihilateAllOtherTwistsOfTheirLimbWithPivotsAwayFromO) {
  std::mt19937 rng(21);
  for (int n = 0; n < 200; ++n) {
    const Geometry g = testing::RandomGeometry(&rng);
    const Configuration c = testing::RandomConfiguration(&rng, g);
    const ReciprocalSystem geometric = ComputeReciprocalSystem(g, c);
    const ReciprocalSystem numeric = ComputeReciprocalSystemNumeric(g, c);
    EXPECT_EQ(geometric.degenerate_rows, 0);
    EXPECT_EQ(numeric.degenerate_rows, 0);
    ExpectReciprocal(g, c, geometric);
    ExpectReciprocal(g, c, numeric);
  }
}

TEST(ReciprocalScrews, GeometricConstructionAgreesWithNumericNullSpace) {
  std::mt19937 rng(22);
  for (int n = 0; n < 200; ++n) {
    const Geometry g = n % 2 == 0 ? Geometry{} : testing::RandomGeometry(&rng);
    const Configuration c = testing::RandomConfiguration(&rng, g);
    const ReciprocalSystem geometric = ComputeReciprocalSystem(g, c);
    const ReciprocalSystem numeric = ComputeReciprocalSystemNumeric(g, c);
    // The SVD's null vector carries ~1e-15 error amplified by the conditioning of the
    // 5x6 constraint matrix (well conditioned away from singularities): 1e-10.
    EXPECT_LT((geometric.D - numeric.D).cwiseAbs().maxCoeff(), 1e-10) << "sample " << n;
    EXPECT_LT((geometric.b_diag - numeric.b_diag).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(ReciprocalScrews, DefaultGeometryBetaZeroGivesCoupleAboutUAndForceAlongGJ) {
  Configuration c;
  c.front = {0.2, 0.0, -0.3};
  c.rear = {-0.1, 0.0, 0.25};
  const Geometry g;
  const ReciprocalSystem rs = ComputeReciprocalSystem(g, c);
  for (int pod : {kFrontPod, kRearPod}) {
    const Wrench& W3 = rs.rows[static_cast<std::size_t>(QaIndex(pod, 3))];
    const Wrench& W4 = rs.rows[static_cast<std::size_t>(QaIndex(pod, 4))];
    EXPECT_TRUE(W3.linear().isZero(kTol));        // pure couple ...
    EXPECT_NEAR(W3.angular().norm(), 1.0, kTol);  // ... of unit size
    EXPECT_NEAR(W3.angular().y(), 0.0, kTol);     // normal to y_B
    EXPECT_NEAR(W4.linear().norm(), 1.0, kTol);   // unit force ...
    const PodFrames f = ComputePodFrames(g, c, pod);
    const Eigen::Vector3d gj = (f.p_OJ_B - f.p_OG_B).normalized();
    EXPECT_NEAR(std::abs(W4.linear().dot(gj)), 1.0, kTol);  // ... along G J
  }
}

TEST(ReciprocalScrews, CentralRowsAreReciprocalToCentralPassiveTwists) {
  std::mt19937 rng(23);
  const Geometry g;
  for (int n = 0; n < 50; ++n) {
    const Configuration c = testing::RandomConfiguration(&rng, g);
    const ReciprocalSystem rs = ComputeReciprocalSystem(g, c);
    const LimbScrews limb = ComputeLimbScrews(g, c, kCentralPod);
    ASSERT_EQ(limb.count, 4);
    const Wrench& W30 = rs.rows[2];
    const Wrench& W40 = rs.rows[3];
    EXPECT_NEAR(ReciprocalProduct(W30, limb.screws[0]), 0.0, kTol);
    EXPECT_NEAR(ReciprocalProduct(W30, limb.screws[1]), 0.0, kTol);
    EXPECT_NEAR(ReciprocalProduct(W30, limb.screws[3]), 0.0, kTol);
    EXPECT_NEAR(ReciprocalProduct(W40, limb.screws[0]), 0.0, kTol);
    EXPECT_NEAR(ReciprocalProduct(W40, limb.screws[1]), 0.0, kTol);
    EXPECT_NEAR(ReciprocalProduct(W40, limb.screws[2]), 0.0, kTol);
    EXPECT_DOUBLE_EQ(rs.b_diag(2), 1.0);
    EXPECT_DOUBLE_EQ(rs.b_diag(3), 1.0);
  }
}

// MODEL.md check 2 (paper eq. 9 in our signs), beta = 0, J = O, any alpha, gamma:
//   cos(gamma_j) wz_j = sin(alpha_j) wx + cos(alpha_j) wz
//   cos(lambda_j) vx_j = cos(phi_j) vx + sin(phi_j) vz,  phi_j = lambda_j - gamma_j - alpha_j
// with lambda_j the elevation of the line G_j -> J_j measured in K_j.
TEST(ReciprocalScrews, BetaZeroMatchesPaperEq9On200RandomAlphaGamma) {
  std::mt19937 rng(24);
  const Geometry g;
  for (int n = 0; n < 200; ++n) {
    Configuration c;
    for (int pod : {kFrontPod, kRearPod}) {
      c.end_pod(pod).alpha_rad = testing::Uniform(&rng, -0.8, 0.8);
      c.end_pod(pod).gamma_rad = testing::Uniform(&rng, -1.2, 1.2);
    }
    const Twist V(testing::RandomVector6(&rng, 1.0));
    const InverseResult inv = InverseVelocity(g, c, V, 0.0);
    ASSERT_FALSE(inv.singular) << "sample " << n;
    for (int pod : {kFrontPod, kRearPod}) {
      const EndPodAngles& q = c.end_pod(pod);
      const double wz_j = inv.qa(QaIndex(pod, 3));
      const double vx_j = inv.qa(QaIndex(pod, 4));
      // lambda_j in K_j, independently of the model: the line G_j -> J_j.
      const PodFrames f = ComputePodFrames(g, c, pod);
      const Eigen::Vector3d p_GJ_K = f.X_BK.rotation().transpose() * (f.p_OJ_B - f.p_OG_B);
      const double lambda = std::atan(p_GJ_K.z() / p_GJ_K.x());
      const double phi = lambda - q.gamma_rad - q.alpha_rad;
      EXPECT_NEAR(std::cos(q.gamma_rad) * wz_j,
                  std::sin(q.alpha_rad) * V.angular().x() + std::cos(q.alpha_rad) * V.angular().z(), 1e-12);
      EXPECT_NEAR(std::cos(lambda) * vx_j, std::cos(phi) * V.linear().x() + std::sin(phi) * V.linear().z(),
                  1e-12);
    }
  }
}

TEST(ReciprocalScrews, VerticalContactIsDegenerateAndFlagged) {
  Configuration c;
  c.front.gamma_rad = -testing::kPi / 2;  // front wheel against a vertical step face
  const Geometry g;
  const ReciprocalSystem rs = ComputeReciprocalSystem(g, c);
  EXPECT_NEAR(rs.b_diag(0), 0.0, 1e-12);  // B33 = cos(gamma1)
  EXPECT_NE(rs.degenerate_rows & 0x3, 0);
  EXPECT_TRUE(rs.D.allFinite());
}

TEST(ReciprocalScrewsDeathTest, PodIndicesOutsideTheRoverAbort) {
  const Geometry g;
  Configuration q;
  EXPECT_DEATH((void)g.end_pod(kCentralPod), "end_pod: j must be kFrontPod or kRearPod");
  EXPECT_DEATH((void)q.end_pod(3), "end_pod: j must be kFrontPod or kRearPod");
  EXPECT_DEATH((void)PodFrameInBody(g, q, 3), "pod must be 0");
  EXPECT_DEATH((void)QaIndex(kFrontPod, 2), "QaIndex");
}

}  // namespace
}  // namespace rover::model
