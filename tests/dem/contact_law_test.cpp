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

TEST(ContactLaw, TangentialForceOfADraggedContactSaturatesAtTheCap) {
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
  const double m_min = units::disk_mass(0.8);  // 0.64: rho = 4/pi, d = 0.8
  EXPECT_NEAR(default_time_step(law, m_min), 0.08, 1e-12);
  // Closed form for the paper's law (kn 1, kt 0.5, gamma_n 0.5): the pair's reduced mass 0.32,
  // the tangential mode omega = sqrt(3 kt / m_eff) = 2.1651 the stiffest, z = gamma / (2 omega):
  // 2 / omega (sqrt(1 + z^2) - z) = 0.82323177 (evaluated by hand, not by the code).
  EXPECT_NEAR(stable_time_step(law, m_min), 0.8232317746, 1e-9);
}

/// Largest excursion of four disks in a periodic ring (each overlapping both neighbours) over
/// `steps` velocity-Verlet steps of dt, started in the ring's stiffest (alternating) mode.
double ring_excursion(double dt, int steps) {
  LinearSpringDashpot law;
  law.kt = 0.0, law.gamma_n = 0.0, law.gamma_t = 0.0;
  const double v = 1e-4;
  std::vector<Disk> disks;
  for (int k = 0; k < 4; ++k) disks.push_back({0.375 + 0.75 * k, 5.0, 0.8, k % 2 ? -v : v});
  System s = free_disks(disks, 3.0, law, dt);
  std::vector<double> x0(s.grains.x.begin(), s.grains.x.begin() + 4);
  double largest = 0;
  for (int n = 0; n < steps; ++n) {
    step(s);
    for (int k = 0; k < 4; ++k) {
      double dx = s.grains.x[k] - x0[k];
      dx -= 3.0 * std::round(dx / 3.0);
      largest = std::max(largest, std::abs(dx));
    }
    if (largest > 0.1) break;  // contact lost: unstable
  }
  return largest;
}

TEST(ContactLaw, VerletIsStableJustBelowTheBoundAndUnstableJustAbove) {
  // Four equal disks in a ring, each pressed into both neighbours, have an alternating mode of
  // omega^2 = 4 kn / m: that of one pair (omega^2 = kn / m_eff, m_eff = m / 2) with twice the
  // stiffness, so stable_time_step of the doubled law is this ring's bound. Velocity Verlet is
  // stable for omega dt < 2: at 0.98 of the bound the mode's amplitude (v / omega ~ 4e-5)
  // stays bounded; at 1.02 it grows ~20% a step and the ring flies apart.
  LinearSpringDashpot doubled;
  doubled.kn = 2.0, doubled.kt = 0.0, doubled.gamma_n = 0.0, doubled.gamma_t = 0.0;
  const double bound = stable_time_step(doubled, units::disk_mass(0.8));
  EXPECT_NEAR(bound, std::sqrt(units::disk_mass(0.8) / 1.0), 1e-12);  // 2 / sqrt(4 kn / m)
  const double amplitude = 1e-4 / std::sqrt(4.0 / units::disk_mass(0.8));
  // Below the bound Verlet's position amplitude is v / omega / sqrt(1 - (omega dt / 2)^2):
  // 5.03 x amplitude at omega dt = 1.96, constant in time (1% for the phase sampling).
  EXPECT_NEAR(ring_excursion(0.98 * bound, 20000), amplitude / std::sqrt(1 - 0.98 * 0.98), 0.01 * 5.03 * amplitude);
  EXPECT_GT(ring_excursion(1.02 * bound, 2000), 100.0 * amplitude);
}

TEST(ContactLaw, PressedDisksStickThenSlideAtTheCoulombRatio) {
  // Through step(): a ring of four disks pressed into both neighbours (overlap 0.05), disks
  // 0 and 2 sent up and 1 and 3 down at v: each contact shears at 2v across its normal. First
  // it sticks: the spring is the contact points' relative travel, lambda = 2 v t at early
  // times; then kt lambda reaches mu_g F_n and the contact slides at exactly that ratio.
  LinearSpringDashpot law;
  law.gamma_n = 0.0;
  const double v = 0.08, dt = 0.02;
  std::vector<Disk> disks;
  for (int k = 0; k < 4; ++k) disks.push_back({0.375 + 0.75 * k, 5.0, 0.8, 0.0, k % 2 ? -v : v});
  System s = free_disks(disks, 3.0, law, dt);
  double largest_ratio = 0;
  int first_slide = -1;
  for (int n = 1; n <= 400; ++n) {
    step(s);
    const auto springs = testing::springs_of(s);
    ASSERT_EQ(springs.size(), 4u) << "step " << n;
    double dx = s.grains.x[1] - s.grains.x[0];
    dx -= 3.0 * std::round(dx / 3.0);
    const double dy = s.grains.y[1] - s.grains.y[0];
    const double fn = law.kn * (0.8 - std::hypot(dx, dy));
    const double lambda = std::abs(std::get<2>(springs.front()));
    if (n == 3) {  // stick: the spring is the relative travel
      EXPECT_NEAR(lambda, 2 * v * n * dt, 0.05 * 2 * v * n * dt);
    }
    const double ratio = law.kt * lambda / fn;
    largest_ratio = std::max(largest_ratio, ratio);
    if (first_slide < 0 && ratio > law.mu_g * (1 - 1e-9)) first_slide = n;
  }
  EXPECT_GT(first_slide, 3);                              // it stuck first
  EXPECT_NEAR(largest_ratio, law.mu_g, 1e-9 * law.mu_g);  // then slid at the cap, never beyond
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
