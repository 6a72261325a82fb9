#include "rearrange/common/external_command.h"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>

extern char** environ;

namespace rearrange {
namespace {

constexpr std::size_t kErrTail = 64u << 10;

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// In the child, between fork and exec: only async-signal-safe calls.
[[noreturn]] void execChild(int in, int out, int err, int status, pid_t parent, const char* dir,
                            std::vector<char*>& argv, std::vector<char*>& envp) {
  ::setpgid(0, 0);  // its own group, so a kill reaches whatever it starts
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(127);
  ::dup2(in, 0);
  ::dup2(out, 1);
  ::dup2(err, 2);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  ::signal(SIGPIPE, SIG_DFL);
  if (dir == nullptr || ::chdir(dir) == 0) ::execvpe(argv[0], argv.data(), envp.data());
  const int e = errno;
  if (::write(status, &e, sizeof e) < 0) {
  }
  ::_exit(127);
}

// The caller's environment with `extra` set, built before fork (setenv is no child's business).
std::vector<std::string> environmentWith(
    const std::vector<std::pair<std::string, std::string>>& extra) {
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) {
    const std::string entry = *e;
    const std::string name = entry.substr(0, entry.find('='));
    const bool replaced = std::any_of(extra.begin(), extra.end(),
                                      [&](const auto& kv) { return kv.first == name; });
    if (!replaced) env.push_back(entry);
  }
  for (const auto& [name, value] : extra) env.push_back(name + "=" + value);
  return env;
}

void setNonBlocking(int fd) { ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK); }

void killGroup(pid_t pid) {
  ::kill(-pid, SIGKILL);
  ::kill(pid, SIGKILL);
}

}  // namespace

CommandOutcome runCommand(const CommandDef& def) {
  CommandOutcome o;
  if (def.argv.empty() || def.argv[0].empty()) {
    o.message = "the command is empty";
    return o;
  }
  std::vector<std::string> args = def.argv;
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env = environmentWith(def.environment);
  std::vector<char*> envp;
  for (std::string& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);

  int in[2], out[2], err[2], status[2];
  if (::pipe2(in, O_CLOEXEC) != 0 || ::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(err, O_CLOEXEC) != 0 ||
      ::pipe2(status, O_CLOEXEC) != 0) {
    o.message = std::string("pipe: ") + std::strerror(errno);
    return o;
  }
  // A command that stops reading its input must not kill us with SIGPIPE: block it for this
  // thread while we write, and drop what became pending before unblocking.
  sigset_t pipe_set, old_mask;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  ::pthread_sigmask(SIG_BLOCK, &pipe_set, &old_mask);

  const auto t0 = Clock::now();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) execChild(in[0], out[1], err[1], status[1], parent,
                          def.working_directory.empty() ? nullptr : def.working_directory.c_str(),
                          argv, envp);
  for (int fd : {in[0], out[1], err[1], status[1]}) ::close(fd);
  if (pid < 0) {
    o.message = std::string("fork: ") + std::strerror(errno);
    for (int fd : {in[1], out[0], err[0], status[0]}) ::close(fd);
    ::pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
    return o;
  }
  ::setpgid(pid, pid);  // also here, so the group exists before the first kill
  int exec_errno = 0;
  const bool exec_failed = ::read(status[0], &exec_errno, sizeof exec_errno) == sizeof exec_errno;
  ::close(status[0]);

  int stdin_fd = in[1];
  std::size_t written = 0;
  if (def.input.empty() || exec_failed) {
    ::close(stdin_fd);
    stdin_fd = -1;
  } else {
    setNonBlocking(stdin_fd);
  }
  setNonBlocking(out[0]);
  setNonBlocking(err[0]);
  bool out_open = true, err_open = true;
  char buf[65536];
  while ((out_open || err_open) && !o.killed) {
    const double left = def.kill_after_s - since(t0);
    if (left <= 0 || (def.stop && def.stop->load())) {
      o.killed = true;
      o.message = left <= 0 ? "killed after " + std::to_string(def.kill_after_s) + " s"
                            : "stopped";
      break;
    }
    pollfd p[3];
    nfds_t n = 0;
    if (stdin_fd >= 0) p[n++] = {stdin_fd, POLLOUT, 0};
    if (out_open) p[n++] = {out[0], POLLIN, 0};
    if (err_open) p[n++] = {err[0], POLLIN, 0};
    const int ready = ::poll(p, n, static_cast<int>(std::clamp(left * 1000, 1.0, 50.0)));
    if (ready < 0 && errno != EINTR) break;
    if (ready <= 0) continue;
    for (nfds_t i = 0; i < n; ++i) {
      if (p[i].revents == 0) continue;
      if (p[i].fd == stdin_fd) {
        const ssize_t w = ::write(stdin_fd, def.input.data() + written, def.input.size() - written);
        if (w > 0) written += static_cast<std::size_t>(w);
        if ((w < 0 && errno != EAGAIN && errno != EINTR) || written == def.input.size()) {
          ::close(stdin_fd);  // done, or the command will not read more (EPIPE)
          stdin_fd = -1;
        }
        continue;
      }
      const bool is_out = p[i].fd == out[0];
      const ssize_t got = ::read(p[i].fd, buf, sizeof buf);
      if (got > 0) {
        std::string& into = is_out ? o.out : o.err;
        into.append(buf, static_cast<std::size_t>(got));
        if (!is_out && into.size() > 2 * kErrTail) into.erase(0, into.size() - kErrTail);
        if (is_out && into.size() > def.max_output_bytes) {
          o.killed = true;
          o.message = "printed more than " + std::to_string(def.max_output_bytes) + " bytes";
        }
      } else if (got == 0 || (errno != EAGAIN && errno != EINTR)) {
        (is_out ? out_open : err_open) = false;
      }
    }
  }
  if (stdin_fd >= 0) ::close(stdin_fd);
  ::close(out[0]);
  ::close(err[0]);
  // its output is closed; wait for its exit until the deadline
  int wstatus = 0;
  for (;;) {
    if (o.killed) killGroup(pid);
    const pid_t w = ::waitpid(pid, &wstatus, o.killed ? 0 : WNOHANG);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) break;
    if (!o.killed && (since(t0) >= def.kill_after_s || (def.stop && def.stop->load()))) {
      o.killed = true;
      o.message = "killed after " + std::to_string(def.kill_after_s) + " s";
    }
    if (!o.killed) ::usleep(2000);
  }
  killGroup(pid);  // whatever it left running in its group
  o.seconds = since(t0);
  const timespec zero{0, 0};
  while (::sigtimedwait(&pipe_set, nullptr, &zero) > 0) {
  }
  ::pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
  if (o.err.size() > kErrTail) o.err.erase(0, o.err.size() - kErrTail);

  if (exec_failed) {
    o.message = "cannot run '" + def.argv[0] + "': " + std::strerror(exec_errno);
    return o;
  }
  o.started = true;
  if (o.killed) return o;
  if (WIFEXITED(wstatus)) {
    o.exit_code = WEXITSTATUS(wstatus);
    if (o.exit_code != 0) o.message = "exited with status " + std::to_string(o.exit_code);
  } else if (WIFSIGNALED(wstatus)) {
    o.signal = WTERMSIG(wstatus);
    o.message = std::string("ended by signal ") + strsignal(o.signal);
  }
  return o;
}

}  // namespace rearrange
