// Atomic writes of user data (engine/src/model/atomic_file.cpp): the old file or the new one, never half,
// and a refused write is a WriteError naming the path, with no temporary left behind.
#include "eyesim/engine/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "eyesim/engine/errors.hpp"

namespace eyesim {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(AtomicFile, ReplacesTheWholeFileAndLeavesNoTemporary) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("atomic_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "chart.svg";
  write_file_atomically(file.string(), "a long first version of the file\n");
  write_file_atomically(file.string(), "short\n");
  EXPECT_EQ(slurp(file), "short\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(AtomicFile, PipesAndDevicesAreWrittenIntoNotReplaced) {
  // `-o /dev/stdout` or a FIFO: renaming a temporary over it would destroy the device node.
  const fs::path dir = fs::path(::testing::TempDir()) / ("atomic_fifo_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string fifo = (dir / "pipe").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = slurp(fifo); });
  write_file_atomically(fifo, "through the pipe\n");
  reader.join();
  EXPECT_EQ(received, "through the pipe\n");
  EXPECT_TRUE(fs::is_fifo(fifo)) << "the FIFO must still be a FIFO";
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1) << "no temporary left";
  fs::remove_all(dir);
  // A directory is refused, not replaced.
  EXPECT_THROW(write_file_atomically(::testing::TempDir(), "x"), WriteError);
}

TEST(AtomicFile, UnwritablePathIsAWriteErrorNamingThePath) {
  try {
    write_file_atomically("/nonexistent/dir/report.pdf", "x");
    FAIL() << "no exception";
  } catch (const WriteError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/dir/report.pdf: cannot write", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace eyesim
