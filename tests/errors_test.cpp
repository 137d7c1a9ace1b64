// The three kinds of error (util/error.hpp) and reading and writing whole
// files (util/files.hpp): what each failure says and keeps.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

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

// The library names a field in words; each front end spells it (issue 30,
// item 5): every field of a message, each its own way, the rest as it was.
TEST(Errors, AnInputErrorKeepsTheFieldsItNamesForEachFrontEndToSpell) {
  InputError e(std::vector<MessagePart>{FieldName{"resume log"}, " a.jsonl: give ",
                                        FieldName{"session log"}, " b.jsonl without ",
                                        FieldName{"resume log"}, " or alone"},
               Location{"web", 0, 0});
  EXPECT_EQ(e.message(),
            "resume log a.jsonl: give session log b.jsonl without resume log or alone");
  EXPECT_EQ(e.field(), "resume log");
  EXPECT_EQ(e.fields(),
            (std::vector<std::string>{"resume log", "session log", "resume log"}));
  auto flag = [](std::string_view name) -> std::string {
    return name == "resume log" ? "--resume" : "";  // no spelling: kept as written
  };
  InputError cli = e.respelled_by(flag);
  EXPECT_EQ(cli.message(),
            "--resume a.jsonl: give session log b.jsonl without --resume or alone");
  EXPECT_STREQ(cli.what(), ("web: " + cli.message()).c_str());
  EXPECT_EQ(cli.fields(), e.fields());
  // Spelled again from the spelled error: the spans moved with the text.
  InputError python = cli.respelled_by([](std::string_view name) {
    return std::string(name == "resume log" ? "resume=" : "log=");
  });
  EXPECT_EQ(python.message(),
            "resume= a.jsonl: give log= b.jsonl without resume= or alone");
  EXPECT_EQ(InputError("no field").respelled_by(flag).message(), "no field");
  EXPECT_TRUE(InputError("no field").fields().empty());
  EXPECT_EQ(InputError("no field").field(), "");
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

// The library removes what a killed writer left and tells the front end
// (the program says it on stderr: FileSafety.ATemporaryFileLeftByAKilled...);
// it writes nothing to the process's streams itself, told or not.
TEST(Files, ATemporaryFileAKilledWriterLeftIsReportedToTheFrontEndNotPrinted) {
  TempDir dir;
  const std::string target = dir / "m.json";
  const std::string stale = target + ".tmp.0123456789abcdef";
  std::vector<std::pair<std::string, std::string>> reported;
  set_removed_temporary_report([&](const std::string& removed, const std::string& of) {
    reported.emplace_back(removed, of);
  });
  std::ofstream(stale) << "half a model";
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  write_file_atomically(target, "{}\n");
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(reported,
            (std::vector<std::pair<std::string, std::string>>{{stale, target}}));
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"m.json"}));

  // Without a report (the default), removed without a word.
  set_removed_temporary_report(nullptr);
  std::ofstream(stale) << "half a model";
  testing::internal::CaptureStderr();
  write_file_atomically(target, "{}\n");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"m.json"}));
  EXPECT_EQ(reported.size(), 1u);
}

TEST(Files, WritingIntoAMissingDirectoryIsASystemError) {
  TempDir dir;
  try {
    write_file_atomically(dir / "no/such/dir/out.json", "{}");
    FAIL() << "wrote into a missing directory";
  } catch (const SystemError& e) {
    EXPECT_EQ(e.code().value(), ENOENT);
    // The target's folder is opened first (every later call is relative to it).
    EXPECT_EQ(e.path(), dir / "no/such/dir/out.json");
    EXPECT_NE(std::string(e.what()).find(": its folder " + (dir / "no/such/dir/") +
                                         " does not exist"),
              std::string::npos)
        << e.what();
  }
}

// "-" is the caller's standard output: the library writes into the stream it
// is given, and never picks one itself (the program gives std::cout).
TEST(Files, StandardOutputIsTheStreamTheCallerGives) {
  std::ostringstream out;
  out << "before ";
  write_file_atomically("-", "content\n", &out);
  write_file_atomically(
      "-", [](std::ostream& o) { o << "streamed\n"; }, &out);
  write_files_atomically({{"-", [](std::ostream& o) { o << "one of many\n"; }}}, &out);
  EXPECT_EQ(out.str(), "before content\nstreamed\none of many\n");
  EXPECT_EQ(out.exceptions(), std::ios::goodbit) << "the caller's mask is restored";
  try {
    write_file_atomically("-", "content\n");
    FAIL() << "wrote '-' without a stream";
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "'-' (standard output) is not an output here; give a file");
  }
}

// A stream that fails: the write is a SystemError for standard output, and
// the stream stays bad (its owner sees it too) with its own exception mask.
TEST(Files, AFailedWriteToTheGivenStandardOutputIsASystemError) {
  std::ostringstream bad;
  bad.setstate(std::ios::badbit);
  try {
    write_file_atomically("-", "content\n", &bad);
    FAIL() << "wrote into a bad stream";
  } catch (const SystemError& e) {
    EXPECT_EQ(e.code().value(), EIO);
    EXPECT_NE(std::string(e.what()).find("write error on standard output"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(bad.bad());
  EXPECT_EQ(bad.exceptions(), std::ios::goodbit);
  std::ostringstream failing;
  EXPECT_THROW(write_file_atomically(
                   "-", [](std::ostream& o) { o.setstate(std::ios::badbit); }, &failing),
               SystemError);
  EXPECT_TRUE(failing.bad());
  EXPECT_EQ(failing.exceptions(), std::ios::goodbit);
}

// What a signal handler calls: every lock and temporary file being written
// now is removed (the program's handlers then re-raise).
TEST(Files, RemovePendingFilesRemovesTheLocksBeingHeld) {
  TempDir dir;
  {
    FileLock lock(dir / "m.json");
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"m.json.lock"}));
    detail::remove_pending_files();
    EXPECT_TRUE(dir.entries().empty());
  }
  EXPECT_TRUE(dir.entries().empty());
  write_file_atomically(dir / "m.json", "{}\n");  // the lock is free again
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"m.json"}));
}

// The input limit is what the front end set, and the message names only the
// ways of raising it that the front end told (none by default).
TEST(Files, TheInputLimitIsWhatTheFrontEndSet) {
  TempDir dir;
  write_file_atomically(dir / "big.txt", std::string(2048, 'x'));
  set_default_input_limit(InputLimit{1024, ""});
  try {
    (void)read_file(dir / "big.txt");
    ADD_FAILURE() << "read past the limit";
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "larger than the input limit of 1 KiB");
    EXPECT_EQ(e.where().file, dir / "big.txt");
  }
  set_default_input_limit(InputLimit{1024, "--flag"});
  try {
    (void)read_file(dir / "big.txt");
    ADD_FAILURE() << "read past the limit";
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "larger than the input limit of 1 KiB (raise it with --flag)");
  }
  set_default_input_limit(InputLimit{});
  EXPECT_EQ(input_limit(), std::uint64_t{1} << 30);
  EXPECT_EQ(read_file(dir / "big.txt").size(), 2048u);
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
    EXPECT_STREQ(e.what(), "mode: expected one of imitate, generalize, got 'literal'");
    EXPECT_EQ(e.field(), "mode");
  }
  EXPECT_EQ(mode_from_name("generalize"), Mode::generalize);
  EXPECT_THROW((void)mode_from_name("Imitate"), InputError);
  EXPECT_EQ(mode_names(), (std::vector<std::string>{"imitate", "generalize"}));
  for (const auto& name : mode_names()) {
    ASSERT_TRUE(parse_mode(name).has_value());
    EXPECT_EQ(to_string(*parse_mode(name)), name);
  }
  EXPECT_FALSE(parse_mode("Imitate").has_value());
}

}  // namespace
}  // namespace precon
