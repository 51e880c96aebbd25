#include "io/hdf5_file.h"

#include <filesystem>
#include <fmt/format.h>
#include <hdf5.h>
#include <stdexcept>
#include <unistd.h>

namespace demcal {

namespace {
void check(long long status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: " + what);
}

// HDF5 prints its error stack to stderr by default, a setting of the whole process. These calls
// report errors by exception instead, so each one silences the printing for its own duration
// and puts back whatever the process had: no library call leaves global state changed.
class QuietHdf5Errors {
 public:
  QuietHdf5Errors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietHdf5Errors(const QuietHdf5Errors&) = delete;
  QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};
}  // namespace

Hdf5File::Hdf5File(const std::string& path) : path_(path), tmp_(fmt::format("{}.tmp-{}", path, getpid())) {
  const QuietHdf5Errors quiet;
  file_ = H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  check(file_, fmt::format("cannot create {}", tmp_));
}

Hdf5File::~Hdf5File() {
  if (file_ >= 0) {
    const QuietHdf5Errors quiet;
    H5Fclose(file_);
    std::filesystem::remove(tmp_);  // not closed properly: leave nothing half-written
  }
}

void Hdf5File::group(const std::string& name) {
  const QuietHdf5Errors quiet;
  const hid_t g = H5Gcreate2(file_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  check(g, "cannot create group " + name);
  H5Gclose(g);
}

template <class T>
static void write_any(hid_t file, const std::string& name, const std::vector<T>& data,
                      const std::vector<unsigned long long>& dims, hid_t type) {
  std::vector<hsize_t> d(dims.begin(), dims.end());
  unsigned long long total = 1;
  for (auto x : dims) total *= x;
  if (total != data.size()) throw std::runtime_error(fmt::format("HDF5: {}: {} values for shape of {}", name, data.size(), total));
  const hid_t space = H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr);
  check(space, "dataspace " + name);
  const hid_t set = H5Dcreate2(file, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (set < 0) {
    H5Sclose(space);
    check(set, "cannot create dataset " + name);
  }
  const herr_t st = total ? H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) : 0;
  H5Dclose(set);
  H5Sclose(space);
  check(st, "cannot write " + name);
}

void Hdf5File::write(const std::string& name, const std::vector<double>& data, const std::vector<unsigned long long>& dims) {
  const QuietHdf5Errors quiet;
  write_any(file_, name, data, dims, H5T_NATIVE_DOUBLE);
}
void Hdf5File::write(const std::string& name, const std::vector<std::int64_t>& data, const std::vector<unsigned long long>& dims) {
  const QuietHdf5Errors quiet;
  write_any(file_, name, data, dims, H5T_NATIVE_INT64);
}

// Below HDF5's 64 KiB object-header limit with room for the attribute's own header.
constexpr size_t kMaxAttributeBytes = 60000;

void Hdf5File::attribute(const std::string& object, const std::string& key, const std::string& value) {
  const QuietHdf5Errors quiet;
  if (value.size() > kMaxAttributeBytes)
    throw std::runtime_error(fmt::format("HDF5: attribute {} on {} is {} bytes, over the {} an attribute holds; write it with text()",
                                         key, object, value.size(), kMaxAttributeBytes));
  const hid_t obj = H5Oopen(file_, object.c_str(), H5P_DEFAULT);
  check(obj, "cannot open " + object);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.empty() ? 1 : value.size());
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(obj, key.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t st = attr >= 0 ? H5Awrite(attr, type, value.empty() ? "" : value.c_str()) : -1;
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
  H5Oclose(obj);
  check(st, "cannot write attribute " + key);
}

void Hdf5File::text(const std::string& name, const std::string& value) {
  const QuietHdf5Errors quiet;
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.empty() ? 1 : value.size());
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t set = H5Dcreate2(file_, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t st = set >= 0 ? H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, value.empty() ? "" : value.c_str()) : -1;
  if (set >= 0) H5Dclose(set);
  H5Sclose(space);
  H5Tclose(type);
  check(st, "cannot write text " + name);
}

void Hdf5File::attribute(const std::string& object, const std::string& key, double value) {
  const QuietHdf5Errors quiet;
  const hid_t obj = H5Oopen(file_, object.c_str(), H5P_DEFAULT);
  check(obj, "cannot open " + object);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(obj, key.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t st = attr >= 0 ? H5Awrite(attr, H5T_NATIVE_DOUBLE, &value) : -1;
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  H5Oclose(obj);
  check(st, "cannot write attribute " + key);
}

void Hdf5File::close() {
  const QuietHdf5Errors quiet;
  if (file_ < 0) return;
  check(H5Fclose(file_), "cannot close " + tmp_);
  file_ = -1;
  std::filesystem::rename(tmp_, path_);
}

namespace {
// An open file for reading, closed on scope exit.
struct ReadHandle {
  explicit ReadHandle(const std::string& path) : path(path) {
    id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (id < 0) throw std::runtime_error(fmt::format("{}: cannot open as HDF5", path));
  }
  ~ReadHandle() { H5Fclose(id); }
  QuietHdf5Errors quiet;  // first member: quiet from before the open until after the close
  std::string path;
  hid_t id;
};

template <class T>
std::vector<T> read_any(const std::string& path, const std::string& name, hid_t type, H5T_class_t expected) {
  ReadHandle f(path);
  const hid_t set = H5Dopen2(f.id, name.c_str(), H5P_DEFAULT);
  if (set < 0) throw std::runtime_error(fmt::format("{}: no dataset {}", path, name));
  const hid_t ftype = H5Dget_type(set);
  const bool ok_type = H5Tget_class(ftype) == expected;
  H5Tclose(ftype);
  const hid_t space = H5Dget_space(set);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  H5Sclose(space);
  std::vector<T> out(n > 0 ? static_cast<size_t>(n) : 0);
  const herr_t st = ok_type && n > 0 ? H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) : (ok_type ? 0 : -1);
  H5Dclose(set);
  if (st < 0) throw std::runtime_error(fmt::format("{}: dataset {} is not of the expected type", path, name));
  return out;
}
}  // namespace

std::vector<double> read_hdf5_doubles(const std::string& path, const std::string& dataset) {
  return read_any<double>(path, dataset, H5T_NATIVE_DOUBLE, H5T_FLOAT);
}

std::vector<std::int64_t> read_hdf5_int64s(const std::string& path, const std::string& dataset) {
  return read_any<std::int64_t>(path, dataset, H5T_NATIVE_INT64, H5T_INTEGER);
}

std::string read_hdf5_text(const std::string& path, const std::string& dataset) {
  ReadHandle f(path);
  const hid_t set = H5Dopen2(f.id, dataset.c_str(), H5P_DEFAULT);
  if (set < 0) throw std::runtime_error(fmt::format("{}: no dataset {}", path, dataset));
  const hid_t type = H5Dget_type(set);
  const hid_t space = H5Dget_space(set);
  const bool ok = H5Tget_class(type) == H5T_STRING && !H5Tis_variable_str(type) && H5Sget_simple_extent_npoints(space) == 1;
  std::string value(ok ? H5Tget_size(type) : 0, '\0');
  const herr_t st = ok ? H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, value.data()) : -1;
  H5Sclose(space);
  H5Tclose(type);
  H5Dclose(set);
  if (st < 0) throw std::runtime_error(fmt::format("{}: dataset {} is not a fixed-length text", path, dataset));
  while (!value.empty() && value.back() == '\0') value.pop_back();
  return value;
}

std::string read_hdf5_string_attribute(const std::string& path, const std::string& object, const std::string& key) {
  ReadHandle f(path);
  const hid_t attr = H5Aopen_by_name(f.id, object.c_str(), key.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (attr < 0) throw std::runtime_error(fmt::format("{}: no attribute {} on {}", path, key, object));
  const hid_t type = H5Aget_type(attr);
  const size_t size = H5Tget_size(type);
  std::string value(size, '\0');
  const herr_t st = H5Tget_class(type) == H5T_STRING ? H5Aread(attr, type, value.data()) : -1;
  H5Tclose(type);
  H5Aclose(attr);
  if (st < 0) throw std::runtime_error(fmt::format("{}: attribute {} on {} is not a string", path, key, object));
  while (!value.empty() && value.back() == '\0') value.pop_back();
  return value;
}

double read_hdf5_double_attribute(const std::string& path, const std::string& object, const std::string& key) {
  ReadHandle f(path);
  const hid_t attr = H5Aopen_by_name(f.id, object.c_str(), key.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (attr < 0) throw std::runtime_error(fmt::format("{}: no attribute {} on {}", path, key, object));
  double v = 0;
  const hid_t type = H5Aget_type(attr);
  const herr_t st = H5Tget_class(type) == H5T_FLOAT ? H5Aread(attr, H5T_NATIVE_DOUBLE, &v) : -1;
  H5Tclose(type);
  H5Aclose(attr);
  if (st < 0) throw std::runtime_error(fmt::format("{}: attribute {} on {} is not a number", path, key, object));
  return v;
}

}  // namespace demcal
