// The catalogue of bad inputs (tests/data/bad/cases.yaml): every one gives a
// clear one-line error, exit code 2, nothing on stdout and no output file.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "tests/test_support.hpp"

namespace precon {
namespace {

namespace fs = std::filesystem;

struct BadInput {
  std::string name;
  std::string file;
  std::string generate;
  std::string args;
  int exit_code = 2;
  std::string error;
};

void PrintTo(const BadInput& bad, std::ostream* os) { *os << bad.name; }

std::vector<BadInput> load_cases() {
  std::vector<BadInput> cases;
  YAML::Node list = YAML::LoadFile(test::source_dir() + "/tests/data/bad/cases.yaml");
  for (const auto& node : list) {
    BadInput c;
    c.name = node["name"].as<std::string>();
    c.file = node["file"].as<std::string>();
    c.generate = node["generate"] ? node["generate"].as<std::string>() : "";
    c.args = node["args"].as<std::string>();
    c.exit_code = node["exit"].as<int>();
    c.error = node["error"].as<std::string>();
    cases.push_back(c);
  }
  return cases;
}

// Inputs too large or too odd to keep in the repository.
void generate(const std::string& kind, const fs::path& path) {
  std::ofstream out(path, std::ios::binary);
  if (kind == "deep-flow") {
    out << "demonstrations: " << std::string(100000, '[') << "\n";
  } else if (kind == "deep-block") {
    out << "demonstrations:\n";
    for (int depth = 1; depth <= 100000 && depth * 2 < 4000; ++depth) {
      out << std::string(static_cast<std::size_t>(depth) * 2, ' ') << "- \n";
    }
  } else if (kind == "deep-json") {
    out << "{\"format\": " << std::string(100000, '[') << "\n";
  } else if (kind == "long-line") {
    std::string chunk;
    for (int i = 0; i < 1024; ++i) chunk += "F(1) ";
    for (int i = 0; i < 100 * 1024 * 1024 / static_cast<int>(chunk.size()); ++i)
      out << chunk;
    out << "\n";
  } else {
    FAIL() << "unknown generator " << kind;
  }
}

std::string replace_all(std::string text, const std::string& what,
                        const std::string& with) {
  for (auto at = text.find(what); at != std::string::npos;
       at = text.find(what, at + with.size())) {
    text.replace(at, what.size(), with);
  }
  return text;
}

class BadInputs : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputs, ClearErrorExitTwoNothingWritten) {
  const BadInput& bad = GetParam();
  fs::path dir = fs::temp_directory_path() / ("precon_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::path input = fs::path(test::source_dir()) / "tests/data/bad" / bad.file;
  if (!bad.generate.empty()) {
    input = dir / bad.file;
    generate(bad.generate, input);
  }
  fs::path output = dir / "out.json";
  fs::remove(output);
  std::string args =
      replace_all(replace_all(bad.args, "{}", input.string()), "{out}", output.string());
  fs::path out_file = dir / "stdout.txt";
  fs::path err_file = dir / "stderr.txt";
  std::string command = std::string(PRECON_BINARY) + " " + args + " >" +
                        out_file.string() + " 2>" + err_file.string() + " </dev/null";
  int status = std::system(command.c_str());
  std::string out = test::read_text(out_file.string());
  std::string err = test::read_text(err_file.string());
  if (!bad.generate.empty()) fs::remove(input);
  ASSERT_TRUE(WIFEXITED(status)) << "crashed: " << err;
  EXPECT_EQ(WEXITSTATUS(status), bad.exit_code) << err;
  EXPECT_TRUE(out.empty()) << out;
  EXPECT_FALSE(fs::exists(output)) << "an output file was written";
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << "not one line: " << err;
  EXPECT_TRUE(std::regex_search(err, std::regex(bad.error))) << "got: " << err;
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInputs, ::testing::ValuesIn(load_cases()),
                         [](const auto& param_info) {
                           std::string name;
                           for (char c : param_info.param.name) {
                             name +=
                                 std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace precon
