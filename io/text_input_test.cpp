#include "io/text_input.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <unistd.h>

#include "io/input_error.h"

namespace demcal {
namespace {

namespace fs = std::filesystem;

fs::path input_scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("demcal_text_input_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir / name;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

TEST(TextInput, TrimRemovesSpacesTabsAndLineEnds) {
  EXPECT_EQ(trim("  a b \t\r\n"), "a b");
  EXPECT_EQ(trim("\t\r\n "), "");
  EXPECT_EQ(trim(""), "");
  EXPECT_EQ(trim("x"), "x");
}

TEST(TextInput, ParseDoubleTakesWholeFiniteNumbersOnly) {
  double v = -1;
  EXPECT_TRUE(parse_double("1.5", v));
  EXPECT_EQ(v, 1.5);
  EXPECT_TRUE(parse_double("  -2.5e3 \r", v));
  EXPECT_EQ(v, -2500.0);
  EXPECT_TRUE(parse_double("0", v));
  EXPECT_EQ(v, 0.0);
  for (const char* bad : {"", "  ", "1.5x", "1,5", "abc", "nan", "inf", "-inf", "1e400", "1.5 2"})
    EXPECT_FALSE(parse_double(bad, v)) << "'" << bad << "'";
}

TEST(TextInput, CsvRowsSkipBlanksAndCommentsAndKeepLineNumbers) {
  std::istringstream in("# a comment\n\nlabel, a ,b\r\n   # indented comment\n1,2,\n  x  \n");
  const auto rows = read_csv_rows(in);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].line, 3);
  EXPECT_EQ(rows[0].fields, (std::vector<std::string>{"label", "a", "b"}));
  EXPECT_EQ(rows[1].line, 5);
  EXPECT_EQ(rows[1].fields, (std::vector<std::string>{"1", "2", ""}));  // a trailing comma is an empty field
  EXPECT_EQ(rows[2].line, 6);
  EXPECT_EQ(rows[2].fields, std::vector<std::string>{"x"});
  std::istringstream empty("");
  EXPECT_TRUE(read_csv_rows(empty).empty());
}

TEST(TextInput, InputFileIsReadBinaryExact) {
  const fs::path p = input_scratch("exact.bin");
  const std::string text("line 1\r\nwith\0nul\n", 17);
  std::ofstream(p, std::ios::binary) << text;
  EXPECT_EQ(read_input_file(p.string(), "test file"), text);
  EXPECT_EQ(read_text_file(p.string()), text);
  fs::remove_all(p.parent_path());
}

// What is not an input is refused naming the path and what it should have been.
TEST(TextInput, InputFileRefusesFoldersDevicesMissingAndHugeFiles) {
  const fs::path missing = input_scratch("missing.csv");
  std::string e = message_of([&] { (void)read_input_file(missing.string(), "size table"); });
  EXPECT_NE(e.find(missing.string()), std::string::npos) << e;
  EXPECT_NE(e.find("size table"), std::string::npos) << e;
  EXPECT_NE(e.find("no such file"), std::string::npos) << e;
  e = message_of([&] { (void)read_input_file(missing.parent_path().string(), "scene file"); });
  EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;
  e = message_of([] { (void)read_input_file("/dev/zero", "scene file"); });
  EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;
  const fs::path big = input_scratch("big.csv");
  std::ofstream(big) << "123456789";
  e = message_of([&] { (void)read_input_file(big.string(), "layout", 8); });
  EXPECT_NE(e.find("9 bytes, more than the 8 bytes a layout may have"), std::string::npos) << e;
  EXPECT_EQ(read_input_file(big.string(), "layout", 9), "123456789");  // at the limit: read
  EXPECT_EQ(read_text_file(missing.string()), "");
  fs::remove_all(big.parent_path());
}

TEST(TextInput, MarkdownTableAlignsNumericColumnsRight) {
  const std::string md = markdown_table_from_csv("# note\nname,kind,value,se\nS3,glass,0.46,0.01\nS4,glass,0.48,0.02\n");
  EXPECT_EQ(md,
            "| name | kind | value | se |\n"
            "|---|---|---:|---:|\n"
            "| S3 | glass | 0.46 | 0.01 |\n"
            "| S4 | glass | 0.48 | 0.02 |\n\n");
  EXPECT_EQ(markdown_table_from_csv("a,b\n1,2\n", 1), "| a | b |\n|---|---:|\n| 1 | 2 |\n\n");
  EXPECT_EQ(markdown_table_from_csv(""), "\n");
}

}  // namespace
}  // namespace demcal
