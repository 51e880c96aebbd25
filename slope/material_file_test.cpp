#include "slope/material_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "io/input_error.h"
#include "io/text_input.h"

namespace demcal::slope {
namespace {

namespace fs = std::filesystem;

fs::path scratch_dir() {
  const fs::path dir = fs::temp_directory_path() / ("demcal_material_file_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string error_of(const std::string& path) {
  try {
    (void)read_material_file(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

// (Moved here from material_calibration_test.cpp.)
TEST(MaterialFile, RoundTripsAndRefusesUnknownKeysWithFileAndLine) {
  const fs::path dir = scratch_dir();
  MaterialFile f;
  f.micro = {2.2e7, 0.35, 0.58, 0.1, 55e3, 0.1};
  f.cohesion = 10.2e3, f.friction_deg = 30.4, f.youngs_modulus = 13.9e6, f.poisson_ratio = 0.29;
  StrengthSurface s;
  s.cohesion.a = {1, 2, 3, 4, 5, 6};
  s.cohesion.x_lo = 0, s.cohesion.x_hi = 80e3, s.cohesion.y_lo = 0, s.cohesion.y_hi = 0.25;
  s.tan_phi = s.cohesion;
  s.tan_phi.a = {0.5, 0.1, 0.2, 0, 0, 0};
  f.surface = s;
  const std::string path = (dir / "material.toml").string();
  write_material_file(path, f, "test");
  const MaterialFile g = read_material_file(path);
  EXPECT_DOUBLE_EQ(g.micro.normal_stiffness, 2.2e7);
  EXPECT_DOUBLE_EQ(g.micro.bond_strength, 55e3);
  EXPECT_DOUBLE_EQ(g.micro.bond_tensile_ratio, 1);
  ASSERT_TRUE(g.surface);
  EXPECT_FALSE(g.reduction);
  EXPECT_NEAR((*g.surface).cohesion(40e3, 0.1), s.cohesion(40e3, 0.1), 1e-9);
  EXPECT_NEAR(g.friction_deg, 30.4, 1e-9);
  {
    std::ofstream bad(dir / "bad.toml");
    bad << "[material]\nnormal_stiffness_N_per_m = 2e7\ntangential_ratio = 0.3\nfriction = 0.58\nrolling_friction = 0.1\n"
           "bond_strength_Pa = 5e4\nstiffnes = 3\n";
  }
  try {
    (void)read_material_file((dir / "bad.toml").string());
    ADD_FAILURE() << "an unknown key was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml:7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("stiffnes"), std::string::npos) << e.what();
  }
  {
    std::ofstream bad(dir / "negative.toml");
    bad << "[material]\nnormal_stiffness_N_per_m = -2e7\ntangential_ratio = 0.3\nfriction = 0.58\nrolling_friction = 0.1\nbond_strength_Pa = 5e4\n";
  }
  EXPECT_THROW((void)read_material_file((dir / "negative.toml").string()), InputError);
  fs::remove_all(dir);
}

// Both surfaces, every measured value and the provenance comment survive the round trip.
TEST(MaterialFile, RoundTripsBothSurfacesAndTheMeasuredValues) {
  const fs::path dir = scratch_dir();
  MaterialFile f;
  f.micro = {1.7e7, 0.28, 0.58, 0.12, 42e3, 0.05};
  f.cohesion = 9.4e3, f.cohesion_std_error = 2.4e3, f.friction_deg = 36.1, f.friction_std_error_deg = 1.2;
  f.youngs_modulus = 14.97e6, f.poisson_ratio = 0.302;
  f.strength_test = StrengthTest::biaxial;
  StrengthSurface red;
  red.cohesion.a = {-1.5e3, 3e4, 2e3, -1e2, 5e3, 7.5};
  red.cohesion.x_lo = 0, red.cohesion.x_hi = 42e3, red.cohesion.y_lo = 0.4, red.cohesion.y_hi = 1.0;
  red.cohesion.rms = 310.5;
  red.tan_phi = red.cohesion;
  red.tan_phi.a = {0.2, 0.01, 0.5, 0, 0, -0.02};
  red.tan_phi.rms = 0.011;
  f.reduction = red;
  const std::string path = (dir / "material.toml").string();
  write_material_file(path, f, "demcal material-calibrate\nrevision abc");
  const std::string text = read_text_file(path);
  EXPECT_NE(text.find("# demcal material-calibrate\n# revision abc\n"), std::string::npos) << text;
  const MaterialFile g = read_material_file(path);
  EXPECT_DOUBLE_EQ(g.micro.normal_stiffness, 1.7e7);
  EXPECT_DOUBLE_EQ(g.micro.tangential_ratio, 0.28);
  EXPECT_DOUBLE_EQ(g.micro.rolling_friction, 0.12);
  EXPECT_DOUBLE_EQ(g.micro.bond_gap_fraction, 0.05);
  EXPECT_EQ(g.strength_test, StrengthTest::biaxial);
  EXPECT_NEAR(g.cohesion, 9.4e3, 1e-9);
  EXPECT_NEAR(g.cohesion_std_error, 2.4e3, 1e-9);
  EXPECT_NEAR(g.friction_std_error_deg, 1.2, 1e-12);
  EXPECT_NEAR(g.youngs_modulus, 14.97e6, 1e-3);
  EXPECT_NEAR(g.poisson_ratio, 0.302, 1e-12);
  EXPECT_FALSE(g.surface);
  ASSERT_TRUE(g.reduction);
  // The coefficients are written with 17 digits: the surface is the same function.
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(g.reduction->cohesion.a[k], red.cohesion.a[k]) << k;
    EXPECT_EQ(g.reduction->tan_phi.a[k], red.tan_phi.a[k]) << k;
  }
  EXPECT_DOUBLE_EQ(g.reduction->cohesion.y_lo, 0.4);
  EXPECT_DOUBLE_EQ(g.reduction->cohesion.x_hi, 42e3);
  EXPECT_NEAR(g.reduction->cohesion.rms, 310.5, 1e-9);
  EXPECT_NEAR(g.reduction->tan_phi(20e3, 0.7), red.tan_phi(20e3, 0.7), 1e-12);
  fs::remove_all(dir);
}

// The bonds' tensile / shear ratio and the residual envelope: written and read back; a file from before the key reads as
// tensile = shear; a ratio outside [0.1, 10] is refused naming file, line and key.
TEST(MaterialFile, BondTensileRatioAndResidualRoundTripOldFilesReadOneOutOfRangeRefused) {
  const fs::path dir = scratch_dir();
  MaterialFile f;
  f.micro = {2.2e7, 0.35, 0.58, 0.1, 55e3, 0.1, 2.0};
  const std::string path = (dir / "ratio.toml").string();
  write_material_file(path, f, "test");
  EXPECT_DOUBLE_EQ(read_material_file(path).micro.bond_tensile_ratio, 2.0);
  EXPECT_TRUE(std::isnan(read_material_file(path).residual_cohesion));  // not measured: not written, not invented
  f.residual_cohesion = 6.2e3, f.residual_friction_deg = 23.4;
  write_material_file(path, f, "test");
  EXPECT_NEAR(read_material_file(path).residual_cohesion, 6.2e3, 1e-6);
  EXPECT_NEAR(read_material_file(path).residual_friction_deg, 23.4, 1e-9);
  {
    std::ofstream old(dir / "old.toml");
    old << "[material]\nnormal_stiffness_N_per_m = 2e7\ntangential_ratio = 0.3\nfriction = 0.58\nrolling_friction = 0.1\nbond_strength_Pa = 5e4\n";
  }
  EXPECT_DOUBLE_EQ(read_material_file((dir / "old.toml").string()).micro.bond_tensile_ratio, 1.0);
  {
    std::ofstream bad(dir / "ratio_20.toml");
    bad << "[material]\nnormal_stiffness_N_per_m = 2e7\ntangential_ratio = 0.3\nfriction = 0.58\nrolling_friction = 0.1\n"
           "bond_strength_Pa = 5e4\nbond_tensile_ratio = 20\n";
  }
  const std::string e = error_of((dir / "ratio_20.toml").string());
  EXPECT_NE(e.find("ratio_20.toml:7"), std::string::npos) << e;
  EXPECT_NE(e.find("bond_tensile_ratio"), std::string::npos) << e;
  {
    std::ofstream half(dir / "residual_half.toml");
    half << "[material]\nnormal_stiffness_N_per_m = 2e7\ntangential_ratio = 0.3\nfriction = 0.58\nrolling_friction = 0.1\n"
            "bond_strength_Pa = 5e4\n\n[measured]\nresidual_friction_deg = 23\n";
  }
  const std::string h = error_of((dir / "residual_half.toml").string());
  EXPECT_NE(h.find("residual_half.toml:9"), std::string::npos) << h;
  EXPECT_NE(h.find("residual_cohesion_Pa"), std::string::npos) << h;
  fs::remove_all(dir);
}

// The biaxial tests' loading (strain rate, damping, servo): written and read back; a file from
// before the keys reads as 0.005 1/s, 0.7 and 0.25 s (what every test ran at then); a value out
// of range is refused naming the key.
TEST(MaterialFile, LoadingRoundTripsOldFilesReadTheLoadingThenOutOfRangeRefused) {
  const fs::path dir = scratch_dir();
  MaterialFile f;
  f.micro = {2.2e7, 0.35, 0.58, 0.1, 55e3, 0.1, 2.0};
  f.strain_rate = 0.001;
  f.loading_local_damping = 0.15;
  f.loading_servo_time = 0.04;
  const std::string path = (dir / "rate.toml").string();
  write_material_file(path, f, "test");
  const MaterialFile back = read_material_file(path);
  EXPECT_DOUBLE_EQ(back.strain_rate, 0.001);
  EXPECT_DOUBLE_EQ(back.loading_local_damping, 0.15);
  EXPECT_DOUBLE_EQ(back.loading_servo_time, 0.04);
  std::ofstream(dir / "old.toml") << "[material]\nnormal_stiffness_N_per_m = 2e7\ntangential_ratio = 0.3\nfriction = 0.58\n"
                                     "rolling_friction = 0.1\nbond_strength_Pa = 5e4\n\n[measured]\ncohesion_Pa = 9.4e3\n";
  const MaterialFile old = read_material_file((dir / "old.toml").string());
  EXPECT_DOUBLE_EQ(old.strain_rate, 0.005);
  EXPECT_DOUBLE_EQ(old.loading_local_damping, 0.7);
  EXPECT_DOUBLE_EQ(old.loading_servo_time, 0.25);
  const std::string head = "[material]\nnormal_stiffness_N_per_m = 2e7\ntangential_ratio = 0.3\nfriction = 0.58\n"
                           "rolling_friction = 0.1\nbond_strength_Pa = 5e4\n\n[measured]\n";
  for (const char* bad : {"strain_rate_per_s = 2", "loading_local_damping = 1", "loading_local_damping = -0.1", "loading_servo_time_s = 0"}) {
    std::ofstream(dir / "bad.toml") << head << bad << "\n";
    const std::string e = error_of((dir / "bad.toml").string());
    EXPECT_NE(e.find("bad.toml:9"), std::string::npos) << e;
    EXPECT_NE(e.find(std::string(bad).substr(0, std::string(bad).find(' '))), std::string::npos) << e;
  }
  fs::remove_all(dir);
}

// [material] alone is a whole file: [measured] and the surfaces are optional, bond_gap_fraction
// has its default.
TEST(MaterialFile, MaterialTableAloneIsEnough) {
  const fs::path dir = scratch_dir();
  std::ofstream(dir / "min.toml") << "[material]\nnormal_stiffness_N_per_m = 2e7\ntangential_ratio = 0.3\nfriction = 0.58\n"
                                     "rolling_friction = 0.1\nbond_strength_Pa = 5e4\n";
  const MaterialFile g = read_material_file((dir / "min.toml").string());
  EXPECT_DOUBLE_EQ(g.micro.bond_gap_fraction, 0.1);
  EXPECT_EQ(g.strength_test, StrengthTest::direct_shear);  // a file from before the key: its c, phi were the direct shear's
  EXPECT_EQ(g.cohesion, 0.0);
  EXPECT_EQ(g.youngs_modulus, 0.0);
  EXPECT_FALSE(g.surface);
  EXPECT_FALSE(g.reduction);
  fs::remove_all(dir);
}

// A file from before the strength test's key, with its [measured] table: its c and phi were
// the direct shear's, so the slope's element tests stay the direct shear.
TEST(MaterialFile, MeasuredWithoutTheStrengthTestIsTheDirectShears) {
  const fs::path dir = scratch_dir();
  std::ofstream(dir / "old.toml") << "[material]\nnormal_stiffness_N_per_m = 2e7\ntangential_ratio = 0.3\nfriction = 0.58\n"
                                     "rolling_friction = 0.1\nbond_strength_Pa = 5e4\n\n[measured]\ncohesion_Pa = 9.4e3\nfriction_deg = 36.1\n";
  const MaterialFile g = read_material_file((dir / "old.toml").string());
  EXPECT_EQ(g.strength_test, StrengthTest::direct_shear);
  EXPECT_NEAR(g.cohesion, 9.4e3, 1e-9);
  fs::remove_all(dir);
}

TEST(MaterialFile, RefusalsNameFileLineAndKey) {
  const fs::path dir = scratch_dir();
  const std::string good = "[material]\nnormal_stiffness_N_per_m = 2e7\ntangential_ratio = 0.3\nfriction = 0.58\n"
                           "rolling_friction = 0.1\nbond_strength_Pa = 5e4\n";
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  std::string e = error_of(write("none.toml", "[measured]\ncohesion_Pa = 1e4\n"));
  EXPECT_NE(e.find("missing table [material]"), std::string::npos) << e;
  e = error_of(write("syntax.toml", "[material\n"));
  EXPECT_NE(e.find("syntax.toml:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("TOML syntax"), std::string::npos) << e;
  e = error_of(write("unbonded.toml", "[material]\nnormal_stiffness_N_per_m = 2e7\ntangential_ratio = 0.3\nfriction = 0.58\n"
                                      "rolling_friction = 0.1\nbond_strength_Pa = 0\n"));
  EXPECT_NE(e.find("bond_strength_Pa"), std::string::npos) << e;  // a bonded material: s_b >= 1 Pa
  e = error_of(write("missing_key.toml", "[material]\nnormal_stiffness_N_per_m = 2e7\n"));
  EXPECT_NE(e.find("missing key 'tangential_ratio'"), std::string::npos) << e;
  e = error_of(write("steep.toml", good + "[measured]\nfriction_deg = 95\n"));
  EXPECT_NE(e.find("steep.toml:8"), std::string::npos) << e;
  EXPECT_NE(e.find("friction_deg"), std::string::npos) << e;
  e = error_of(write("test.toml", good + "[measured]\nstrength_test = \"triaxial\"\n"));
  EXPECT_NE(e.find("test.toml:8"), std::string::npos) << e;
  EXPECT_NE(e.find("strength_test"), std::string::npos) << e;
  EXPECT_NE(e.find("biaxial, direct-shear"), std::string::npos) << e;
  e = error_of(write("box.toml", good + "[strength_surface]\nbond_strength_range_Pa = [5e4, 1e4]\nrolling_friction_range = [0, 0.25]\n"
                                        "cohesion_Pa = [1, 2, 3, 4, 5, 6]\ntan_phi = [1, 2, 3, 4, 5, 6]\n"));
  EXPECT_NE(e.find("expected [lo, hi] with 0 <= lo < hi"), std::string::npos) << e;
  e = error_of(write("short.toml", good + "[strength_surface]\nbond_strength_range_Pa = [0, 1e4]\nrolling_friction_range = [0, 0.25]\n"
                                          "cohesion_Pa = [1, 2, 3]\ntan_phi = [1, 2, 3, 4, 5, 6]\n"));
  EXPECT_NE(e.find("cohesion_Pa"), std::string::npos) << e;
  e = error_of(write("extra_table.toml", good + "[surface]\nx = 1\n"));
  EXPECT_NE(e.find("surface"), std::string::npos) << e;  // an unknown table is refused too
  e = error_of((dir / "absent.toml").string());
  EXPECT_NE(e.find("no such file"), std::string::npos) << e;
  fs::remove_all(dir);
}

// What a calibration found, as a file: the micro-parameters, the check's c and phi, the network's
// E and nu, the surfaces; refused when it is not a material's strength.
TEST(MaterialFile, OfACalibrationTakesTheChecksValues) {
  MaterialCalibration cal;
  cal.micro = {2e7, 0.3, 0.58, 0.15, 40e3, 0.1};
  cal.options.strength_test = StrengthTest::biaxial;
  cal.options.biaxial.strain_rate = 0.002;
  cal.check_strength = {10.2e3, 1.1e3, 30.4, 0.8};
  cal.check_other = {17e3, 3e3, 33.5, 1.6};  // the direct shear beside: not the file's strength
  cal.check_elastic.youngs_modulus.mean = 13.9e6;
  cal.check_elastic.poisson_ratio.mean = 0.29;
  cal.surface.cohesion.a = {1, 2, 3, 4, 5, 6};
  const MaterialFile f = material_file_of(cal);
  EXPECT_DOUBLE_EQ(f.micro.bond_strength, 40e3);
  EXPECT_EQ(f.strength_test, StrengthTest::biaxial);
  EXPECT_DOUBLE_EQ(f.strain_rate, 0.002);  // the rate its check was measured at
  EXPECT_DOUBLE_EQ(f.cohesion, 10.2e3);
  EXPECT_DOUBLE_EQ(f.cohesion_std_error, 1.1e3);
  EXPECT_DOUBLE_EQ(f.friction_deg, 30.4);
  EXPECT_DOUBLE_EQ(f.friction_std_error_deg, 0.8);
  EXPECT_DOUBLE_EQ(f.youngs_modulus, 13.9e6);
  EXPECT_DOUBLE_EQ(f.poisson_ratio, 0.29);
  ASSERT_TRUE(f.surface);
  EXPECT_EQ(f.surface->cohesion.a[5], 6.0);
  EXPECT_FALSE(f.reduction);
  auto refused = [](MaterialCalibration c) {
    try {
      (void)material_file_of(c);
    } catch (const std::runtime_error&) {
      return true;
    }
    return false;
  };
  MaterialCalibration bad = cal;
  bad.micro.bond_strength = 0.5;  // not a bonded material
  EXPECT_TRUE(refused(bad));
  bad = cal;
  bad.micro.tangential_ratio = 1.5;
  EXPECT_TRUE(refused(bad));
  bad = cal;
  bad.check_strength.cohesion = NAN;
  EXPECT_TRUE(refused(bad));
  bad = cal;
  bad.check_strength.friction_deg = 90;
  EXPECT_TRUE(refused(bad));
  bad = cal;
  bad.check_strength.friction_std_error_deg = NAN;  // fewer than two envelopes: no SE to state
  EXPECT_TRUE(refused(bad));
  EXPECT_FALSE(refused(cal));
}

}  // namespace
}  // namespace demcal::slope
