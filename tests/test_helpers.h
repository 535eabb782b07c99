// test_helpers.h: temporary folders and files for tests.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "calib/error.h"

namespace gyrocal::testing {

// A fresh folder under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "gyrocal_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
                       std::to_string(::getpid());
    for (char& c : name)
      if (c == '/') c = '_';  // a parameterized test's "Prefix/Suite" names one folder, not two
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(File(name), std::ios::binary) << text;
    return File(name);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The text of the gyrocal::Error f throws, or "" when it throws none.
inline std::string ErrorTextOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// Runs f, expects a gyrocal::Error whose file, line and text match.
inline void ExpectError(const std::function<void()>& f, const std::string& file, int line,
                        const std::string& text_part) {
  try {
    f();
    ADD_FAILURE() << "no error; expected: " << text_part;
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), file) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(text_part), std::string::npos)
        << "message: " << e.what() << "\nexpected to contain: " << text_part;
  }
}

// A spec's or plan's text edited as a user would: `from`'s first occurrence
// replaced by `to`. The test fails where `from` is missing (an edit that did
// nothing would let the test pass on the unedited file).
inline std::string ReplacedOnce(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos) {
    ADD_FAILURE() << "the text holds no '" << from << "'";
    return text;
  }
  return text.replace(at, from.size(), to);
}

// The YAML text without its first entry `key:` at `indent` spaces, the
// entry's deeper lines with it; the test fails where there is none.
inline std::string WithoutEntry(std::string text, const std::string& key, int indent = 2) {
  const std::string pad(indent, ' ');
  const size_t at = text.find("\n" + pad + key + ":");
  if (at == std::string::npos) {
    ADD_FAILURE() << "the text has no entry '" << key << "' at indent " << indent;
    return text;
  }
  const std::string deeper = "\n" + pad + "  ";
  size_t end = at + 1;
  do end = text.find('\n', end + 1);
  while (end != std::string::npos && text.compare(end, deeper.size(), deeper) == 0);
  return text.erase(at, end == std::string::npos ? std::string::npos : end - at);
}

}  // namespace gyrocal::testing
