// Contact law (Eqs. 1-2): analytic restitution, sticking and sliding, momentum balance.
#include "dem/contact_law.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_systems.hpp"

namespace gouge::dem {
namespace {

using testing::Disk;
using testing::free_disks;

// Head-on collision of two mean disks; returns |v_rel after| / |v_rel before|.
double simulated_restitution(const LinearSpringDashpot& law, double dt) {
  const double v0 = 1e-2;
  System s = free_disks({{5.0, 5.0, 1.0, +0.5 * v0}, {6.0 + 1e-9, 5.0, 1.0, -0.5 * v0}}, 40.0, law, dt);
  for (int k = 0; k < 200000; ++k) {
    step(s);
    const double gap = s.box.min_image(s.grains.x[1] - s.grains.x[0]) - 1.0;
    if (gap > 0.05) break;
  }
  return (s.grains.vx[1] - s.grains.vx[0]) / v0;
}

TEST(ContactLaw, RestitutionMatchesLinearDashpotAsWritten) {
  // Eq. 1 as written: e = exp(-pi beta / omega); two unit-mass disks, m_eff = 1/2.
  LinearSpringDashpot law;
  law.allow_attraction = true;
  const double e = restitution(law, 0.5);
  EXPECT_NEAR(e, 0.569, 0.001);  // the value quoted beside Table 1's gamma_n = 0.5
  // dt = 1e-3 resolves the ~2.2 t0 contact with ~2000 steps: discretisation error << 1%.
  EXPECT_NEAR(simulated_restitution(law, 1e-3), e, 0.01 * e);
  law.gamma_n = 1.0;
  EXPECT_NEAR(restitution(law, 0.5), 0.305, 0.001);  // the paper's "about 0.3"
  EXPECT_NEAR(simulated_restitution(law, 1e-3), restitution(law, 0.5), 0.01 * restitution(law, 0.5));
}

TEST(ContactLaw, RestitutionWithNonAttractiveClampIsAnalytic) {
  LinearSpringDashpot law;  // default clamps F_n >= 0
  const double e = restitution(law, 0.5);
  EXPECT_GT(e, 0.569);  // ending at F_n = 0 loses less energy than Eq. 1 as written
  EXPECT_NEAR(simulated_restitution(law, 1e-3), e, 0.01 * e);
}

TEST(ContactLaw, FromRestitutionRoundTrip) {
  const double m_eff = 0.5;
  for (double e : {0.1, 0.3, 0.57, 0.9, 1.0}) {
    const auto law = from_restitution(e, 2.0, m_eff);
    EXPECT_NEAR(restitution(law, m_eff), e, 1e-12);
    EXPECT_NEAR(collision_time(law, m_eff), 2.0, 1e-12);
  }
  EXPECT_THROW(from_restitution(1.5, 2.0, m_eff), std::invalid_argument);
  EXPECT_THROW(from_restitution(0.0, 2.0, m_eff), std::invalid_argument);
  EXPECT_THROW(from_restitution(0.5, -1.0, m_eff), std::invalid_argument);
}

TEST(ContactLaw, TangentialSpringSticksBelowCapAndSlidesAtCap) {
  LinearSpringDashpot law;
  const double fn = 0.1;  // cap mu_g fn = 0.05
  // Sticking: the spring grows with kt * lambda.
  auto stick = tangential_force(law, 0.0, 0.01, 1.0, fn, 0.5);
  EXPECT_FALSE(stick.sliding);
  EXPECT_DOUBLE_EQ(stick.displacement, 0.01);
  EXPECT_DOUBLE_EQ(stick.force, law.kt * 0.01);
  // Sliding: force equals the cap with the sign of the trial force; spring reset to the cap.
  auto slide = tangential_force(law, 0.09, 0.05, 1.0, fn, 0.5);
  EXPECT_TRUE(slide.sliding);
  EXPECT_DOUBLE_EQ(slide.force, law.mu_g * fn);
  EXPECT_DOUBLE_EQ(law.kt * slide.displacement, law.mu_g * fn);
  auto back = tangential_force(law, -0.09, -0.05, 1.0, fn, 0.5);
  EXPECT_DOUBLE_EQ(back.force, -law.mu_g * fn);
}

TEST(ContactLaw, SlidingDiskOnDiskReachesCoulombRatio) {
  // Two overlapping disks pressed together, one dragged tangentially: the tangential force
  // saturates at mu_g F_n; a slow drag first sticks (F_t = kt lambda).
  LinearSpringDashpot law;
  const double fn = 0.02;
  EXPECT_NEAR(tangential_force(law, 0.0, 1e-4, 0.08, fn, 0.5).force, law.kt * 1e-4 * 0.08, 1e-15);
  double lambda = 0.0, force = 0.0;
  for (int k = 0; k < 10000; ++k) {
    auto t = tangential_force(law, lambda, 1e-3, 0.08, fn, 0.5);
    lambda = t.displacement;
    force = t.force;
  }
  EXPECT_DOUBLE_EQ(force, law.mu_g * fn);
}

TEST(ContactLaw, ObliqueFrictionalImpactConservesMomentum) {
  // Linear momentum and angular momentum about the pair's centre of mass (orbital + spin)
  // are conserved by pairwise, equal-and-opposite contact forces at the contact point.
  LinearSpringDashpot law;
  law.gamma_t = 0.3;
  System s = free_disks({{5.0, 5.0, 1.1, 0.02, 0.005, 0.01}, {6.0, 5.4, 0.9, -0.01, -0.004, -0.03}}, 40.0, law, 0.01);
  auto angular = [](const System& q) {
    const auto& g = q.grains;
    const double m = g.mass[0] + g.mass[1];
    const double xc = (g.mass[0] * g.x[0] + g.mass[1] * g.x[1]) / m, yc = (g.mass[0] * g.y[0] + g.mass[1] * g.y[1]) / m;
    double l = 0;
    for (int i = 0; i < 2; ++i)
      l += g.mass[i] * ((g.x[i] - xc) * g.vy[i] - (g.y[i] - yc) * g.vx[i]) + g.omega[i] / g.inv_inertia[i];
    return l;
  };
  const double px = testing::momentum_x(s), py = testing::momentum_y(s), l0 = angular(s);
  bool touched = false;
  for (int k = 0; k < 20000; ++k) {
    step(s);
    touched |= s.last_contacts.contacts > 0;
  }
  ASSERT_TRUE(touched);
  EXPECT_NEAR(testing::momentum_x(s), px, 1e-15);
  EXPECT_NEAR(testing::momentum_y(s), py, 1e-15);
  // Forces are equal and opposite and the lever arms add up to the centre distance, so each
  // kick leaves L unchanged; only rounding remains: positions ~5 d carry 1e-15 absolute error,
  // times momenta 1e-2, against L ~ 1e-3, accumulated over 2e4 steps: below 1e-9 relative.
  // (With the arms at R instead of R - delta/2 the error is 4e-2.)
  EXPECT_NEAR(angular(s), l0, 1e-9 * std::abs(l0));
  EXPECT_GT(std::abs(s.grains.omega[0] - 0.01), 1e-4);  // friction did act
}

TEST(ContactLaw, StableTimeStepBoundAndDefault) {
  LinearSpringDashpot law;
  const double m_min = units::disk_mass(0.8);
  EXPECT_NEAR(default_time_step(law, m_min), 0.08, 1e-12);
  const double bound = stable_time_step(law, m_min);
  EXPECT_GT(bound, 0.5);
  EXPECT_LT(bound, 1.0);
}

TEST(ContactLaw, CoulombResetWithTangentialDampingCapsSpringPlusDashpot) {
  // As LAMMPS' gran/hooke/history: after a reset, spring and dashpot together give the capped
  // force, kt lambda + gamma_t m_eff v_t = mu_g F_n (the spring alone no longer equals the cap).
  LinearSpringDashpot law;
  law.gamma_t = 0.4;
  const double fn = 0.1, m_eff = 0.5, v_t = 0.05;
  const auto slide = tangential_force(law, 0.09, v_t, 1.0, fn, m_eff);
  ASSERT_TRUE(slide.sliding);
  EXPECT_DOUBLE_EQ(slide.force, law.mu_g * fn);
  EXPECT_NEAR(law.kt * slide.displacement + law.gamma_t * m_eff * v_t, law.mu_g * fn, 1e-15);
  EXPECT_NEAR(slide.displacement, (0.05 - 0.4 * 0.5 * 0.05) / 0.5, 1e-15);  // 0.08, literal
  // Kept sliding at the same speed over a zero step, the contact stays exactly at the cap.
  const auto again = tangential_force(law, slide.displacement, v_t, 0.0, fn, m_eff);
  EXPECT_NEAR(again.force, law.mu_g * fn, 1e-15);
}

}  // namespace
}  // namespace gouge::dem
