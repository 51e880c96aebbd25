#include "io/hdf5_file.h"

#include <H5Epublic.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <unistd.h>

namespace demcal {
namespace {

namespace fs = std::filesystem;

class Hdf5 : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / fmt::format("demcal_hdf5_test_{}_{}", getpid(),
                                                  ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string path(const std::string& name) const { return (dir / name).string(); }
  fs::path dir;
};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

TEST_F(Hdf5, DatasetsGroupsAndAttributesRoundTrip) {
  const std::string p = path("run.h5");
  const std::vector<double> xy = {0.1, 0.2, 1.0 / 3.0, -4e-300, 5.5, 6.5};  // 3 x 2
  const std::vector<std::int64_t> ids = {7, -1, 9007199254740993LL};         // beyond double precision
  const std::string long_text(200000, 'q');  // more than an attribute can hold
  {
    Hdf5File h5(p);
    h5.group("/snapshots");
    h5.group("/snapshots/000001");
    h5.write("/snapshots/000001/position_m", xy, {3, 2});
    h5.write("/snapshots/000001/id", ids, {3});
    h5.write("/empty", std::vector<double>{}, {0});
    h5.text("/scene", long_text);
    h5.text("/blank", "");
    h5.attribute("/", "git_revision", "abc123");
    h5.attribute("/snapshots/000001", "label", "");
    h5.attribute("/snapshots/000001", "time_s", 0.125);
    h5.close();
  }
  EXPECT_EQ(read_hdf5_doubles(p, "/snapshots/000001/position_m"), xy);
  EXPECT_EQ(read_hdf5_int64s(p, "/snapshots/000001/id"), ids);
  EXPECT_TRUE(read_hdf5_doubles(p, "/empty").empty());
  EXPECT_EQ(read_hdf5_text(p, "/scene"), long_text);
  EXPECT_EQ(read_hdf5_text(p, "/blank"), "");
  EXPECT_EQ(read_hdf5_string_attribute(p, "/", "git_revision"), "abc123");
  EXPECT_EQ(read_hdf5_string_attribute(p, "/snapshots/000001", "label"), "");
  EXPECT_EQ(read_hdf5_double_attribute(p, "/snapshots/000001", "time_s"), 0.125);
}

// Written to path.tmp-PID and renamed by close(): nothing at the path before, no scratch after.
TEST_F(Hdf5, AppearsAtItsPathOnlyWhenClosed) {
  const std::string p = path("a.h5"), tmp = fmt::format("{}.tmp-{}", p, getpid());
  Hdf5File h5(p);
  h5.write("/x", std::vector<double>{1, 2}, {2});
  EXPECT_FALSE(fs::exists(p));
  EXPECT_TRUE(fs::exists(tmp));
  h5.close();
  EXPECT_TRUE(fs::exists(p));
  EXPECT_FALSE(fs::exists(tmp));
  h5.close();  // a second close does nothing
  EXPECT_EQ(read_hdf5_doubles(p, "/x"), (std::vector<double>{1, 2}));
}

// A file that was never closed (an exception on the way) leaves nothing half-written.
TEST_F(Hdf5, AnUnclosedFileLeavesNothingBehind) {
  const std::string p = path("failed.h5");
  try {
    Hdf5File h5(p);
    h5.write("/x", std::vector<double>{1, 2, 3}, {3});
    throw std::runtime_error("the run failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST_F(Hdf5, RefusesWhatItCannotWrite) {
  Hdf5File h5(path("bad.h5"));
  EXPECT_NE(error_of([&] { h5.write("/x", std::vector<double>{1, 2, 3}, {2, 2}); }).find("3 values for shape of 4"), std::string::npos);
  EXPECT_NE(error_of([&] { h5.group("/a/b"); }).find("cannot create group /a/b"), std::string::npos);  // parent missing
  h5.write("/x", std::vector<double>{1}, {1});
  EXPECT_NE(error_of([&] { h5.write("/x", std::vector<double>{2}, {1}); }).find("cannot create dataset /x"), std::string::npos);
  EXPECT_NE(error_of([&] { h5.attribute("/nowhere", "k", "v"); }).find("cannot open /nowhere"), std::string::npos);
  const std::string e = error_of([&] { h5.attribute("/", "settings", std::string(70000, 's')); });
  EXPECT_NE(e.find("write it with text()"), std::string::npos) << e;
  h5.attribute("/", "settings", std::string(60000, 's'));  // at the limit: written
  h5.close();
  EXPECT_EQ(read_hdf5_string_attribute(path("bad.h5"), "/", "settings").size(), 60000u);
  EXPECT_NE(error_of([&] { Hdf5File h(path("no/such/folder/x.h5")); }).find("cannot create"), std::string::npos);
}

// Reading back names the file and the object, and refuses another type.
TEST_F(Hdf5, ReadingRefusesMissingObjectsAndOtherTypes) {
  const std::string p = path("r.h5");
  {
    Hdf5File h5(p);
    h5.write("/ints", std::vector<std::int64_t>{1, 2}, {2});
    h5.write("/doubles", std::vector<double>{1.5}, {1});
    h5.text("/text", "hello");
    h5.attribute("/", "n", 2.0);
    h5.attribute("/", "s", "two");
    h5.close();
  }
  std::string e = error_of([&] { (void)read_hdf5_doubles(p, "/missing"); });
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_NE(e.find("no dataset /missing"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { (void)read_hdf5_doubles(p, "/ints"); }).find("not of the expected type"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)read_hdf5_int64s(p, "/doubles"); }).find("not of the expected type"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)read_hdf5_text(p, "/doubles"); }).find("not a fixed-length text"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)read_hdf5_doubles(p, "/text"); }).find("not of the expected type"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)read_hdf5_string_attribute(p, "/", "n"); }).find("is not a string"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)read_hdf5_double_attribute(p, "/", "s"); }).find("is not a number"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)read_hdf5_double_attribute(p, "/", "absent"); }).find("no attribute absent on /"), std::string::npos);
  const std::string not_h5 = path("plain.txt");
  std::ofstream(not_h5) << "not hdf5";
  EXPECT_NE(error_of([&] { (void)read_hdf5_doubles(not_h5, "/x"); }).find("cannot open as HDF5"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)read_hdf5_text(path("absent.h5"), "/x"); }).find("cannot open as HDF5"), std::string::npos);
}

int handler_calls = 0;
herr_t counting_handler(hid_t, void*) {
  ++handler_calls;
  return 0;
}

TEST_F(Hdf5, ErrorsAreReportedByExceptionAndTheProcessHandlerIsPutBack) {
  // The process's own error printing (a setting of the whole process) is silenced only during
  // each call and is the same before and after: a library call leaves no global state changed.
  H5E_auto2_t before_func = nullptr;
  void* before_data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &before_func, &before_data);
  H5Eset_auto2(H5E_DEFAULT, counting_handler, nullptr);
  handler_calls = 0;
  EXPECT_NE(error_of([&] { (void)read_hdf5_text(path("absent.h5"), "/x"); }).find("cannot open as HDF5"), std::string::npos);
  {
    Hdf5File f(path("a.h5"));
    f.write("x", std::vector<double>{1.0}, {1});
    EXPECT_THROW(f.write("x", std::vector<double>{2.0}, {1}), std::runtime_error);  // exists already
    f.close();
  }
  EXPECT_EQ(handler_calls, 0);  // quiet inside the calls
  H5E_auto2_t func = nullptr;
  void* data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &func, &data);
  EXPECT_EQ(func, &counting_handler);  // and the process's handler back afterwards
  H5Eset_auto2(H5E_DEFAULT, before_func, before_data);
}

}  // namespace
}  // namespace demcal
