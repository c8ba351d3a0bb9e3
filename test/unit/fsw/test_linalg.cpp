#include <gtest/gtest.h>

#include "fsw/common/linalg.hpp"

namespace spinhold {
namespace {

TEST(Skew, MatchesCrossProduct) {
  const Vec3 a{1.5, -2.0, 0.25};
  const Vec3 b{-0.5, 3.0, 4.0};
  EXPECT_EQ(skew(a) * b, a.cross(b));
}

TEST(Skew, IsAntisymmetric) {
  const Vec3 a{0.1, 0.2, 0.3};
  EXPECT_EQ(skew(a).transpose(), -skew(a));
}

}  // namespace
}  // namespace spinhold
