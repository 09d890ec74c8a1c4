// A test fixture for running the `vepro` binary: a scratch folder per test, files in and out, exit code and output.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace vepro::testing {

struct CliRun {
  int exit_code;  // -1 when the binary did not exit normally
  std::string out, err;
};

class CliFixture : public ::testing::Test {
 protected:
  // `prefix` names the scratch folder, which is unique to this process and test.
  explicit CliFixture(std::string prefix) : prefix_(std::move(prefix)) {}

  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           (prefix_ + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  static std::string slurp(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::string read(const std::string& name) const { return slurp(dir_ / name); }

  // `binary args` through the shell, standard output and error captured.
  CliRun run_binary(const std::string& binary, const std::string& args) const {
    const std::string command = binary + " " + args + " >" + (dir_ / "stdout").string() + " 2>" + (dir_ / "stderr").string();
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir_ / "stdout"), slurp(dir_ / "stderr")};
  }

  std::filesystem::path dir_;

 private:
  std::string prefix_;
};

}  // namespace vepro::testing
