// Closed-form verification cases for the engine. Each case builds its scene in code, runs it and
// compares what it measured with the analytical value; the test suite asserts on the same rows
// and `demcal verify` prints them. References: Hertz theory (Johnson, Contact Mechanics, 1985),
// the DEM benchmark set of Chung & Ooi (2011, Granular Matter 13:643) tests 1-4, Coulomb sliding
// on an incline, and the order of accuracy of the integrators. The inputs of the published
// benchmarks are read from data/verification/chung_ooi_2011.toml, which cites each one.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace demcal {

enum class Integrator;

// check: compared with an expected value, passes or fails. measured: a value shown for
// information only (nothing it could be wrong against), with no expected value and no verdict.
enum class RowKind { check, measured };

struct VerificationRow {
  std::string case_name;   // e.g. "hertz_sphere_wall"
  std::string quantity;    // e.g. "max force (Al alloy)"
  std::string unit;
  double computed = 0;
  double expected = 0;
  double error = 0;        // relative, or absolute where `absolute` is set
  double tolerance = 0;
  bool absolute = false;
  RowKind kind = RowKind::check;
  bool pass = false;       // check rows: within tolerance; measured rows: always false, no verdict
};

// One published benchmark input: a [[benchmark]] of the data file.
struct BenchmarkInput {
  int test = 0;  // Chung & Ooi (2011) test number, 1-4
  std::string material;
  double youngs_modulus = 0, poisson_ratio = 0, density = 0;  // Pa, -, kg/m^3
  double radius = 0;                                          // m
  double speed = 0;                 // m/s, each sphere's speed toward the contact
  std::vector<double> restitution;  // test 3: the coefficients swept; test 4: one
  double friction = 0;              // test 4
  std::string source;               // the citation
  int line = 0;                     // where it starts in the file
};

struct VerificationInputs {
  std::string path;
  std::vector<BenchmarkInput> benchmarks;
};

// Reads the data file; anything malformed is refused (InputError naming file:line, the key and
// what was expected), as is a file that leaves one of tests 1-4 without a benchmark.
VerificationInputs read_verification_inputs(const std::string& path);
VerificationInputs parse_verification_inputs(const std::string& text, const std::string& origin);
// verification/chung_ooi_2011.toml of the data folder (io/data_path.h: $DEMCAL_DATA_DIR, the
// install prefix, the source tree); InputError naming the folders looked in when none has it.
std::string default_verification_inputs_path();

struct VerificationCase {
  std::string name;
  std::string summary;
  bool slow;  // takes more than a few seconds
  std::function<std::vector<VerificationRow>()> run;
};

// The cases on the default data file, read when a case first runs (listing names needs no file).
const std::vector<VerificationCase>& verification_cases();
// The same cases on these inputs.
std::vector<VerificationCase> verification_cases(std::shared_ptr<const VerificationInputs> inputs);
// Refuses (InputError listing the known cases) any name that is not a case.
void check_case_names(const std::vector<std::string>& names);

// Building blocks of the cases, for the long test tier and studies:
// slip angle (deg) of a rigid clump (2D: three discs in a row; 3D: a 2 x 3 raft of spheres) on a
// plane under gravity rotating at `rate_rad_per_s`, detected when it has moved `threshold_m`.
double clump_slip_angle(int dimension, double mu, double rate_rad_per_s, double threshold_m);
// Largest relative energy error of an elastic, frictionless 2D box of 36 discs.
double integrator_energy_error(Integrator integrator, double dt, double duration, double& final_drift);
// Builds a row; `absolute` compares |computed - expected| with the tolerance.
VerificationRow make_row(const std::string& case_name, const std::string& quantity, const std::string& unit,
                         double computed, double expected, double tolerance, bool absolute = false);
// A measured row: the value only (expected, error and tolerance NaN, no pass/fail).
VerificationRow make_measured_row(const std::string& case_name, const std::string& quantity, const std::string& unit,
                                  double value);

}  // namespace demcal
