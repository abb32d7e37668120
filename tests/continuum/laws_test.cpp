// Local laws (Eqs. 5, 6, 8, 11-12) and the Barker-Gray well-posedness diagnostic.
#include "continuum/laws.hpp"

#include <gtest/gtest.h>

#include "continuum/fluidity.hpp"

namespace gouge::continuum {
namespace {

TEST(Laws, FrictionAndDilatancyInvertExactly) {
  const FrictionLaw mu;
  const DilatancyLaw phi;
  for (double I : {1e-5, 1e-3, 1e-2, 0.1, 0.5}) {
    EXPECT_NEAR(inertial_number_for(mu, friction(mu, I)), I, 1e-12 * I);
    EXPECT_NEAR(inertial_number_for_porosity(phi, porosity(phi, I)), I, 1e-12 * I);
  }
  EXPECT_DOUBLE_EQ(inertial_number_for(mu, 0.2), 0.0);  // below yield
  EXPECT_NEAR(friction(mu, 1e-2), 0.258 + 0.85 * std::pow(1e-2, 0.81), 1e-15);
  // The paper's numbers, typed from the paper: Eq. 5 at I = 1e-2 and Eq. 8 at I = 0.1.
  EXPECT_NEAR(friction(mu, 1e-2), 0.27839008, 1e-8);
  EXPECT_NEAR(porosity(phi, 0.1), 0.1858 + 0.224 * 0.14125375, 1e-8);
}

TEST(Laws, CriticalInertialNumberFromEq11) {
  // phi^-1(phi_qs + 3.2e-3) = (3.2e-3 / 0.224)^(1/0.85) = 6.75e-3; the paper rounds to 6e-3.
  const Laws laws;
  EXPECT_NEAR(critical_inertial_number(laws), 6.75e-3, 0.01e-3);
}

TEST(Laws, SbcLawShiftsInertialNumberWithNormalStress) {
  // Eq. 6 at mu = 0.28, N = 1e-3: I = I0 [1 + 0.17 * 1e-3^0.3 / 0.022].
  const Laws laws;
  const double i0 = inertial_number_for(laws.friction, 0.28);
  EXPECT_NEAR(sbc_inertial_number(laws, 0.28, 1e-3), i0 * (1 + 0.17 * std::pow(1e-3, 0.3) / 0.022), 1e-15);
  EXPECT_GT(sbc_inertial_number(laws, 0.28, 1e-3), sbc_inertial_number(laws, 0.28, 1e-6));
}

TEST(Laws, BarkerGrayChangesSignNearTwoPerMille) {
  // C(I) > 0 (ill-posed) below I ~ 2.05e-3 for the paper's Eq. 5, C < 0 above.
  const FrictionLaw mu;
  double lo = 1e-5, hi = 1e-1;
  ASSERT_GT(well_posedness(mu, lo), 0.0);
  ASSERT_LT(well_posedness(mu, hi), 0.0);
  for (int k = 0; k < 100; ++k) {
    const double mid = std::sqrt(lo * hi);
    (well_posedness(mu, mid) > 0 ? lo : hi) = mid;
  }
  EXPECT_NEAR(lo, 2.05e-3, 0.05e-3);
}

TEST(Laws, LocalizingLawHasItsMinimumAtTheCriticalInertialNumber) {
  Laws laws;
  ModelSpec model;
  model.kind = ModelKind::localizing;
  const LocalLaw law = local_law(laws, model);
  const double ic = critical_inertial_number(laws);
  EXPECT_NEAR(local_friction(law, 0.0), 0.258 + model.dilatancy_barrier, 1e-12);
  EXPECT_GT(local_friction(law, 0.3 * ic), local_friction(law, ic));  // softening below I_c
  EXPECT_GT(local_friction(law, 3.0 * ic), local_friction(law, ic));  // Eq. 5 above I_c
  EXPECT_DOUBLE_EQ(local_friction(law, 2.0 * ic), friction(laws.friction, 2.0 * ic));
}

}  // namespace
}  // namespace gouge::continuum
