// A small RAII layer over the HDF5 C API: create a file, write double/int64 datasets of any
// rank, groups, string attributes and text datasets. Written to `path.tmp-PID` and renamed on close().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace demcal {

class Hdf5File {
 public:
  explicit Hdf5File(const std::string& path);
  ~Hdf5File();
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;

  void group(const std::string& name);  // creates /a/b (parents must exist)
  void write(const std::string& name, const std::vector<double>& data, const std::vector<unsigned long long>& dims);
  void write(const std::string& name, const std::vector<std::int64_t>& data, const std::vector<unsigned long long>& dims);
  // String attribute on an object ("/" for the file). HDF5 keeps attributes in the object
  // header, which holds 64 KiB at most: longer values are refused here (use text()).
  void attribute(const std::string& object, const std::string& key, const std::string& value);
  // A text of any length as a scalar string dataset (scene files, JSON settings).
  void text(const std::string& name, const std::string& value);
  void attribute(const std::string& object, const std::string& key, double value);
  // Flushes, closes and renames into place.
  void close();

 private:
  std::string path_, tmp_;
  long long file_ = -1;
};

// Reading back (e.g. a saved packing). Each throws std::runtime_error naming the file and the
// object when it is missing or of another type.
std::vector<double> read_hdf5_doubles(const std::string& path, const std::string& dataset);
std::vector<std::int64_t> read_hdf5_int64s(const std::string& path, const std::string& dataset);
std::string read_hdf5_text(const std::string& path, const std::string& dataset);
std::string read_hdf5_string_attribute(const std::string& path, const std::string& object, const std::string& key);
double read_hdf5_double_attribute(const std::string& path, const std::string& object, const std::string& key);

}  // namespace demcal
