// The `eyesim` executable as a user meets it: help, version, exit codes, error messages that name
// the argument, and the JSON contract of DESIGN.md §5.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace {

struct CliRun {
  int code;
  std::string out;  // stdout
  std::string err;  // stderr
};

CliRun run(const std::string& args) {
  // One stderr file per process and call: ctest runs tests in parallel processes.
  static int counter = 0;
  const std::string err_file = ::testing::TempDir() + "eyesim_cli_stderr_" + std::to_string(getpid()) + "_" +
                               std::to_string(counter++) + ".txt";
  const std::string cmd = std::string(EYESIM_EXE) + " " + args + " 2>" + err_file;
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int status = pclose(p);
  std::string err;
  if (FILE* f = fopen(err_file.c_str(), "r")) {
    while ((n = fread(buf.data(), 1, buf.size(), f)) > 0) err.append(buf.data(), n);
    fclose(f);
  }
  std::remove(err_file.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, err};
}

const char* kTonic = "--activation LR=0.2,MR=0.2,SR=0.1,IR=0.1,SO=0.1,IO=0.1";

TEST(Cli, HelpAndVersion) {
  const CliRun help = run("--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("statics"), std::string::npos);
  const CliRun version = run("--version");
  EXPECT_EQ(version.code, 0);
  EXPECT_EQ(version.out.rfind("eyesim ", 0), 0u);
  for (const char* cmd : {"statics", "model", "validate"}) {
    const CliRun r = run(std::string(cmd) + " --help");
    EXPECT_EQ(r.code, 0) << cmd;
    EXPECT_NE(r.out.find("Usage: eyesim"), std::string::npos) << cmd;
  }
  EXPECT_EQ(run("frobnicate").code, 2);
}

TEST(Cli, StaticsJsonContract) {
  const CliRun r = run(std::string("statics ") + kTonic + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["eye"], "right");
  EXPECT_EQ(j["model"], "openeyesim-2016");
  EXPECT_EQ(j["status"], "converged");
  EXPECT_LT(j["residual_Nm"].get<double>(), 1e-9);
  for (const char* k : {"h", "v", "t", "az", "el"}) EXPECT_TRUE(j["pose"][k].is_number()) << k;
  EXPECT_DOUBLE_EQ(j["pose"]["az"].get<double>(), -j["pose"]["h"].get<double>());  // right eye
  for (const char* m : {"LR", "MR", "SR", "IR", "SO", "IO"}) {
    const auto& mj = j["muscles"][m];
    for (const char* k : {"activation", "tension_g", "path_length_mm", "l_norm"}) EXPECT_TRUE(mj[k].is_number()) << m << k;
    EXPECT_EQ(mj["moment_arm_mm"].size(), 3u);
    EXPECT_TRUE(mj["wraps"].is_boolean());
  }
  EXPECT_DOUBLE_EQ(j["muscles"]["LR"]["activation"].get<double>(), 0.2);
}

// The left eye with the same activations: same anatomical angles, mirrored gaze azimuth.
TEST(Cli, StaticsLeftEyeMirrorsRight) {
  const auto r = nlohmann::json::parse(run(std::string("statics ") + kTonic + " --json").out);
  const auto l = nlohmann::json::parse(run(std::string("statics ") + kTonic + " --eye left --json").out);
  EXPECT_EQ(l["eye"], "left");
  EXPECT_NEAR(l["pose"]["h"].get<double>(), r["pose"]["h"].get<double>(), 1e-7);
  EXPECT_NEAR(l["pose"]["az"].get<double>(), -r["pose"]["az"].get<double>(), 1e-7);
}

struct BadArgs {
  const char* args;
  const char* message_contains;
};
class StaticsBadInput : public ::testing::TestWithParam<BadArgs> {};
INSTANTIATE_TEST_SUITE_P(
    Cases, StaticsBadInput,
    ::testing::Values(BadArgs{"--activation LR=0.2,MR=0.2,SR=0.1,IR=0.1,SO=0.1", "missing muscle IO"},
                      BadArgs{"--activation LR=1.2,MR=0.2,SR=0.1,IR=0.1,SO=0.1,IO=0.1", "LR must be in [0, 1]"},
                      BadArgs{"--activation LR=0.2,XR=0.2,SR=0.1,IR=0.1,SO=0.1,IO=0.1", "unknown muscle \"XR\""},
                      BadArgs{"--activation LR=abc,MR=0.2,SR=0.1,IR=0.1,SO=0.1,IO=0.1", "LR must be a number"},
                      BadArgs{"--activation LR=0.2,LR=0.2,SR=0.1,IR=0.1,SO=0.1,IO=0.1", "given twice"},
                      BadArgs{"", "--activation"},
                      BadArgs{"--activation LR=0.2,MR=0.2,SR=0.1,IR=0.1,SO=0.1,IO=0.1 --eye middle", "--eye"},
                      BadArgs{"--activation LR=0.2,MR=0.2,SR=0.1,IR=0.1,SO=0.1,IO=0.1 --model nope", "--model"},
                      BadArgs{"--activation LR=0.2,MR=0.2,SR=0.1,IR=0.1,SO=0.1,IO=0.1 --frob", "--frob"}),
    [](const auto& info) { return "case" + std::to_string(info.index); });

TEST_P(StaticsBadInput, ExitsTwoAndNamesTheArgument) {
  const CliRun r = run(std::string("statics ") + GetParam().args + " --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.out.empty()) << "nothing may be printed on stdout on failure";
  EXPECT_NE(r.err.find(GetParam().message_contains), std::string::npos) << r.err;
}

TEST(Cli, ModelShowJsonHasBothEyesAndPrimaryValues) {
  const CliRun r = run("model show --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["model"], "openeyesim-2016");
  for (const char* side : {"right", "left"}) {
    const auto& mr = j["eyes"][side]["muscles"]["MR"];
    EXPECT_GT(mr["primary"]["path_length_mm"].get<double>(), 30);
    EXPECT_EQ(mr["primary"]["moment_arm_mm"].size(), 3u);
  }
  EXPECT_DOUBLE_EQ(j["eyes"]["left"]["muscles"]["MR"]["insertion_mm"][0].get<double>(),
                   -j["eyes"]["right"]["muscles"]["MR"]["insertion_mm"][0].get<double>());
  EXPECT_EQ(run("model show").code, 0);
  EXPECT_EQ(run("model").code, 2);
  EXPECT_EQ(run("model show --model /nonexistent.json").code, 2);
}

TEST(Cli, ValidatePassesOnTheDefaultModel) {
  const CliRun r = run("validate --json");
  EXPECT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["failures"], 0);
  EXPECT_GE(j["rows"].size(), 10u);
}

}  // namespace
