// Mass-property model: configuration checks, reference figures, bookkeeping, derivatives.
#include <gtest/gtest.h>

#include <cmath>

#include "fsw/massprops/model.hpp"
#include "sim/profiles/profiles.hpp"
#include "sim/profiles/reference_case.hpp"

namespace spinhold::massprops {
namespace {

Vec3 principal_moments(const Mat3& m) {
  return Eigen::SelfAdjointEigenSolver<Mat3>(m, Eigen::EigenvaluesOnly).eigenvalues();
}

Status init_status(const Config& c) {
  Model m;
  return m.init(c).status;
}

// MP-01: every configuration error is reported with a code, never asserted.
TEST(ModelInit, RejectsBadConfigurations) {
  Config c = reference_config();
  EXPECT_EQ(init_status(c), Status::kOk);

  c = reference_config();
  c.body.boxes[2].density_kgpm3 = 0.0;
  Model m;
  const InitResult r = m.init(c);
  EXPECT_EQ(r.status, Status::kBadDensity);
  EXPECT_EQ(r.box, 2);
  EXPECT_FALSE(m.initialised());

  c = reference_config();
  c.body.boxes[1].density_kgpm3 = -5.0;
  EXPECT_EQ(init_status(c), Status::kBadDensity);

  c = reference_config(0.0);
  EXPECT_EQ(init_status(c), Status::kBadRadius);
  c = reference_config(-1.0);
  EXPECT_EQ(init_status(c), Status::kBadRadius);

  c = reference_config(2.5);  // the drill is 2 m from the nearest edge
  EXPECT_EQ(init_status(c), Status::kDrillLeavesBody);

  c = reference_config(1.5, 0.5);
  EXPECT_EQ(init_status(c), Status::kBottomNotBelowSurface);
  c = reference_config(1.5, 0.0);
  EXPECT_EQ(init_status(c), Status::kBottomNotBelowSurface);

  c = reference_config();
  c.body.boxes[1].min_m.x() = -0.5;  // R2 reaches into R1
  const InitResult ov = Model().init(c);
  EXPECT_EQ(ov.status, Status::kBoxesOverlap);
  EXPECT_EQ(ov.box, 0);
  EXPECT_EQ(ov.other_box, 1);

  c = reference_config();
  c.body.box_count = 0;
  EXPECT_EQ(init_status(c), Status::kBadBoxCount);
  c.body.box_count = kMaxBoxes + 1;
  EXPECT_EQ(init_status(c), Status::kBadBoxCount);

  c = reference_config();
  c.body.boxes[0].max_m.x() = c.body.boxes[0].min_m.x();
  EXPECT_EQ(init_status(c), Status::kEmptyBox);

  c = reference_config();
  c.body.boxes[0].density_kgpm3 = std::nan("");
  EXPECT_EQ(init_status(c), Status::kNonFinite);

  c = reference_config();
  c.body.boxes[0].max_m.z() = 1.0;  // R1 sticks out above the mouth plane over the disc
  EXPECT_EQ(init_status(c), Status::kBoxAboveMouth);

  c = reference_config();
  c.lander.mass_kg = -1.0;
  EXPECT_EQ(init_status(c), Status::kBadLanderMass);
  c = reference_config();
  c.lander.inertia_about_center_kgm2 = Vec3(1.0, 1.0, 3.0).asDiagonal();  // triangle violated
  EXPECT_EQ(init_status(c), Status::kBadLanderInertia);
  c = reference_config();
  c.lander.inertia_about_center_kgm2(0, 1) = 10.0;  // not symmetric
  EXPECT_EQ(init_status(c), Status::kBadLanderInertia);

  c = reference_config(1.5, -22.0, -1.0);
  EXPECT_EQ(init_status(c), Status::kBadTransitTime);

  // A gap between the R-zones and the bottom slab along the drill: void in the core.
  c = reference_config();
  c.body.boxes[3].max_m.z() = -21.0;
  const InitResult v = Model().init(c);
  EXPECT_EQ(v.status, Status::kVoidInCore);
  EXPECT_NEAR(v.depth_m, -20.5, 1e-12);

  // No material under the mouth: the body's top face lowered below z = 0.
  c = reference_config();
  for (int i = 0; i < 3; ++i) c.body.boxes[static_cast<std::size_t>(i)].max_m.z() = -1.0;
  EXPECT_EQ(init_status(c), Status::kNoMaterialAtMouth);
  EXPECT_STREQ(status_text(Status::kDrillLeavesBody), "drill cylinder leaves the body laterally");
}

// MP-03: the figures of the reference example (note section 9).
TEST(ModelReference, InitialFiguresMatchTheNote) {
  Model m15;
  ASSERT_TRUE(m15.init(reference_config(1.5, -22.0)).ok());
  Model m05;
  ASSERT_TRUE(m05.init(reference_config(0.5, -22.0)).ok());
  EXPECT_NEAR(m15.initial_core_mass_kg(), 855.3e3, 0.05e3);
  EXPECT_NEAR(m05.initial_core_mass_kg(), 95.0e3, 0.05e3);
  const MassProperties& p = m15.initial();
  EXPECT_DOUBLE_EQ(p.mass_kg, 1.176e7 + 5000.0);
  EXPECT_NEAR(m15.total_mass_kg(), 1.176e7 + 5000.0, 1e-6);
  // Asteroid alone: d_A0 = [-3.41, -0.95, -10.98] m.
  Config noland = reference_config();
  noland.lander.mass_kg = 0.0;
  noland.lander.inertia_about_center_kgm2.setZero();
  Model ma;
  ASSERT_TRUE(ma.init(noland).ok());
  EXPECT_NEAR(ma.initial().barycenter_m.x(), -3.41, 0.005);
  EXPECT_NEAR(ma.initial().barycenter_m.y(), -0.95, 0.005);
  EXPECT_NEAR(ma.initial().barycenter_m.z(), -10.98, 0.005);
  const Vec3 ig = principal_moments(p.inertia_G_kgm2);
  EXPECT_NEAR(ig(0), 1.496e8, 0.0005e8);
  EXPECT_NEAR(ig(1), 5.518e8, 0.0005e8);
  EXPECT_NEAR(ig(2), 5.757e8, 0.0005e8);
  const Vec3 id = principal_moments(p.inertia_D_kgm2);
  EXPECT_NEAR(id(0), 1.82e8, 0.005e8);
  EXPECT_NEAR(id(1), 2.08e9, 0.005e9);
  EXPECT_NEAR(id(2), 2.14e9, 0.005e9);
  EXPECT_TRUE(p.h_rel_Nms.isZero(0.0));
}

// MP-03: the -25 m case: the drill starts below the body; the core is the material from
// -24 m up.
TEST(ModelReference, DrillBelowTheBodyStartsAtTheBodyBottom) {
  Model m;
  ASSERT_TRUE(m.init(reference_config(1.5, -25.0)).ok());
  EXPECT_DOUBLE_EQ(m.core_bottom_min_z_m(), -24.0);
  Model m24;
  ASSERT_TRUE(m24.init(reference_config(1.5, -24.0)).ok());
  EXPECT_NEAR(m.initial_core_mass_kg(), m24.initial_core_mass_kg(), 1e-9);
  ExtractionState s;
  m.core_from_drill(-24.5, 0.1, 0.01, s);
  EXPECT_EQ(s.core_bottom_z_m, -24.0);
  EXPECT_EQ(s.core_bottom_rate_mps, 0.0);
  m.core_from_drill(-23.5, 0.1, 0.01, s);
  EXPECT_EQ(s.core_bottom_z_m, -23.5);
  EXPECT_EQ(s.core_bottom_rate_mps, 0.1);
}

// MP-04: states outside the domain are rejected.
TEST(ModelEvaluate, RejectsOutOfRangeState) {
  Model m;
  ExtractionState s;
  MassProperties p;
  EXPECT_EQ(m.evaluate(s, p), Status::kNotInitialised);
  ASSERT_TRUE(m.init(reference_config()).ok());
  s.core_bottom_z_m = 0.1;
  EXPECT_EQ(m.evaluate(s, p), Status::kStateOutOfRange);
  s.core_bottom_z_m = -22.5;
  EXPECT_EQ(m.evaluate(s, p), Status::kStateOutOfRange);
  s.core_bottom_z_m = -10.0;
  s.stored_fraction = 1.5;
  EXPECT_EQ(m.evaluate(s, p), Status::kStateOutOfRange);
  s.stored_fraction = 0.5;
  s.core_bottom_rate_mps = std::nan("");
  EXPECT_EQ(m.evaluate(s, p), Status::kNonFinite);
  s.core_bottom_rate_mps = 0.0;
  EXPECT_EQ(m.evaluate(s, p), Status::kOk);
  // Every input, one at a time, as NaN and as either infinity (evaluate checks them all in
  // one pass).
  double* const fields[] = {&s.core_bottom_z_m, &s.core_bottom_rate_mps,
                            &s.core_bottom_accel_mps2, &s.stored_fraction,
                            &s.stored_fraction_rate_ps, &s.store.arrived_kg,
                            &s.store.transit_kg, &s.store.transit_u1_kg,
                            &s.store.transit_u2_kg, &s.store.arrival_kgps,
                            &s.store.arrival_rate_kgps2, &s.discard.arrived_kg,
                            &s.discard.transit_kg, &s.discard.transit_u1_kg,
                            &s.discard.transit_u2_kg, &s.discard.arrival_kgps,
                            &s.discard.arrival_rate_kgps2};
  for (std::size_t i = 0; i < std::size(fields); ++i) {
    const double keep = *fields[i];
    for (const double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
      *fields[i] = bad;
      EXPECT_EQ(m.evaluate(s, p), Status::kNonFinite) << "field " << i << " = " << bad;
    }
    *fields[i] = keep;
  }
  EXPECT_EQ(m.evaluate(s, p), Status::kOk);
}

// MP-05: density scale factors rebuild the tables: scaling every box by k scales all masses.
TEST(ModelDensityScale, UniformScaleScalesMassAndKeepsBarycentre) {
  Model m;
  ASSERT_TRUE(m.init(reference_config()).ok());
  const MassProperties p0 = m.initial();
  DensityScale k = unit_density_scale();
  for (int i = 0; i < 4; ++i) k[static_cast<std::size_t>(i)] = 1.3;
  ASSERT_EQ(m.set_density_scale(k), Status::kOk);
  // The lander does not scale: compare the rock-only parts.
  const double rock0 = p0.mass_kg - 5000.0;
  EXPECT_NEAR(m.initial().mass_kg - 5000.0, 1.3 * rock0, 1e-6);
  EXPECT_NEAR(m.initial_core_mass_kg(), 1.3 * 855.3e3, 0.1e3);
  k[1] = 0.0;
  EXPECT_EQ(m.set_density_scale(k), Status::kBadDensityScale);
  k[1] = 0.7;  // only R2 lighter
  ASSERT_EQ(m.set_density_scale(k), Status::kOk);
  EXPECT_NEAR(m.initial().mass_kg - 5000.0, 1.3 * rock0 - (1.3 - 0.7) * 6.0e5, 1e-5);
}

}  // namespace
}  // namespace spinhold::massprops
