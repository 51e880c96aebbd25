#include "core/timestep.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace demcal {
namespace {

constexpr double kPi = std::numbers::pi;

Material material(const char* name, double k, double density = 2650) {
  Material m;
  m.name = name;
  m.normal_stiffness = k;
  m.density = density;
  return m;
}

ContactLaw hertz_law() {
  ContactModelChoice c;
  c.normal = NormalModel::hertz;
  c.tangential = TangentialModel::mindlin;
  return ContactLaw(c);
}

// linear: t_crit = sqrt(m_min / k_max), stable below 2 sqrt(m_min / 2 / k_max) = sqrt(2) t_crit.
TEST(TimeStep, LinearIsRootOfLightestMassOverStiffestPair) {
  MaterialTable mt;
  const int soft = mt.add(material("soft", 1e6)), stiff = mt.add(material("stiff", 4e6));
  mt.finalize();
  Particles<2> p;
  p.add({0, 0}, 0.1, 2.0, 0.01, soft);
  p.add({1, 0}, 0.1, 0.5, 0.01, stiff);  // the lightest body
  p.add({2, 0}, 0.1, 3.0, 0.01, stiff);
  const auto est = estimate_time_step<2>(p, {}, mt, ContactLaw{}, 1.0, {});
  const double k_max = mt.pair(stiff, stiff).normal_stiffness;  // 4e6: stiff against stiff
  EXPECT_DOUBLE_EQ(k_max, 4e6);
  EXPECT_NEAR(est.critical, std::sqrt(0.5 / 4e6), 1e-15);
  EXPECT_NEAR(est.stability_limit, std::sqrt(2.0) * est.critical, 1e-15);
  EXPECT_DOUBLE_EQ(est.lightest_mass, 0.5);
  EXPECT_EQ(est.basis, "sqrt(m_min / k_n)");
  EXPECT_EQ(est.hertz_duration, 0.0);
}

// Only materials of moving particles and their partners enter: a rigid material that no
// moving body touches (fixed particles against fixed particles, a wall not listed) leaves the
// step alone, while a listed wall or a fixed particle is a partner of the moving ones.
TEST(TimeStep, RigidMaterialsOnlyCountAsPartnersOfMovingBodies) {
  MaterialTable mt;
  const int rock = mt.add(material("rock", 1e6)), steel = mt.add(material("steel", 1e9)), wall = mt.add(material("wall", 1e12));
  mt.finalize();
  Particles<3> p;
  p.add({0, 0, 0}, 0.1, 1.0, 0.004, rock);
  const auto alone = estimate_time_step<3>(p, {}, mt, ContactLaw{}, 1.0, {});
  EXPECT_NEAR(alone.critical, std::sqrt(1.0 / 1e6), 1e-15);  // rock on rock only
  p.add({1, 0, 0}, 0.1, 1.0, 0.004, steel, Motion::fixed);
  p.add({2, 0, 0}, 0.1, 1.0, 0.004, steel, Motion::fixed);
  const auto with_fixed = estimate_time_step<3>(p, {}, mt, ContactLaw{}, 1.0, {});
  // rock against steel (series springs x 2), not steel against steel.
  const double k_rs = 2 * 1e6 * 1e9 / (1e6 + 1e9);
  EXPECT_NEAR(with_fixed.critical, std::sqrt(1.0 / k_rs), 1e-15);
  const auto with_wall = estimate_time_step<3>(p, {}, mt, ContactLaw{}, 1.0, {wall});
  EXPECT_NEAR(with_wall.critical, std::sqrt(1.0 / (2 * 1e6 * 1e12 / (1e6 + 1e12))), 1e-15);
}

// A clump's members move with the clump: they count with its mass, not their own.
TEST(TimeStep, ClumpMembersCountWithTheClumpsMass) {
  MaterialTable mt;
  const int rock = mt.add(material("rock", 1e6));
  mt.finalize();
  Particles<3> p;
  const int a = p.add({0, 0, 0}, 0.1, 0.1, 0.0004, rock), b = p.add({0.2, 0, 0}, 0.1, 0.1, 0.0004, rock);
  Clump<3> c;
  c.members = {a, b};
  c.mass = 5.0;
  c.inv_mass = 0.2;
  for (int i : c.members) p.body[i] = 0, p.inv_mass[i] = 0.2;
  p.add({1, 0, 0}, 0.1, 8.0, 0.03, rock);  // a free sphere heavier than the clump
  const auto est = estimate_time_step<3>(p, {c}, mt, ContactLaw{}, 1.0, {});
  EXPECT_DOUBLE_EQ(est.lightest_mass, 5.0);
  EXPECT_NEAR(est.critical, std::sqrt(5.0 / 1e6), 1e-15);
}

TEST(TimeStep, NothingMovingHasNoLimit) {
  MaterialTable mt;
  const int rock = mt.add(material("rock", 1e6));
  mt.finalize();
  Particles<2> p;
  p.add({0, 0}, 0.1, 1.0, 0.01, rock, Motion::fixed);
  const auto est = estimate_time_step<2>(p, {}, mt, ContactLaw{}, 1.0, {rock});
  EXPECT_TRUE(std::isinf(est.critical));
  EXPECT_TRUE(std::isinf(est.stability_limit));
  EXPECT_EQ(est.basis, "no moving bodies");
}

// Hertz: F = 4/3 E* sqrt(R*) d^(3/2); energy gives d_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) and
// the duration t_c = 2 I d_max / v with I = int_0^1 (1 - x^(5/2))^(-1/2) dx = (2/5) B(2/5, 1/2),
// i.e. t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5) (Johnson, Contact Mechanics, eq. 11.24).
TEST(TimeStep, HertzImpactDurationAndOverlapInClosedForm) {
  const double m = 0.02, r = 0.01, e = 5e7, v = 0.7;
  const double d_max = std::pow(15 * m * v * v / (16 * e * std::sqrt(r)), 0.4);
  EXPECT_NEAR(hertz_max_overlap(m, r, e, v), d_max, 1e-15);
  const double integral = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  EXPECT_NEAR(2 * integral, 2.9432, 1e-4);
  const double t_c = hertz_contact_duration(m, r, e, v);
  EXPECT_NEAR(t_c, 2 * integral * d_max / v, 1e-9 * t_c);
  EXPECT_NEAR(t_c, 2.868 * std::pow(m * m / (r * e * e * v), 0.2), 1e-3 * t_c);
  // Scaling: t_c ~ v^(-1/5), m^(2/5).
  EXPECT_NEAR(hertz_contact_duration(m, r, e, 32 * v), t_c / 2, 1e-9 * t_c);
  EXPECT_NEAR(hertz_contact_duration(32 * m, r, e, v), 4 * t_c, 1e-9 * t_c);
}

// The same duration from the equation of motion m x'' = -4/3 E sqrt(R) x^(3/2), integrated (RK4)
// from first touch at speed v until the bodies part.
TEST(TimeStep, HertzDurationMatchesTheIntegratedImpact) {
  const double m = 0.01, r = 0.005, e = 1e8, v = 1.5;
  const double k = 4.0 / 3.0 * e * std::sqrt(r);
  const double t_c = hertz_contact_duration(m, r, e, v);
  const double h = t_c / 20000;
  double x = 0, u = v, t = 0;
  auto a = [&](double d) { return d > 0 ? -k * std::pow(d, 1.5) / m : 0.0; };
  double x_max = 0;
  while (true) {
    const double k1x = u, k1u = a(x);
    const double k2x = u + 0.5 * h * k1u, k2u = a(x + 0.5 * h * k1x);
    const double k3x = u + 0.5 * h * k2u, k3u = a(x + 0.5 * h * k2x);
    const double k4x = u + h * k3u, k4u = a(x + h * k3x);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double un = u + h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    if (xn <= 0) {  // parted within this step: interpolate the crossing
      t += h * x / (x - xn);
      break;
    }
    x = xn, u = un, t += h;
    x_max = std::max(x_max, x);
  }
  EXPECT_NEAR(t, t_c, 1e-5 * t_c);
  EXPECT_NEAR(x_max, hertz_max_overlap(m, r, e, v), 1e-6 * x_max);
}

// The Hertz estimate: t_crit = min(Rayleigh time, t_c / pi) at the lightest pair (m* = m/2, R* = r/2)
// and the stiffest E* a moving material meets; stable below 2 t_c / pi.
TEST(TimeStep, HertzEstimateIsTheSmallerOfRayleighAndCollisionTimes) {
  MaterialTable mt;
  Material rock = material("rock", 1e7, 2500);
  rock.youngs_modulus = 5e7;
  rock.poisson_ratio = 0.25;
  const int id = mt.add(rock);
  mt.finalize();
  Particles<3> p;
  const double r = 0.05, mass = particle_mass<3>(r, 2500, 1.0);
  p.add({0, 0, 0}, r, mass, particle_inertia<3>(r, mass), id);
  p.add({1, 0, 0}, 2 * r, 8 * mass, particle_inertia<3>(2 * r, 8 * mass), id);
  const double g = 5e7 / (2 * 1.25);
  const double rayleigh = kPi * r * std::sqrt(2500 / g) / (0.1631 * 0.25 + 0.8766);
  const double e_star = mt.pair(id, id).effective_youngs;
  EXPECT_NEAR(e_star, 5e7 / (2 * (1 - 0.0625)), 1e-6);
  for (double speed : {1e-3, 0.1, 1e3}) {
    const auto est = estimate_time_step<3>(p, {}, mt, hertz_law(), speed, {});
    const double t_c = hertz_contact_duration(0.5 * mass, 0.5 * r, e_star, speed);
    EXPECT_NEAR(est.rayleigh, rayleigh, 1e-12 * rayleigh);
    EXPECT_NEAR(est.hertz_duration, t_c, 1e-12 * t_c);
    EXPECT_NEAR(est.critical, std::min(rayleigh, t_c / kPi), 1e-12 * est.critical) << speed;
    EXPECT_NEAR(est.stability_limit, 2 * t_c / kPi, 1e-12 * t_c);
    EXPECT_EQ(est.basis, rayleigh < t_c / kPi ? "Rayleigh time" : "Hertz collision duration / pi") << speed;
  }
  // Slow impacts last long (Rayleigh decides), fast ones are short (the collision decides).
  EXPECT_EQ(estimate_time_step<3>(p, {}, mt, hertz_law(), 1e-3, {}).basis, "Rayleigh time");
  EXPECT_EQ(estimate_time_step<3>(p, {}, mt, hertz_law(), 1e3, {}).basis, "Hertz collision duration / pi");
  // Speeds below 1 mm/s are taken as 1 mm/s.
  EXPECT_DOUBLE_EQ(estimate_time_step<3>(p, {}, mt, hertz_law(), 0.0, {}).hertz_duration,
                   estimate_time_step<3>(p, {}, mt, hertz_law(), 1e-3, {}).hertz_duration);
}

}  // namespace
}  // namespace demcal
