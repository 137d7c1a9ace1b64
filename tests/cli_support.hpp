// Running the precon program from tests, each test in its own temporary
// folder. Needs PRECON_BINARY defined by the test target.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/test_support.hpp"

namespace precon::test {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// A fresh temporary folder per test, removed afterwards.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("precon_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name() +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  [[nodiscard]] std::string path(const std::string& name) const {
    return (dir_ / name).string();
  }

  std::string write(const std::string& name, const std::string& content) const {
    std::ofstream(path(name), std::ios::binary) << content;
    return path(name);
  }

  std::filesystem::path dir_;
};

#ifdef PRECON_BINARY
// Runs `precon ARGS` through the shell (ARGS may quote), stdin from
// `stdin_path`, capturing stdout and stderr.
class CliTest : public TempDirTest {
 protected:
  [[nodiscard]] CliResult run(const std::string& args,
                              const std::string& stdin_path = "/dev/null") const {
    return run_with_env("", args, stdin_path);
  }
  // The same with "NAME=VALUE ..." set in the program's environment.
  [[nodiscard]] CliResult run_with_env(
      const std::string& environment, const std::string& args,
      const std::string& stdin_path = "/dev/null") const {
    std::string command = environment + (environment.empty() ? "" : " ") +
                          std::string(PRECON_BINARY) + " " + args + " >" +
                          path("out.txt") + " 2>" + path("err.txt") + " <" + stdin_path;
    int status = std::system(command.c_str());
    CliResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = read_text(path("out.txt"));
    r.err = read_text(path("err.txt"));
    return r;
  }

  [[nodiscard]] static std::string example(const std::string& id) {
    return example_path(id);
  }
};
#endif

}  // namespace precon::test
