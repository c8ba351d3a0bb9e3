// Disc x rectangle moments against closed forms (MP-02).
#include <gtest/gtest.h>

#include <cmath>

#include "fsw/massprops/model.hpp"

namespace spinhold::massprops {
namespace {

constexpr double kPi = 3.14159265358979323846;

// MP-02: full disc.
TEST(DiscRect, FullDiscMatchesClosedForm) {
  const double r = 1.5;
  const AreaMoments m = disc_rect_moments(r, -10, 10, -10, 10);
  EXPECT_NEAR(m.a, kPi * r * r, 1e-13 * kPi * r * r);
  EXPECT_NEAR(m.x, 0.0, 1e-14);
  EXPECT_NEAR(m.y, 0.0, 1e-14);
  EXPECT_NEAR(m.xx, kPi * std::pow(r, 4) / 4.0, 1e-13 * std::pow(r, 4));
  EXPECT_NEAR(m.yy, kPi * std::pow(r, 4) / 4.0, 1e-13 * std::pow(r, 4));
  EXPECT_NEAR(m.xy, 0.0, 1e-14);
}

// MP-02: quadrant x >= 0, y >= 0.
TEST(DiscRect, QuadrantMatchesClosedForm) {
  const double r = 0.7;
  const AreaMoments m = disc_rect_moments(r, 0, 5, 0, 5);
  EXPECT_NEAR(m.a, kPi * r * r / 4.0, 1e-14);
  EXPECT_NEAR(m.x, std::pow(r, 3) / 3.0, 1e-14);
  EXPECT_NEAR(m.y, std::pow(r, 3) / 3.0, 1e-14);
  EXPECT_NEAR(m.xx, kPi * std::pow(r, 4) / 16.0, 1e-14);
  EXPECT_NEAR(m.xy, std::pow(r, 4) / 8.0, 1e-14);
}

// MP-02: a half-plane cut y <= c (circular segment) and a rectangle inside the disc.
TEST(DiscRect, SegmentAndInnerRectangle) {
  const double r = 2.0;
  const double c = 0.6;
  const double seg = r * r * std::acos(c / r) - c * std::sqrt(r * r - c * c);  // area y > c
  const AreaMoments m = disc_rect_moments(r, -3, 3, -3, c);
  EXPECT_NEAR(m.a, kPi * r * r - seg, 1e-13);
  // First moment in y of the segment y > c: (2/3)(r^2 - c^2)^(3/2).
  EXPECT_NEAR(m.y, -2.0 / 3.0 * std::pow(r * r - c * c, 1.5), 1e-13);
  const AreaMoments in = disc_rect_moments(r, -0.5, 1.0, -1.0, 0.25);
  EXPECT_NEAR(in.a, 1.5 * 1.25, 1e-14);
  EXPECT_NEAR(in.xy, (1.0 - 0.25) / 2.0 * (0.0625 - 1.0) / 2.0, 1e-14);
  EXPECT_NEAR(in.yy, 1.5 * (0.015625 + 1.0) / 3.0, 1e-14);
}

// MP-02: pieces add up to the whole, for a rectangle grid crossing the circle everywhere.
TEST(DiscRect, PartitionAddsUp) {
  const double r = 1.3;
  AreaMoments sum;
  const double xs[] = {-2.0, -0.9, 0.1, 0.95, 2.0};
  const double ys[] = {-2.0, -1.1, -0.2, 0.7, 1.25, 2.0};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 5; ++j) {
      const AreaMoments p = disc_rect_moments(r, xs[i], xs[i + 1], ys[j], ys[j + 1]);
      sum.a += p.a;
      sum.xx += p.xx;
      sum.yy += p.yy;
      sum.xy += p.xy;
      sum.x += p.x;
    }
  }
  EXPECT_NEAR(sum.a, kPi * r * r, 1e-13);
  EXPECT_NEAR(sum.xx, kPi * std::pow(r, 4) / 4, 1e-13);
  EXPECT_NEAR(sum.yy, kPi * std::pow(r, 4) / 4, 1e-13);
  EXPECT_NEAR(sum.xy, 0.0, 1e-13);
  EXPECT_NEAR(sum.x, 0.0, 1e-13);
}

}  // namespace
}  // namespace spinhold::massprops
