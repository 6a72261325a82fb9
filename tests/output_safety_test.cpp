// Outputs never destroy what is at their path (issue 19): a regular file is replaced atomically,
// a symbolic link is written through to its target, a FIFO or character device is written to
// directly and stays what it is, a FIFO nobody reads is refused instead of waited on, and an
// output that is one of the command's inputs is refused before any work.
#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "rearrange/common/file_io.h"
#include "rearrange/common/input_error.h"
#include "support/cli_runner.h"

namespace rearrange {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::readText;
using testing::runCli;
using testing::ScratchDir;

const std::string kScenes = REARRANGE_SCENES;
const std::string kGenerate = "generate --objects 3 --density 0.2 --seed 4 -o ";

TEST(OutputSafety, ARegularFileIsReplacedAndKeepsItsMode) {
  ScratchDir dir;
  const std::string out = dir.write("out.json", "old");
  ::chmod(out.c_str(), 0640);
  ASSERT_EQ(runCli(kGenerate + out).exit_code, 0);
  EXPECT_NE(readText(out).find("\"type\": \"tabletop\""), std::string::npos);
  struct stat st {};
  ASSERT_EQ(::stat(out.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);
  EXPECT_EQ(dir.count(), 1u);  // no temporary file left beside it
}

TEST(OutputSafety, ASymlinkIsWrittenThroughAndStaysALink) {
  ScratchDir dir;
  const std::string target = dir.write("target.json", "old");
  fs::create_symlink("target.json", dir.file("link.json"));
  ASSERT_EQ(runCli(kGenerate + dir.file("link.json")).exit_code, 0);
  EXPECT_TRUE(fs::is_symlink(dir.file("link.json")));
  EXPECT_NE(readText(target).find("\"type\": \"tabletop\""), std::string::npos);
  // a dangling link creates its target
  fs::create_directory(dir.file("sub"));
  fs::create_symlink("sub/new.json", dir.file("dangling.json"));
  ASSERT_EQ(runCli(kGenerate + dir.file("dangling.json")).exit_code, 0);
  EXPECT_TRUE(fs::is_symlink(dir.file("dangling.json")));
  EXPECT_TRUE(fs::is_regular_file(dir.file("sub/new.json")));
}

TEST(OutputSafety, AFifoWithAReaderIsWrittenDirectlyAndStaysAFifo) {
  ScratchDir dir;
  const std::string fifo = dir.file("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  std::string got;
  std::thread reader([&] { got = readText(fifo); });
  // the reader may not have opened yet: the writer then sees no reader, so retry briefly
  CliResult r;
  for (int i = 0; i < 200; ++i) {
    r = runCli(kGenerate + fifo);
    if (r.exit_code == 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  reader.join();
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(got.find("\"type\": \"tabletop\""), std::string::npos);
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(dir.count(), 1u);
}

TEST(OutputSafety, AFifoWithoutAReaderIsRefusedAtOnce) {
  ScratchDir dir;
  const std::string fifo = dir.file("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const CliResult r = runCli(kGenerate + fifo);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("a FIFO with no reader"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_fifo(fifo));
}

// A null device of our own (only root may make one): it must stay a device.
TEST(OutputSafety, ACharacterDeviceIsWrittenToAndStaysADevice) {
  ScratchDir dir;
  const std::string dev = dir.file("null");
  if (::mknod(dev.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0)
    GTEST_SKIP() << "mknod needs root";
  ASSERT_EQ(runCli(kGenerate + dev).exit_code, 0);
  EXPECT_TRUE(fs::is_character_file(dev));
  ASSERT_EQ(runCli("render " + kScenes + "/swap4.json -o " + dev).exit_code, 0);
  EXPECT_TRUE(fs::is_character_file(dev));
}

TEST(OutputSafety, DirectoriesAndEmptyNamesAreRefused) {
  ScratchDir dir;
  fs::create_directory(dir.file("d"));
  CliResult r = runCli(kGenerate + dir.file("d"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("Is a directory"), std::string::npos) << r.err;
  r = runCli(kGenerate + "''");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("-o: must not be empty"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

// The temporary name does not grow with the target's: any name the file system takes works.
TEST(OutputSafety, ANameOfTheLongestLengthWorks) {
  ScratchDir dir;
  const std::string name = std::string(250, 'a') + ".json";  // 255 characters
  ASSERT_EQ(runCli(kGenerate + dir.file(name)).exit_code, 0);
  EXPECT_TRUE(fs::is_regular_file(dir.file(name)));
  EXPECT_EQ(dir.count(), 1u);
}

TEST(OutputSafety, AnOutputThatIsAnInputIsRefusedBeforeAnyWork) {
  ScratchDir dir;
  const std::string inst = dir.write("inst.json", readText(kScenes + "/swap4.json"));
  const std::string plan = dir.write("plan.json", readText(kScenes + "/swap4.plan.json"));
  fs::create_hard_link(inst, dir.file("hard.json"));
  fs::create_symlink("inst.json", dir.file("link.json"));
  const std::string before = readText(inst);
  for (const std::string& args :
       {"plan " + inst + " --planner trlb -o " + inst, "render " + inst + " -o " + inst,
        "render " + inst + " " + plan + " -o " + plan,
        "plan " + inst + " --planner trlb -o " + dir.file("hard.json"),
        "simulate " + inst + " " + plan + " -o " + dir.file("link.json")}) {
    const CliResult r = runCli(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find("is also an input"), std::string::npos) << args << "\n" << r.err;
  }
  EXPECT_EQ(readText(inst), before);
  EXPECT_EQ(readText(plan), readText(kScenes + "/swap4.plan.json"));
}

// The library call the program uses, for callers of the C++ API.
TEST(OutputSafety, OutputFileLeavesNothingWhenNotCommitted) {
  ScratchDir dir;
  {
    OutputFile out(dir.file("x.json"));
    out.write("partial");
  }
  EXPECT_EQ(dir.count(), 0u);
  EXPECT_THROW(OutputFile(dir.file("missing/x.json")), InputError);
}

}  // namespace
}  // namespace rearrange
