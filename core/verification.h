// Closed-form verification cases for the engine. Each case builds its scene in code, runs it and
// compares what it measured with the analytical value; the test suite asserts on the same rows
// and `demcal verify` prints them. References: Hertz theory (Johnson, Contact Mechanics, 1985),
// the DEM benchmark set of Chung & Ooi (2011, Granular Matter 13:643) tests 1-4, Coulomb sliding
// on an incline, and the order of accuracy of the integrators.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace demcal {

enum class Integrator;

struct VerificationRow {
  std::string case_name;   // e.g. "hertz_sphere_wall"
  std::string quantity;    // e.g. "max force (Al alloy)"
  std::string unit;
  double computed = 0;
  double expected = 0;
  double error = 0;        // relative, or absolute where `absolute` is set
  double tolerance = 0;
  bool absolute = false;
  bool pass = false;
};

struct VerificationCase {
  std::string name;
  std::string summary;
  bool slow;  // takes more than a few seconds
  std::function<std::vector<VerificationRow>()> run;
};

const std::vector<VerificationCase>& verification_cases();

// Building blocks of the cases, for the long test tier and studies:
// slip angle (deg) of a rigid clump (2D: three discs in a row; 3D: a 2 x 3 raft of spheres) on a
// plane under gravity rotating at `rate_rad_per_s`, detected when it has moved `threshold_m`.
double clump_slip_angle(int dimension, double mu, double rate_rad_per_s, double threshold_m);
// Largest relative energy error of an elastic, frictionless 2D box of 36 discs.
double integrator_energy_error(Integrator integrator, double dt, double duration, double& final_drift);
// Builds a row; `absolute` compares |computed - expected| with the tolerance.
VerificationRow make_row(const std::string& case_name, const std::string& quantity, const std::string& unit,
                         double computed, double expected, double tolerance, bool absolute = false);

}  // namespace demcal
