// The three kinds of error (util/error.hpp) and reading and writing whole
// files (util/files.hpp): what each failure says and keeps.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <stdexcept>

#include "precon/exec/policy_factory.hpp"
#include "precon/exec/session.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "tests/test_support.hpp"
#include "util/files.hpp"

namespace precon {
namespace {

namespace fs = std::filesystem;

// A fresh directory, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "precon-errors-XXXXXX").string();
    path_ = ::mkdtemp(pattern.data());
  }
  ~TempDir() { fs::remove_all(path_); }
  [[nodiscard]] std::string operator/(const std::string& name) const {
    return (fs::path(path_) / name).string();
  }
  [[nodiscard]] std::vector<std::string> entries() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(path_))
      out.push_back(e.path().filename());
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  std::string path_;
};

TEST(Errors, AnInputErrorSaysWhereTheInputIsWrong) {
  InputError e("expected a step", Location{"task.txt", 3, 7});
  EXPECT_STREQ(e.what(), "task.txt:3:7: expected a step");
  EXPECT_EQ(e.message(), "expected a step");
  EXPECT_EQ(e.where().line, 3);
  const Error& base = e;
  EXPECT_EQ(base.where().file, "task.txt");
}

TEST(Errors, ASystemErrorKeepsErrnoAndThePath) {
  SystemError e("/no/such/file", "cannot open file", ENOENT);
  EXPECT_EQ(e.code(), std::error_code(ENOENT, std::system_category()));
  EXPECT_EQ(e.path(), "/no/such/file");
  EXPECT_STREQ(e.what(), "/no/such/file: cannot open file: No such file or directory");
}

TEST(Errors, AnInternalErrorSaysItIsOne) {
  InternalError e("the precedence relation has no completion");
  EXPECT_STREQ(e.what(), "internal error: the precedence relation has no completion");
  EXPECT_TRUE(e.where().file.empty());
}

TEST(Files, ReadingADirectoryIsAnInputErrorNamingIt) {
  TempDir dir;
  try {
    (void)read_file(dir / "");
    FAIL() << "a directory was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory; expected a file"),
              std::string::npos)
        << e.what();
    EXPECT_EQ(e.where().file, dir / "");
  }
  // Every reader of a task or a model goes through read_file.
  EXPECT_THROW((void)load_task(dir / ""), InputError);
}

TEST(Files, AMissingFileIsASystemErrorWithItsErrno) {
  TempDir dir;
  try {
    (void)read_file(dir / "missing.txt");
    FAIL() << "a missing file was read";
  } catch (const SystemError& e) {
    EXPECT_EQ(e.code().value(), ENOENT);
    EXPECT_EQ(e.path(), dir / "missing.txt");
  }
}

TEST(Files, ReadsBackWhatWasWrittenAndLeavesNoTemporaryFile) {
  TempDir dir;
  std::string big(3'000'000, 'x');
  big[12345] = '\n';
  write_file_atomically(dir / "a.txt", big);
  EXPECT_EQ(read_file(dir / "a.txt"), big);
  write_file_atomically(dir / "a.txt", "replaced\n");
  EXPECT_EQ(read_file(dir / "a.txt"), "replaced\n");
  write_file_atomically(dir / "b.txt", [](std::ostream& out) {
    for (int i = 0; i < 100000; ++i) out << i << '\n';
  });
  std::string streamed = read_file(dir / "b.txt");
  EXPECT_EQ(streamed.substr(0, 6), "0\n1\n2\n");
  EXPECT_EQ(std::count(streamed.begin(), streamed.end(), '\n'), 100000);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"a.txt", "b.txt"}));
}

TEST(Files, ANewFileGetsTheModeAnOrdinaryFileWould) {
  TempDir dir;
  mode_t mask = ::umask(022);
  write_file_atomically(dir / "m.json", "{}\n");
  ::umask(mask);
  struct stat info {};
  ASSERT_EQ(::stat((dir / "m.json").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0644u);
}

TEST(Files, AFailedWriteLeavesTheOldFileAndNoTemporaryFile) {
  TempDir dir;
  write_file_atomically(dir / "keep.txt", "old\n");
  // A writer that fails halfway: an exception, and a stream gone bad.
  EXPECT_THROW(write_file_atomically(dir / "keep.txt",
                                     [](std::ostream& out) {
                                       out << "half";
                                       throw InputError("stopped");
                                     }),
               InputError);
  EXPECT_THROW(write_file_atomically(dir / "keep.txt",
                                     [](std::ostream& out) {
                                       out << "half";
                                       out.setstate(std::ios::badbit);
                                     }),
               SystemError);
  EXPECT_EQ(read_file(dir / "keep.txt"), "old\n");
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"keep.txt"}));
}

TEST(Files, WritingIntoAMissingDirectoryIsASystemError) {
  TempDir dir;
  try {
    write_file_atomically(dir / "no/such/dir/out.json", "{}");
    FAIL() << "wrote into a missing directory";
  } catch (const SystemError& e) {
    EXPECT_EQ(e.code().value(), ENOENT);
    // The first file a write creates is its lock, beside the target.
    EXPECT_EQ(e.path(), dir / "no/such/dir/out.json.lock");
  }
}

TEST(Errors, MisusingTheApiIsAnInvalidArgument) {
  auto one = test::learn_text("a b\n");
  auto other = test::learn_text("a b\n");
  std::shared_ptr<const Policy> policy = make_policy(Mode::imitate, one);
  EXPECT_NO_THROW(Session(one, policy, 0));
  EXPECT_THROW(Session(other, policy, 0), std::invalid_argument);
  EXPECT_THROW(Session(nullptr, policy, 0), std::invalid_argument);
  EXPECT_THROW(Session(one, nullptr, 0), std::invalid_argument);
  EXPECT_THROW((void)make_policy(Mode::imitate, nullptr), std::invalid_argument);
}

TEST(Errors, AnUnknownModeIsAnInputErrorListingTheModes) {
  auto model = test::learn_text("a b\n");
  try {
    (void)make_policy("literal", model);
    FAIL() << "made a policy for an unknown mode";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "unknown mode 'literal' (expected: imitate, generalize)");
  }
  EXPECT_EQ(mode_names(), (std::vector<std::string>{"imitate", "generalize"}));
  for (const auto& name : mode_names()) {
    ASSERT_TRUE(parse_mode(name).has_value());
    EXPECT_EQ(to_string(*parse_mode(name)), name);
  }
  EXPECT_FALSE(parse_mode("Imitate").has_value());
}

}  // namespace
}  // namespace precon
