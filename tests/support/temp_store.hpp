#pragma once
// A job-store path in the temporary directory, unique to the running test (pid and test name),
// with the files next to it (SQLite's -wal and -shm, the store's .lock) removed before and after.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace wheelset::test {

class TempStorePath {
 public:
  explicit TempStorePath(const std::string& prefix)
      : path_((std::filesystem::temp_directory_path() /
               (prefix + "_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".db"))
                  .string()) {
    remove();
  }
  ~TempStorePath() { remove(); }
  TempStorePath(const TempStorePath&) = delete;
  TempStorePath& operator=(const TempStorePath&) = delete;

  const std::string& path() const { return path_; }
  void remove() const {
    for (const char* suffix : {"", "-wal", "-shm", ".lock"}) std::filesystem::remove(path_ + suffix);
  }

 private:
  std::string path_;
};

}  // namespace wheelset::test
