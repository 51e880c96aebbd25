#include "slope/biaxial.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace demcal::slope {
namespace {

// A regular hexagonal lattice of equal discs, rows along x, touching: the lattice whose
// plane-stress moduli have the closed form of lattice_springs_2d.
BiaxialSpecimen hexagonal_lattice(int columns, int rows, double r) {
  BiaxialSpecimen sp;
  for (int k = 0; k < rows; ++k)
    for (int j = 0; j < columns - (k % 2); ++j) {
      sp.x.push_back(r + 2 * r * j + (k % 2) * r);
      sp.y.push_back(r + k * std::sqrt(3.0) * r);
      sp.radius.push_back(r);
    }
  sp.width = 2 * r * columns;
  sp.height = 2 * r + (rows - 1) * std::sqrt(3.0) * r;
  return sp;
}

// E and nu of a bonded regular hexagonal packing agree with the lattice closed form.
TEST(Biaxial, HexagonalLatticeGivesTheLatticeClosedFormModuli) {
  PackingOptions po;
  po.youngs_modulus = 14e6;
  po.poisson_ratio = 0.2;
  const LatticeSprings springs = lattice_springs_2d(po.youngs_modulus, po.poisson_ratio, po.thickness);
  ASSERT_GT(springs.tangential_ratio, 0.1);
  BiaxialOptions o;
  o.friction = 10;
  o.rolling_friction = 0;
  o.bond_strength = 1e12;        // unbreakable: the lattice stays a lattice
  o.bond_gap_fraction = 0.01;
  o.confining_stresses = {50e3};
  o.axial_strain = 0.004;
  o.modulus_strain = 0.002;
  o.dt_fraction = 0.2;
  o.samples = 100;
  o.consolidation_time = 2.0;
  const BiaxialSpecimen sp = hexagonal_lattice(30, 60, 0.2);
  // Strains from the interior discs (free of the walls' boundary layer: +1.4%, +0.6% here).
  o.strain_from_discs = true;
  const BiaxialTest d = run_biaxial_test(sp, po, o, 50e3);
  EXPECT_NEAR(d.youngs_modulus / po.youngs_modulus, 1.0, 0.03) << d.youngs_modulus;
  EXPECT_NEAR(d.poisson_ratio / po.poisson_ratio, 1.0, 0.03) << d.poisson_ratio;
  // From the walls (the default on random packings, where the interior fit is noisy): the
  // wall contacts and the half-supported edge rows add compliance, -5.5% and -2% on this
  // lattice of 30 x 60 discs (-12% on 16 x 36).
  o.strain_from_discs = false;
  const BiaxialTest t = run_biaxial_test(sp, po, o, 50e3);
  EXPECT_LT(t.consolidation_error, 0.01);
  EXPECT_NEAR(t.youngs_modulus / po.youngs_modulus, 0.945, 0.03) << t.youngs_modulus;
  EXPECT_NEAR(t.poisson_ratio / po.poisson_ratio, 1.0, 0.05) << t.poisson_ratio;
  EXPECT_EQ(t.bonds_broken, 0);
  // The confinement holds: sigma_3 stays at its target while sigma_1 rises (within 0.5% in the
  // slow initial loading; the default servo of 0.25 s lags by ~3% at the tenfold rate after it).
  EXPECT_NEAR(t.sigma3[t.sigma3.size() / 4] / 50e3, 1.0, 0.005);
  EXPECT_NEAR(t.sigma3.back() / 50e3, 1.0, 0.05);
  EXPECT_GT(t.sigma1.back(), 50e3 + 0.5 * po.youngs_modulus * 0.004);
  // The faster loading option (alpha 0.1, servo 0.1 s past the modulus strain) holds sigma_3 on
  // this stiffest of specimens within 1.5% at every sample of that loading (the lag after the
  // tenfold speed-up peaks at 1.1%, at 2.5% with the default servo; a servo that rang would swing
  // past it) and within 0.5% at its end, and leaves E and nu, read before it, as they were (a
  // servo of 0.05 s through the whole test rings here and never consolidates: docs/material-rate.md).
  BiaxialOptions fast = o;
  fast.loading_local_damping = 0.1;
  fast.loading_servo_time = 0.1;
  const BiaxialTest f = run_biaxial_test(sp, po, fast, 50e3);
  double worst = 0;
  int loading_samples = 0;
  for (size_t k = 0; k < f.sigma3.size(); ++k)
    if (f.axial_strain[k] > 1.05 * o.modulus_strain) worst = std::max(worst, std::abs(f.sigma3[k] / 50e3 - 1)), ++loading_samples;
  EXPECT_GT(loading_samples, 20);
  EXPECT_LT(worst, 0.015);
  EXPECT_NEAR(f.sigma3.back() / 50e3, 1.0, 0.005);
  EXPECT_EQ(f.youngs_modulus, t.youngs_modulus);
  EXPECT_EQ(f.poisson_ratio, t.poisson_ratio);
}

}  // namespace
}  // namespace demcal::slope

namespace demcal::slope {
namespace {

// The envelope of peaks that lie on Mohr-Coulomb lines: sigma_1 = sigma_3 Kp + 2 c sqrt(Kp),
// Kp = tan^2(45 + phi / 2). Every specimen on the same line gives that line and no spread; a
// specimen each on its own line gives the spread of their c and phi over sqrt(n) as the SE.
BiaxialResult on_lines(const std::vector<std::pair<double, double>>& c_phi, const std::vector<double>& levels) {
  BiaxialResult r;
  for (size_t k = 0; k < c_phi.size(); ++k)
    for (double s3 : levels) {
      const double kp = std::pow(std::tan(M_PI / 4 + c_phi[k].second * M_PI / 360), 2);
      BiaxialTest t;
      t.packing = static_cast<int>(k);
      t.confining_stress = s3;
      t.peak_deviator = s3 * kp + 2 * c_phi[k].first * std::sqrt(kp) - s3;
      t.peak_sigma3 = t.residual_sigma3 = s3;
      // The residual on the line (c / 2, phi - 6 deg): softened bonds, as a bonded packing's.
      const double kr = std::pow(std::tan(M_PI / 4 + (c_phi[k].second - 6) * M_PI / 360), 2);
      t.residual_deviator = s3 * kr + c_phi[k].first * std::sqrt(kr) - s3;
      r.tests.push_back(t);
    }
  summarize_biaxial(r, levels);
  return r;
}

TEST(Biaxial, EnvelopeOfPeaksOnAMohrCoulombLineIsThatLineWithItsSpreadAsTheError) {
  const std::vector<double> levels = {10e3, 30e3, 60e3};
  const BiaxialResult same = on_lines({{10e3, 30}, {10e3, 30}, {10e3, 30}}, levels);
  EXPECT_NEAR(same.cohesion, 10e3, 1e-6);
  EXPECT_NEAR(same.friction_deg, 30, 1e-9);
  EXPECT_NEAR(same.cohesion_std_error, 0, 1e-6);
  EXPECT_NEAR(same.residual_cohesion, 5e3, 1e-6);  // the residuals' own line
  EXPECT_NEAR(same.residual_friction_deg, 24, 1e-9);
  ASSERT_EQ(same.peak_deviator.size(), 3u);
  EXPECT_EQ(same.peak_deviator[1].n, 3);
  const BiaxialResult apart = on_lines({{8e3, 28}, {10e3, 30}, {12e3, 32}}, levels);
  EXPECT_NEAR(apart.cohesion_std_error, 2e3 / std::sqrt(3.0), 1e-6);   // sd 2 kPa over sqrt(3)
  EXPECT_NEAR(apart.friction_std_error_deg, 2 / std::sqrt(3.0), 1e-9);
  // The pooled line is the mean of the three lines' q(sigma_3), so its slope is their mean
  // slope: phi = 30.07 deg (the s-t fit of before leaned to the steep line's larger mean
  // stresses: 31.0 deg).
  EXPECT_NEAR(apart.friction_deg, 30.07, 0.01);
  // One specimen: an envelope, but no spread to state.
  const BiaxialResult one = on_lines({{10e3, 30}}, levels);
  EXPECT_NEAR(one.cohesion, 10e3, 1e-6);
  EXPECT_TRUE(std::isnan(one.cohesion_std_error));
  // One level: no envelope at all.
  EXPECT_TRUE(std::isnan(on_lines({{10e3, 30}, {12e3, 32}}, {30e3}).cohesion));
  EXPECT_TRUE(std::isnan(on_lines({{10e3, 30}, {12e3, 32}}, {30e3}).residual_cohesion));
}


// The servo's lag: every peak lies on the line at the sigma_3 measured at the walls, which
// stands above its target by a few kPa (as at the default rate). The envelope is that line;
// against the targets the same peaks would read about 7 kPa of extra cohesion. A level
// without a measured sigma_3 does not count, and one level left gives no envelope.
TEST(Biaxial, EnvelopeIsFittedAtTheMeasuredConfiningStress) {
  const double c = 5e3, phi = 32, kp = std::pow(std::tan(M_PI / 4 + phi * M_PI / 360), 2);
  const std::vector<double> levels = {10e3, 30e3, 60e3}, lag = {8e3, 5e3, 4e3};
  BiaxialResult r;
  for (int k = 0; k < 3; ++k)
    for (size_t l = 0; l < levels.size(); ++l) {
      BiaxialTest t;
      t.packing = k;
      t.confining_stress = levels[l];
      t.peak_sigma3 = levels[l] + lag[l] + 500.0 * k;  // a little scatter within the level
      t.peak_deviator = 2 * c * std::sqrt(kp) + (kp - 1) * t.peak_sigma3;
      t.residual_sigma3 = t.peak_sigma3;
      t.residual_deviator = (kp - 1) * t.residual_sigma3;  // cohesionless residual
      r.tests.push_back(t);
    }
  summarize_biaxial(r, levels);
  EXPECT_NEAR(r.cohesion, c, 1e-6);
  EXPECT_NEAR(r.friction_deg, phi, 1e-9);
  EXPECT_NEAR(r.residual_cohesion, 0, 1e-6);
  ASSERT_EQ(r.peak_sigma3.size(), 3u);
  EXPECT_NEAR(r.peak_sigma3[0].mean, 18.5e3, 1e-6);  // 10 + 8 kPa of lag + the mean 0.5 kPa
  // The same peaks against their targets: a steeper intercept, read as cohesion.
  BiaxialResult at_target = r;
  for (auto& t : at_target.tests) t.peak_sigma3 = t.confining_stress;
  at_target.peak_deviator.clear(), at_target.peak_sigma3.clear();
  summarize_biaxial(at_target, levels);
  EXPECT_GT(at_target.cohesion, c + 5e3);
  // Only the 10 kPa level measured: no envelope, and no sigma_3 stated for the others.
  BiaxialResult one = r;
  for (auto& t : one.tests)
    if (t.confining_stress > 10e3) t.peak_sigma3 = NAN;
  one.peak_deviator.clear(), one.peak_sigma3.clear();
  summarize_biaxial(one, levels);
  EXPECT_TRUE(std::isnan(one.cohesion));
  EXPECT_TRUE(std::isnan(one.peak_sigma3[1].mean));
}

// Peaks scattered about one Mohr-Coulomb line as the slope material's do (sd 11 kPa in q, eight
// specimens at 10, 30 and 60 kPa): over many such checks the envelope's mean is the line. The
// s-t fit it replaced came out at c = 9.33 kPa, phi = 30.49 deg on 4,000 such draws (a
// throwaway simulation): a bias that more specimens do not remove (the scatter moves s and t
// alike).
TEST(Biaxial, EnvelopeOfScatteredPeaksIsUnbiased) {
  const double c = 10e3, phi = 30, kp = std::pow(std::tan(M_PI / 4 + phi * M_PI / 360), 2);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> scatter(0, 11e3);
  double sum_c = 0, sum_phi = 0;
  const int draws = 2000;
  for (int d = 0; d < draws; ++d) {
    BiaxialResult r;
    for (int k = 0; k < 8; ++k)
      for (double s3 : {10e3, 30e3, 60e3}) {
        BiaxialTest t;
        t.packing = k;
        t.confining_stress = s3;
        t.peak_deviator = s3 * (kp - 1) + 2 * c * std::sqrt(kp) + scatter(rng);
        t.peak_sigma3 = s3;
        r.tests.push_back(t);
      }
    summarize_biaxial(r, {10e3, 30e3, 60e3});
    sum_c += r.cohesion, sum_phi += r.friction_deg;
  }
  // One check's sd is 1.4 kPa and 0.9 deg, so the means' SE is 0.03 kPa and 0.02 deg; the
  // tolerance leaves room for the nonlinearity of c(A, B) (+0.07 kPa at this scatter).
  EXPECT_NEAR(sum_c / draws, c, 0.2e3);
  EXPECT_NEAR(sum_phi / draws, phi, 0.1);
}

// One specimen of the slope's recipe (radii 0.1-0.3 m, seed 1001, the default specimen size).
BiaxialSpecimen slope_recipe_specimen() {
  PackingOptions po;
  po.seed = 1001;
  BiaxialOptions o;
  o.packings = 1;
  auto specimens = settle_biaxial_specimens(po, 0.1, 0.3, o);
  if (specimens.size() != 1) throw std::runtime_error("expected one settled specimen");
  return specimens[0];
}

// A settled specimen of the slope's recipe (the calibrated material's springs, softer than the
// settling's) has centimetre gaps at its walls: the consolidation closes them and reaches even
// the lowest confining stress of the strength test, 10 kPa, within its tolerance. (With the
// proportional-integral servo alone and 3 s the stress at a wall stayed near zero, 0.93 off,
// and E at 10 kPa was 0.46 MPa against 9 MPa at 30 kPa.)
TEST(Biaxial, ConsolidationReachesTheLowestConfiningStressOfTheStrengthTest) {
  const BiaxialSpecimen specimen = slope_recipe_specimen();
  BiaxialOptions o;
  PackingOptions springs;
  springs.normal_stiffness = 2.707e7;  // the default calibration before the fix (its springs showed the fault)
  springs.tangential_ratio = 0.367;
  o.friction = 0.58;
  o.rolling_friction = 0.045;
  o.bond_strength = 90e3;
  o.bond_tensile_ratio = 2;
  o.axial_strain = 2 * o.modulus_strain;  // only the initial loading: E, not the peak
  double modulus[2];
  int k = 0;
  for (double sigma3 : {10e3, 30e3}) {
    const BiaxialTest t = run_biaxial_test(specimen, springs, o, sigma3);
    EXPECT_LT(t.consolidation_error, o.consolidation_tolerance) << sigma3;
    EXPECT_GT(t.bonds_at_start, 800) << sigma3;
    modulus[k++] = t.youngs_modulus;
  }
  EXPECT_GT(modulus[0], 0.5 * modulus[1]) << modulus[0] << " Pa at 10 kPa, " << modulus[1] << " Pa at 30 kPa";
}

// The loading servo of 0.1 s holds sigma_3 through the peak: at 0.5%/s (alpha 0.1 past the
// modulus strain) a bonded specimen of the calibrated Table 3 material peaks with sigma_3 within
// 15% of a 10 kPa target (10.9 kPa), where a loading servo of 0.25 s (the default's, here at
// alpha 0.1 too) let it stand at 19.0 kPa (docs/material-rate.md, "What made 0.5%/s too fast": the
// peak then carries that history, which no correction of its abscissa takes back).
TEST(Biaxial, ServoHoldsTheConfiningStressThroughThePeak) {
  const BiaxialSpecimen specimen = slope_recipe_specimen();
  BiaxialOptions o;
  PackingOptions springs;
  springs.normal_stiffness = 3.07e7;  // the committed calibration of 2026-12-24 (a2b9568)
  springs.tangential_ratio = 0.343;
  o.friction = 0.58;
  o.rolling_friction = 0.202;
  o.bond_strength = 52.8e3;
  o.bond_tensile_ratio = 2;
  o.axial_strain = 0.06;  // past the peak (1-4% on this material)
  o.loading_local_damping = 0.1;
  o.loading_servo_time = 0.1;
  const BiaxialTest held = run_biaxial_test(specimen, springs, o, 10e3);
  ASSERT_LT(held.peak_axial_strain, 0.9 * o.axial_strain) << "no peak before the end";
  EXPECT_NEAR(held.peak_sigma3 / 10e3, 1.0, 0.15) << held.peak_sigma3;
  BiaxialOptions slow_servo = o;
  slow_servo.loading_servo_time = 0.25;
  const BiaxialTest lagged = run_biaxial_test(specimen, springs, slow_servo, 10e3);
  ASSERT_LT(lagged.peak_axial_strain, 0.9 * o.axial_strain) << "no peak before the end";
  EXPECT_GT(lagged.peak_sigma3 / 10e3, 1.4) << lagged.peak_sigma3;
}

}  // namespace
}  // namespace demcal::slope
