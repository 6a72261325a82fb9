#pragma once
// A program of any language run as a planner: started with text on its standard input and a few
// variables in its environment, its standard output and error collected, timed from outside and
// killed (with everything it started) past a deadline. Nothing it does can crash the caller:
// a command that cannot start, exits non-zero, dies, prints too much or overruns is an outcome.
#include <atomic>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace rearrange {

struct CommandDef {
  std::vector<std::string> argv;  // argv[0] is looked up on PATH
  std::string input;              // written to the command's standard input, then closed
  std::vector<std::pair<std::string, std::string>> environment;  // added to the caller's
  std::string working_directory;  // empty: the caller's
  double kill_after_s = 60;       // wall-clock deadline from the start
  std::size_t max_output_bytes = 256u << 20;  // stdout beyond this is killed and an error
  const std::atomic<bool>* stop = nullptr;    // when set, the command is killed at once
};

struct CommandOutcome {
  bool started = false;         // false: it could not be run (message says why)
  bool killed = false;          // past the deadline or the output cap, or stopped
  int exit_code = -1;           // when it exited by itself
  int signal = 0;               // when a signal ended it
  double seconds = 0;           // wall time from start to end
  std::string out, err;         // err keeps its last 64 KiB
  std::string message;          // a one-line description of anything that went wrong
};

CommandOutcome runCommand(const CommandDef& def);

}  // namespace rearrange
