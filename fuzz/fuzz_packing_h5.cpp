// Saved packings (slope/packing.h load_packing: /packing/{x,y,radius} and its attributes),
// through an HDF5 file that the target writes from the input. The input does not hold HDF5
// bytes (parsing arbitrary HDF5 is libhdf5's own code, not demcal's): it says what the file
// holds, so that every path of the reader is reached. Bytes are read in this order, each
// missing byte counting as 0 (so an empty input makes a valid one-disc packing):
//   1 byte   n, the number of discs (n % 16 + 1)
//   3 times  for x, y and radius: 1 byte kind (0 n doubles, 1 n+1 doubles, 2 n int64s, 3 absent,
//            4 empty, 5 n x 1 doubles), then a value per entry
//   26 times for each numeric attribute: 1 byte kind (0 double, 1 string, 2 absent), then a value
//   1 byte   size_reading: 0 "radius", 1 "diameter", 2 a string (1 byte length, then bytes),
//            3 a double, 4 absent
// A value is 1 byte: below the table's size, an entry of kValues; otherwise the next 8 bytes as
// the double's bits.
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "io/hdf5_file.h"
#include "fuzz/fuzz_target.h"
#include "slope/packing.h"

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kValues[] = {0.2, 1, 0, -1, 0.5, 2000, 1e-300, 1e300, -1e300, kInf, -kInf,
                          std::numeric_limits<double>::quiet_NaN(), 2147483648.0, -2147483649.0, 1.8446744073709552e19,
                          -0.5, 4.5, 1e9};
constexpr int kTable = sizeof(kValues) / sizeof(kValues[0]);

struct Bytes {
  const std::uint8_t* p;
  std::size_t n;
  std::uint8_t byte() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
  double value() {
    const std::uint8_t b = byte();
    if (b < kTable) return kValues[b];
    std::uint8_t raw[8] = {};
    for (auto& r : raw) r = byte();
    double v;
    std::memcpy(&v, raw, sizeof v);
    return v;
  }
};

const char* const kAttributes[] = {
    "density_kg_m3", "thickness_m", "radius_lo_m", "radius_hi_m", "generated", "settle_time_s", "final_unbalanced_ratio",
    "settled", "area_fraction", "unit_weight_N_m3", "size_lo_m", "size_hi_m", "target_count", "youngs_modulus_Pa",
    "poisson_ratio", "settle_friction", "restitution", "gravity_m_s2", "local_damping", "fill_fraction",
    "unbalanced_ratio_limit", "min_settle_time_s", "max_settle_time_s", "dt_fraction", "seed", "threads"};

}  // namespace

DEMCAL_FUZZ_TARGET(packing_h5) {
  static const std::string path = demcal::fuzz::scratch_path("packing.h5");
  Bytes in{data, size};
  const unsigned long long n = in.byte() % 16 + 1;
  {
    demcal::Hdf5File f(path);
    f.group("/packing");
    for (const char* name : {"/packing/x", "/packing/y", "/packing/radius"}) {
      const int kind = in.byte() % 6;
      if (kind == 3) continue;
      const unsigned long long len = kind == 1 ? n + 1 : kind == 4 ? 0 : n;
      if (kind == 2) {
        std::vector<std::int64_t> v(len);
        for (auto& x : v) x = static_cast<std::int64_t>(in.byte()) - 128;
        f.write(name, v, {len});
      } else {
        std::vector<double> v(len);
        for (auto& x : v) x = in.value();
        f.write(name, v, kind == 5 ? std::vector<unsigned long long>{len, 1} : std::vector<unsigned long long>{len});
      }
    }
    for (const char* key : kAttributes) {
      const int kind = in.byte() % 3;
      if (kind == 0) f.attribute("/packing", key, in.value());
      else if (kind == 1) f.attribute("/packing", key, std::string("1"));
    }
    switch (in.byte() % 5) {
      case 0: f.attribute("/packing", "size_reading", std::string("radius")); break;
      case 1: f.attribute("/packing", "size_reading", std::string("diameter")); break;
      case 2: {
        std::string s(in.byte(), '\0');
        for (auto& c : s) c = static_cast<char>(in.byte());
        f.attribute("/packing", "size_reading", s);
        break;
      }
      case 3: f.attribute("/packing", "size_reading", in.value()); break;
      default: break;
    }
    f.close();
  }
  try {
    const auto p = demcal::slope::load_packing(path);
    if (p.radius.empty() || p.x.size() != p.radius.size() || p.y.size() != p.radius.size()) std::terminate();
  } catch (const std::exception&) {
  }
  return 0;
}
