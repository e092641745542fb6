#include "process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <thread>

namespace alula::kernel::conformance {
namespace {

constexpr std::size_t kOutputCap = 64 * 1024;

// A write end moved to a descriptor >= 10 (close-on-exec), so the child's dup2 onto
// 1, 2 and kReportFd can never clobber it.
int high_fd(int fd) {
  const int h = fcntl(fd, F_DUPFD_CLOEXEC, 10);
  close(fd);
  return h;
}

}  // namespace

std::string signal_text(int sig) {
  const char* name = strsignal(sig);
  return "signal " + std::to_string(sig) + ", " + (name != nullptr ? name : "unknown");
}

std::string last_line(const std::string& text, std::size_t max_chars) {
  std::size_t end = text.size();
  while (end > 0) {
    const std::size_t nl = text.rfind('\n', end - 1);
    const std::size_t begin = nl == std::string::npos ? 0 : nl + 1;
    std::string line = text.substr(begin, end - begin);
    if (line.find_first_not_of(" \t\r") != std::string::npos) {
      if (line.size() > max_chars) line = line.substr(0, max_chars) + "...";
      return line;
    }
    if (nl == std::string::npos) break;
    end = nl;
  }
  return "";
}

ChildOutcome run_child(const std::string& exe, const std::vector<std::string>& argv,
                       double timeout_seconds) {
  ChildOutcome o;
  int rep[2], out[2];
  if (pipe2(rep, O_CLOEXEC) != 0) {
    o.error = std::string("pipe: ") + std::strerror(errno);
    return o;
  }
  if (pipe2(out, O_CLOEXEC) != 0) {
    o.error = std::string("pipe: ") + std::strerror(errno);
    close(rep[0]);
    close(rep[1]);
    return o;
  }
  const int rep_w = high_fd(rep[1]);
  const int out_w = high_fd(out[1]);
  std::vector<char*> cargv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);

  const pid_t pid = fork();
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    const int null_fd = open("/dev/null", O_RDONLY);
    if (null_fd >= 0) dup2(null_fd, 0);
    dup2(out_w, 1);
    dup2(out_w, 2);
    dup2(rep_w, kReportFd);
    struct rlimit no_core {
      0, 0
    };
    setrlimit(RLIMIT_CORE, &no_core);
    execv(exe.c_str(), cargv.data());
    const char msg[] = "conformance: exec of the harness binary failed\n";
    [[maybe_unused]] const ssize_t w = write(2, msg, sizeof msg - 1);
    _exit(127);
  }
  close(rep_w);
  close(out_w);
  if (pid < 0) {
    o.error = std::string("fork: ") + std::strerror(errno);
    close(rep[0]);
    close(out[0]);
    return o;
  }
  o.started = true;

  using clock = std::chrono::steady_clock;
  const auto deadline =
      clock::now() + std::chrono::milliseconds(static_cast<long>(timeout_seconds * 1e3));
  auto remaining_ms = [&] {
    return static_cast<int>(std::max<long>(
        0, std::chrono::duration_cast<std::chrono::milliseconds>(deadline - clock::now())
               .count()));
  };
  pollfd fds[2] = {{rep[0], POLLIN, 0}, {out[0], POLLIN, 0}};
  std::string* sinks[2] = {&o.report, &o.output};
  int open_fds = 2;
  char buf[4096];
  while (open_fds > 0) {
    const int ms = remaining_ms();
    if (ms == 0) {
      o.timed_out = true;
      break;
    }
    const int n = poll(fds, 2, ms);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      const ssize_t got = read(fds[i].fd, buf, sizeof buf);
      if (got > 0) {
        sinks[i]->append(buf, static_cast<std::size_t>(got));
        if (i == 1 && o.output.size() > 2 * kOutputCap)
          o.output.erase(0, o.output.size() - kOutputCap);
      } else if (got == 0 || errno != EINTR) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (auto& f : fds)
    if (f.fd >= 0) close(f.fd);

  // The pipes are closed; the child may still be busy (or hang) on its way out.
  int status = 0;
  if (o.timed_out) kill(pid, SIGKILL);
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) {
      o.error = std::string("waitpid: ") + std::strerror(errno);
      return o;
    }
    if (!o.timed_out && remaining_ms() == 0) {
      o.timed_out = true;
      kill(pid, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (o.output.size() > kOutputCap) o.output.erase(0, o.output.size() - kOutputCap);
  if (WIFEXITED(status)) {
    o.exited = true;
    o.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    o.signalled = true;
    o.signal = WTERMSIG(status);
  }
  return o;
}

}  // namespace alula::kernel::conformance
