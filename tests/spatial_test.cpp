// Spatial algebra: transforms, cross products and inertias against their 6x6 forms.
#include <random>

#include "test_util.h"

namespace fulcrum::test {
namespace {

Transform randomTransform(std::mt19937_64& rng) {
  const VecX r = randomVector(7, rng);
  return Transform(Quat(r[0], r[1], r[2], r[3]).normalized().toRotationMatrix(), Vec3(r[4], r[5], r[6]));
}

Mat6 crm(const Motion& v) {
  Mat6 X = Mat6::Zero();
  X.topLeftCorner<3, 3>() = skew(v.ang());
  X.bottomLeftCorner<3, 3>() = skew(v.lin());
  X.bottomRightCorner<3, 3>() = skew(v.ang());
  return X;
}

TEST(Spatial, TransformActionsMatchPluckerMatrices) {
  std::mt19937_64 rng(1);
  for (int s = 0; s < 50; ++s) {
    const Transform X = randomTransform(rng), Y = randomTransform(rng);
    const Motion m(randomVector(6, rng));
    const Force f(randomVector(6, rng));
    const Mat6 P = X.toMotionMatrix();
    EXPECT_LE((X.act(m).m - P * m.m).norm(), 1e-14 * 10);
    EXPECT_LE((X.actInv(X.act(m)).m - m.m).norm(), 1e-14 * 10);
    // Force transform is the dual: X* = X^-T.
    EXPECT_LE((X.act(f).m - P.inverse().transpose() * f.m).norm(), 1e-13);
    EXPECT_LE((X.actInv(X.act(f)).m - f.m).norm(), 1e-14 * 10);
    // Power is frame invariant.
    EXPECT_NEAR(dot(X.act(f), X.act(m)), dot(f, m), 1e-13);
    // Composition.
    EXPECT_LE(((X * Y).act(m).m - X.act(Y.act(m)).m).norm(), 1e-13);
    EXPECT_LE(((X * X.inverse()).R - Mat3::Identity()).norm(), 1e-14 * 10);
  }
}

TEST(Spatial, CrossProductsMatchMatrices) {
  std::mt19937_64 rng(2);
  for (int s = 0; s < 50; ++s) {
    const Motion v(randomVector(6, rng)), m(randomVector(6, rng));
    const Force f(randomVector(6, rng));
    EXPECT_LE((cross(v, m).m - crm(v) * m.m).norm(), 1e-14 * 10);
    EXPECT_LE((cross(v, f).m - (-crm(v).transpose()) * f.m).norm(), 1e-14 * 10);
    EXPECT_LE((skew(v.ang()) * m.ang() - Vec3(v.ang().cross(m.ang()))).norm(), 1e-15 * 10);
  }
}

TEST(Spatial, InertiaOperations) {
  std::mt19937_64 rng(3);
  for (int s = 0; s < 50; ++s) {
    const Inertia A = randomInertia(rng), B = randomInertia(rng);
    const Motion v(randomVector(6, rng));
    EXPECT_LE(((A * v).m - A.matrix() * v.m).norm(), 1e-13);
    EXPECT_LE(((A + B).matrix() - (A.matrix() + B.matrix())).norm(), 1e-13);
    const Transform X = randomTransform(rng);
    // I_A = X* I_B X^-1 for X = A_X_B.
    const Mat6 P = X.toMotionMatrix(), Pinv = X.inverse().toMotionMatrix();
    EXPECT_LE((A.transformed(X).matrix() - Pinv.transpose() * A.matrix() * Pinv).norm(), 1e-12);
    EXPECT_NEAR(A.kineticEnergy(v), 0.5 * v.m.dot(A.matrix() * v.m), 1e-13);
    (void)P;
  }
}

TEST(Spatial, AxisAngleIsRodrigues) {
  std::mt19937_64 rng(4);
  for (int s = 0; s < 50; ++s) {
    const Vec3 axis = Vec3(randomVector(3, rng)).normalized();
    const double th = 3.0 * randomVector(1, rng)[0];
    const Mat3 R = axisAngle(axis, std::sin(th), std::cos(th));
    EXPECT_LE((R - Eigen::AngleAxisd(th, axis).toRotationMatrix()).norm(), 1e-15 * 10);
  }
}

}  // namespace
}  // namespace fulcrum::test
