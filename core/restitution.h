// Named conversions between a coefficient of restitution and the viscous damping that produces it
// (MercuryDPM style): the contact laws take the damping, users give e.
//
// Linear spring-dashpot, F = k d + c v (the dashpot is never clipped, the contact ends when the
// overlap returns to zero):
//     zeta = -ln e / sqrt(pi^2 + ln^2 e),   c = 2 zeta sqrt(m* k)
//     which is exact: e = exp(-pi zeta / sqrt(1 - zeta^2)).
// Hertz with the Tsuji et al. (1992) dashpot, F = k_h d^(3/2) + alpha sqrt(m* k_h) d^(1/4) v,
// k_h = 4/3 E* sqrt(R*): in the units d0 = maximal-overlap scale, the motion obeys
//     x'' = -x^(3/2) - alpha x^(1/4) x',
// so e depends on alpha alone, independent of impact speed, masses and stiffness. There is no
// closed form for alpha(e); it is obtained by integrating that equation and inverting it by
// bisection (hertz_damping_from_restitution), to about 1e-10 in e.
#pragma once

namespace demcal {

// zeta in [0, 1) for e in (0, 1].
double linear_damping_ratio_from_restitution(double e);
// Inverse of the above.
double linear_restitution_from_damping_ratio(double zeta);
// Dashpot coefficient of the linear law, N s/m.
double linear_damping_coefficient(double e, double effective_mass, double stiffness);

// Restitution of the dimensionless Tsuji-Hertz equation for damping alpha >= 0.
double hertz_restitution_from_damping(double alpha);
// alpha >= 0 for e in (0, 1].
double hertz_damping_from_restitution(double e);

}  // namespace demcal
