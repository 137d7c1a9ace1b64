// precon generate, learn --add and merge, run as processes.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "tests/test_support.hpp"

namespace precon {
namespace {

namespace fs = std::filesystem;

class ScaleCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("precon_scale_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  [[nodiscard]] std::string path(const std::string& name) const {
    return (dir_ / name).string();
  }
  // Runs precon with `args`; returns the exit code, stdout in out_.
  int run(const std::string& args) {
    std::string command = std::string(PRECON_BINARY) + " " + args + " >" + path("out") +
                          " 2>" + path("err") + " </dev/null";
    int status = std::system(command.c_str());
    out_ = test::read_text(path("out"));
    err_ = test::read_text(path("err"));
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  [[nodiscard]] std::string read(const std::string& name) const {
    return test::read_text(path(name));
  }

  fs::path dir_;
  std::string out_;
  std::string err_;
};

TEST_F(ScaleCli, GenerateIsDeterministicAndLearnable) {
  ASSERT_EQ(run("generate -a 12 -n 30 --seed 4 -o " + path("a.txt")), 0) << err_;
  ASSERT_EQ(run("generate -a 12 -n 30 --seed 4"), 0) << err_;
  EXPECT_EQ(out_, read("a.txt"));
  ASSERT_EQ(run("generate -a 12 -n 30 --seed 4 --format yaml -o " + path("a.yaml")), 0);
  EXPECT_EQ(run("learn " + path("a.txt") + " -o " + path("a.json")), 0) << err_;
  EXPECT_EQ(run("learn " + path("a.yaml") + " -o " + path("y.json")), 0) << err_;
  EXPECT_EQ(run("generate -a 0"), 2);
  EXPECT_TRUE(out_.empty());
}

// Splits a generated file's lines into two files.
void split_lines(const std::string& from, std::size_t first_lines, const std::string& a,
                 const std::string& b) {
  std::ifstream in(from);
  std::ofstream out_a(a);
  std::ofstream out_b(b);
  std::string line;
  for (std::size_t i = 0; std::getline(in, line); ++i)
    (i < first_lines ? out_a : out_b) << line << "\n";
}

TEST_F(ScaleCli, AddAndMergeGiveTheModelLearnedAtOnce) {
  ASSERT_EQ(run("generate -a 15 -n 40 --seed 9 -o " + path("all.txt")), 0) << err_;
  split_lines(path("all.txt"), 18, path("a.txt"), path("b.txt"));
  ASSERT_EQ(run("learn " + path("all.txt") + " -o " + path("all.json")), 0) << err_;
  ASSERT_EQ(run("learn " + path("a.txt") + " -o " + path("a.json")), 0) << err_;
  ASSERT_EQ(run("learn " + path("b.txt") + " -o " + path("b.json")), 0) << err_;
  ASSERT_EQ(run("learn " + path("a.json") + " --add " + path("b.txt") + " -o " +
                path("added.json")),
            0)
      << err_;
  EXPECT_EQ(read("added.json"), read("all.json"));
  ASSERT_EQ(run("merge " + path("a.json") + " " + path("b.json") + " -o " +
                path("merged.json")),
            0)
      << err_;
  EXPECT_NE(out_.find("merged 2 models"), std::string::npos) << out_;
  EXPECT_EQ(read("merged.json"), read("all.json"));
}

TEST_F(ScaleCli, MergingDifferentTasksIsBadInput) {
  std::ofstream(path("a.yaml")) << "threshold: 1/2\ndemonstrations: [\"a b\"]\n";
  std::ofstream(path("b.yaml")) << "threshold: 3/4\ndemonstrations: [\"a b\"]\n";
  ASSERT_EQ(run("learn " + path("a.yaml") + " -o " + path("a.json")), 0) << err_;
  ASSERT_EQ(run("learn " + path("b.yaml") + " -o " + path("b.json")), 0) << err_;
  EXPECT_EQ(
      run("merge " + path("a.json") + " " + path("b.json") + " -o " + path("c.json")), 2);
  EXPECT_NE(err_.find("thresholds differ"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(path("c.json")));
  std::ofstream(path("bad.txt")) << "a b(x)\n";
  EXPECT_EQ(run("learn " + path("a.json") + " --add " + path("bad.txt") + " -o " +
                path("d.json")),
            2);
  EXPECT_NE(err_.find("bad.txt:1:"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(path("d.json")));
}

}  // namespace
}  // namespace precon
