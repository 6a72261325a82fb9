// Rendered evidence in bounded memory: animations are encoded as the frames come, so the peak
// memory of simulate --render does not grow with the plan; plan diagrams of long plans and
// legends of many objects stay bounded; sizes beyond image_limits.h are refused up front (exit
// 2, naming the flag, nothing written). Peak memory is the child's ru_maxrss from wait4.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "rearrange/render/animation.h"
#include "rearrange/render/image.h"
#include "support/cli_runner.h"

namespace rearrange::testing {
namespace {

const std::string kScenes = REARRANGE_SCENES;

// AddressSanitizer keeps freed memory in quarantine (256 MB) and shadows all of it: peak memory
// says nothing there, so sanitizer builds run the commands and check everything else.
#ifdef REARRANGE_SANITIZE_BUILD
constexpr bool kMeasuresMemory = false;
#else
constexpr bool kMeasuresMemory = true;
#endif

struct Measured {
  int exit_code = -1;
  long max_rss_kb = 0;
  std::string err;
};

// Runs the CLI with these arguments (no shell) and reads its peak resident memory. llvmpipe is
// kept to one thread, so the figure does not follow the machine's load. wait4's ru_maxrss is the
// largest of the process and its children: where ffmpeg is installed, the MP4 encoder's
// (180-310 MB, growing with the cores x264 threads over) would stand in for ours, so the PATH
// holds no programs and the figure is the CLI's own. What is measured is the memory our code
// holds, not how glibc's heap fragments: frames are megabyte blocks made on the render thread
// and freed on the encoder's, and once glibc raises its mmap threshold to their size they come
// from the heap, whose fragmentation follows the threads' timing (the long run's peak moved
// from 201 to 241 MB under load). A fixed threshold keeps every such block in a mapping of its
// own (190.1-190.5 MB over 6 loaded runs); the CLI itself keeps glibc's default, which renders
// 13% faster (4.1 against 4.6 s here).
Measured runMeasured(const std::vector<std::string>& args, const ScratchDir& io) {
  const std::string err_path = io.file("stderr");
  const std::string no_programs = io.file("no-programs");
  std::filesystem::create_directories(no_programs);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int out = ::open("/dev/null", O_WRONLY);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(out, 1);
    ::dup2(err, 2);
    ::setenv("LP_NUM_THREADS", "0", 1);
    ::setenv("PATH", no_programs.c_str(), 1);
    ::setenv("MALLOC_MMAP_THRESHOLD_", "262144", 1);
    std::vector<char*> argv{const_cast<char*>(REARRANGE_CLI)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(REARRANGE_CLI, argv.data());
    ::_exit(127);
  }
  Measured m;
  int status = 0;
  struct rusage usage {};
  if (pid > 0 && ::wait4(pid, &status, 0, &usage) == pid) {
    m.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    m.max_rss_kb = usage.ru_maxrss;
  }
  m.err = readText(err_path);
  return m;
}

// swap4's plan after `pairs` round trips of object 2 to a free spot and back; with `distinct`
// every trip goes to a spot of its own (a micrometre apart), so no two moves are the same.
std::string swap4WithRoundTrips(int pairs, bool distinct) {
  std::ostringstream s;
  s.precision(9);
  s << "{\"type\": \"tabletop-plan\", \"planner\": \"scripted\", \"status\": \"solved\", \"actions\": [\n";
  for (int k = 0; k < pairs; ++k) {
    const double x = 0.8 - (distinct ? k * 1e-6 : 0.0);
    s << "{\"object\": 2, \"pick\": [0.5, 0.2], \"place\": [" << x << ", 0.2]},\n"
      << "{\"object\": 2, \"pick\": [" << x << ", 0.2], \"place\": [0.5, 0.2]},\n";
  }
  s << "{\"object\": 1, \"pick\": [0.7, 0.5], \"place\": [0.8, 0.2]},\n"
       "{\"object\": 0, \"pick\": [0.3, 0.5], \"place\": [0.7, 0.5]},\n"
       "{\"object\": 1, \"pick\": [0.8, 0.2], \"place\": [0.3, 0.5]},\n"
       "{\"object\": 3, \"pick\": [0.5, 0.8], \"place\": [0.2, 0.2]},\n"
       "{\"object\": 2, \"pick\": [0.5, 0.2], \"place\": [0.5, 0.8]}]}\n";
  return s.str();
}

render::Image testFrame(int w, int h, int k) {
  render::Image img(w, h, render::Rgb{20, 40, 60});
  for (int x = 0; x < w; ++x) img.set(x, (k * 3) % h, render::Rgb{static_cast<std::uint8_t>(40 * k), 200, 10});
  return img;
}

TEST(BoundedMemory, SimulateRenderPeakMemoryDoesNotGrowWithThePlan) {
  ScratchDir dir;
  // 13 actions simulate about twice as long as swap4's 5: some 70 more 640 x 480 frames at
  // 2 fps, which kept in memory (as before) took 65 MB more (221 -> 287 MB)
  const std::string long_plan = dir.write("long.json", swap4WithRoundTrips(4, false));
  const auto run = [&](const std::string& plan, const std::string& ev) {
    return runMeasured({"simulate", kScenes + "/swap4.json", plan, "-o", dir.file(ev + "-report.json"), "--render",
                        dir.file(ev), "--fps", "2"},
                       dir);
  };
  const Measured short_run = run(kScenes + "/swap4.plan.json", "short");
  ASSERT_EQ(short_run.exit_code, 0) << short_run.err;
  const Measured long_run = run(long_plan, "long");
  ASSERT_EQ(long_run.exit_code, 0) << long_run.err;
  const render::GifInfo short_gif = render::readGifInfo(dir.file("short") + "/animation.gif");
  const render::GifInfo long_gif = render::readGifInfo(dir.file("long") + "/animation.gif");
  EXPECT_EQ(long_gif.width, 640 + 2 + 480);  // the top view of the square table beside the frame
  EXPECT_EQ(long_gif.height, 480);
  ASSERT_GT(long_gif.frames, short_gif.frames + 40) << "the long plan must make many more frames";
  if (kMeasuresMemory) {
    EXPECT_LT(long_run.max_rss_kb, short_run.max_rss_kb + 30 * 1024)
        << "short " << short_run.max_rss_kb << " kB (" << short_gif.frames << " frames), long " << long_run.max_rss_kb
        << " kB (" << long_gif.frames << " frames)";
  }
  std::cout << "simulate --render: " << short_run.max_rss_kb << " kB for " << short_gif.frames << " frames, "
            << long_run.max_rss_kb << " kB for " << long_gif.frames << " frames\n";
  // no temporary file is left beside the animation, and no MP4 was made (no ffmpeg on the PATH)
  for (const auto& e : std::filesystem::directory_iterator(dir.file("long"))) {
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
    EXPECT_NE(e.path().extension(), ".mp4") << e.path();
  }
}

TEST(BoundedMemory, PlanDiagramOfManyDistinctMovesStaysSmall) {
  ScratchDir dir;
  const std::string short_plan = dir.write("short.json", swap4WithRoundTrips(100, true));
  const std::string long_plan = dir.write("long.json", swap4WithRoundTrips(5000, true));
  const auto run = [&](const std::string& plan) {
    return runMeasured({"render", kScenes + "/swap4.json", plan, "-o", dir.file("d.png")}, dir);
  };
  const Measured short_run = run(short_plan);
  ASSERT_EQ(short_run.exit_code, 0) << short_run.err;
  const Measured long_run = run(long_plan);
  ASSERT_EQ(long_run.exit_code, 0) << long_run.err;
  std::cout << "render: " << short_run.max_rss_kb << " kB for 205 actions, " << long_run.max_rss_kb
            << " kB for 10005\n";
  // each of 10,000 arrows took 15 kB in llvmpipe's queue before it was flushed in batches
  if (kMeasuresMemory) {
    EXPECT_LT(long_run.max_rss_kb, short_run.max_rss_kb + 40 * 1024)
        << "short " << short_run.max_rss_kb << " kB, long " << long_run.max_rss_kb << " kB";
  }
  EXPECT_GT(render::readPng(dir.file("d.png")).width, 800);  // the view and its legend
}

TEST(BoundedMemory, LegendOfManyObjectsKeepsABoundedWidth) {
  ScratchDir dir;
  CliResult r = runCli("generate --objects 1000 --density 0.2 --seed 5 -o " + dir.file("many.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = runCli("render " + dir.file("many.json") + " -o " + dir.file("many.png") + " --width 400");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // one legend column per 24 objects before (4017 pixels wide); now at most 8 columns (1512)
  EXPECT_LT(render::readPng(dir.file("many.png")).width, 400 + 8 * 200);
}

void expectRefused(const std::string& args, const std::string& flag, const ScratchDir& dir) {
  const CliResult r = runCli(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(flag), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("limit"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("bad_alloc"), std::string::npos) << r.err;
  EXPECT_EQ(dir.count(), 2u) << args << ": nothing but the inputs may be written";
}

TEST(BoundedMemory, HugeImageSizesAreRefusedUpFrontNamingTheFlag) {
  ScratchDir dir;
  const std::string inst = dir.write("inst.json", readText(kScenes + "/swap4.json"));
  const std::string plan = dir.write("plan.json", readText(kScenes + "/swap4.plan.json"));
  const std::string sim = "simulate " + inst + " " + plan + " -o " + dir.file("r.json") + " --render " + dir.file("ev");
  expectRefused(sim + " --width 8192 --height 8192", "--width/--height", dir);
  expectRefused(sim + " --width 8000 --view top", "--width", dir);  // 8000 x 8000 from the square table
  expectRefused(sim + " --width 9000", "--width: must be between 16 and 8192", dir);
  expectRefused("render " + inst + " " + plan + " -o " + dir.file("p.png") + " --view perspective --width 8192 --height 4096",
                "--width/--height", dir);
  expectRefused("render " + inst + " " + plan + " -o " + dir.file("p.png") + " --width 6000", "--width", dir);
  expectRefused("lattice simulate " + kScenes + "/lattice/fig3-1x8.json " + kScenes + "/lattice/fig3-1x8.plan.json -o " +
                    dir.file("r.json") + " --render " + dir.file("ev") + " --width 5000 --height 5000",
                "--width/--height", dir);
}

TEST(BoundedMemory, AnIdRenderBeyondTheLimitIsRefusedBeforeSimulating) {
  ScratchDir dir;
  // a 3 m table at 8 pixels per mm: a 24000 x 24000 ID render
  std::string text = readText(kScenes + "/swap4.json");
  text.replace(text.find("[1.0, 1.0]"), 10, "[3.0, 3.0]");
  const std::string inst = dir.write("inst.json", text);
  const std::string plan = dir.write("plan.json", readText(kScenes + "/swap4.plan.json"));
  expectRefused("simulate " + inst + " " + plan + " -o " + dir.file("r.json") + " --render " + dir.file("ev") +
                    " --id-resolution 8 --width 160 --height 120",
                "--id-resolution", dir);
}

TEST(GifStreamWriterTest, FramesAreEncodedAsTheyComeAndTheFileAppearsAtFinish) {
  ScratchDir dir;
  const std::string path = dir.file("a.gif");
  std::string first_bytes;
  for (int round = 0; round < 2; ++round) {
    std::filesystem::remove(path);
    render::GifStreamWriter gif(path, 10);
    for (int k = 0; k < 7; ++k) gif.add(testFrame(50, 30, k));
    EXPECT_EQ(gif.frames(), 7u);
    EXPECT_FALSE(std::filesystem::exists(path)) << "only the temporary file exists before finish";
    EXPECT_EQ(dir.count(), 1u);
    EXPECT_THROW(gif.add(testFrame(51, 30, 0)), std::invalid_argument);
    ASSERT_TRUE(gif.finish());
    const render::GifInfo info = render::readGifInfo(path);
    EXPECT_EQ(info.width, 50);
    EXPECT_EQ(info.height, 30);
    EXPECT_EQ(info.frames, 7);
    EXPECT_EQ(dir.count(), 1u);
    // the same frames give the same bytes
    if (round == 0) first_bytes = readText(path);
    else EXPECT_EQ(readText(path), first_bytes);
  }
}

TEST(GifStreamWriterTest, AnUnfinishedOrEmptyAnimationLeavesNoFile) {
  ScratchDir dir;
  {
    render::GifStreamWriter gif(dir.file("a.gif"), 10);
    gif.add(testFrame(40, 20, 1));
    gif.add(testFrame(40, 20, 2));
  }  // destroyed unfinished: an exception during the episode
  EXPECT_EQ(dir.count(), 0u);
  render::GifStreamWriter empty(dir.file("b.gif"), 10);
  EXPECT_FALSE(empty.finish());
  EXPECT_EQ(dir.count(), 0u);
}

// ffmpeg is not always installed: a stand-in on the PATH records what it is piped, so the
// streaming to it (started at the first frame, temporary file renamed at finish) is tested
// everywhere.
class FakeFfmpeg {
 public:
  FakeFfmpeg(const ScratchDir& dir, bool fail) : old_path_(std::getenv("PATH") ? std::getenv("PATH") : "") {
    const std::string bin = dir.file("bin");
    std::filesystem::create_directory(bin);
    std::ofstream(bin + "/ffmpeg") << "#!/bin/sh\n"
                                   << (fail ? "cat >/dev/null; exit 1\n"
                                            : "for a; do out=\"$a\"; done\ncat > \"$out\"\n");
    std::filesystem::permissions(bin + "/ffmpeg", std::filesystem::perms::owner_all);
    ::setenv("PATH", (bin + ":" + old_path_).c_str(), 1);
  }
  ~FakeFfmpeg() { ::setenv("PATH", old_path_.c_str(), 1); }

 private:
  std::string old_path_;
};

TEST(Mp4StreamWriterTest, FramesArePipedToFfmpegAndTheFileIsRenamedAtFinish) {
  ScratchDir dir;
  FakeFfmpeg fake(dir, false);
  const std::string path = dir.file("a.mp4");
  render::Mp4StreamWriter mp4(path, 10);
  ASSERT_TRUE(mp4.enabled());
  for (int k = 0; k < 5; ++k) mp4.add(testFrame(32, 16, k));
  EXPECT_FALSE(std::filesystem::exists(path));
  ASSERT_TRUE(mp4.finish());
  EXPECT_EQ(std::filesystem::file_size(path), 5u * 32 * 16 * 3);
  EXPECT_EQ(dir.count(), 2u);  // bin/ and a.mp4
}

TEST(Mp4StreamWriterTest, AFailingFfmpegLeavesNoFile) {
  ScratchDir dir;
  FakeFfmpeg fake(dir, true);
  {
    render::Mp4StreamWriter mp4(dir.file("a.mp4"), 10);
    for (int k = 0; k < 3; ++k) mp4.add(testFrame(32, 16, k));
    EXPECT_THROW(mp4.finish(), std::runtime_error);
  }
  {
    render::Mp4StreamWriter unfinished(dir.file("b.mp4"), 10);
    unfinished.add(testFrame(32, 16, 0));
  }
  EXPECT_EQ(dir.count(), 1u);  // bin/ only
}

}  // namespace
}  // namespace rearrange::testing
