// Persistent sweep workers: the runner's handle on a worker process and the worker's request loop
// (worker.hpp).
#include "teleassist/sweep/worker.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "teleassist/core/error.hpp"

namespace teleassist::sweep {
namespace {

namespace fs = std::filesystem;

constexpr int kChannelFd = 3;  // the worker's end of the socket pair

double CpuSeconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// resident memory now (not the peak): the second field of /proc/self/statm, in pages
long ResidentKb() {
  std::ifstream in("/proc/self/statm");
  long size = 0, resident = 0;
  in >> size >> resident;
  return resident * (::sysconf(_SC_PAGESIZE) / 1024);
}

bool WriteAll(int fd, const std::string& data) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::send(fd, data.data() + done, data.size() - done, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// one request: "<config>\0<out>\0"; false at the end of the stream
bool ReadRequest(int fd, std::string* pending, std::string* config, std::string* out) {
  for (;;) {
    const std::size_t first = pending->find('\0');
    const std::size_t second =
        first == std::string::npos ? std::string::npos : pending->find('\0', first + 1);
    if (second != std::string::npos) {
      *config = pending->substr(0, first);
      *out = pending->substr(first + 1, second - first - 1);
      pending->erase(0, second + 1);
      return true;
    }
    char buffer[4096];
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw core::IoError("sweep-worker", std::string("request: ") + std::strerror(errno));
    if (n == 0) {
      if (!pending->empty()) throw core::IoError("sweep-worker", "a truncated request");
      return false;
    }
    pending->append(buffer, static_cast<std::size_t>(n));
  }
}

// stdout and stderr into `log` (the trial's output, as the one-process-per-trial runner had it)
void RedirectOutput(const fs::path& log) {
  std::fflush(stdout);
  std::fflush(stderr);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw core::IoError(log.string(), std::string("cannot create: ") + std::strerror(errno));
  ::dup2(fd, STDOUT_FILENO);
  ::dup2(fd, STDERR_FILENO);
  ::close(fd);
}

}  // namespace

WorkerProcess::WorkerProcess(const fs::path& program, const fs::path& out_dir) {
  int pair[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, pair) != 0) {
    throw core::IoError(out_dir.string(),
                        std::string("cannot create a worker's channel: ") + std::strerror(errno));
  }
  // everything the child needs, prepared before fork (only async-signal-safe calls after it)
  const std::string program_s = program.string(), out_s = out_dir.string();
  const char* argv[] = {program_s.c_str(), "sweep-worker", "--out", out_s.c_str(), nullptr};
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(pair[0]);
    ::close(pair[1]);
    throw core::IoError(out_s, std::string("cannot start a worker: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGPIPE, SIG_DFL);  // as a trial started from a shell has it
    const int null = ::open("/dev/null", O_RDWR);
    if (null >= 0) {
      ::dup2(null, STDIN_FILENO);
      ::dup2(null, STDOUT_FILENO);
      if (null > STDERR_FILENO) ::close(null);
    }
    const int channel = ::fcntl(pair[1], F_DUPFD, 10);  // above 3, then onto 3 (without CLOEXEC)
    if (channel < 0 || ::dup2(channel, kChannelFd) < 0) ::_exit(127);
    ::close(channel);
    ::execv(program_s.c_str(), const_cast<char* const*>(argv));
    ::_exit(127);
  }
  ::close(pair[1]);
  pid_ = pid;
  reply_fd_ = request_fd_ = pair[0];
  ::fcntl(reply_fd_, F_SETFL, ::fcntl(reply_fd_, F_GETFL) | O_NONBLOCK);
}

WorkerProcess::~WorkerProcess() {
  if (request_fd_ >= 0) ::close(request_fd_);
  if (!waited_ && pid_ > 0) {
    ::kill(pid_, SIGKILL);
    Wait();
  }
}

bool WorkerProcess::Send(const fs::path& config, const fs::path& out) {
  std::string request = config.string();
  request.push_back('\0');
  request += out.string();
  request.push_back('\0');
  if (request_fd_ < 0 || !WriteAll(request_fd_, request)) return false;
  ++trials_;
  return true;
}

WorkerProcess::Received WorkerProcess::Receive(WorkerReply* reply) {
  for (;;) {
    const std::size_t end = buffer_.find('\n');
    if (end != std::string::npos) {
      const std::string line = buffer_.substr(0, end);
      buffer_.erase(0, end + 1);
      int code = -1;
      if (std::sscanf(line.c_str(), "%d %lf %ld", &code, &reply->cpu_s, &reply->rss_kb) == 3 &&
          code == 0) {
        return Received::kReply;
      }
      continue;  // not a reply: ignored (the worker's exit status tells what happened)
    }
    char chunk[256];
    const ssize_t n = ::read(reply_fd_, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      return errno == EAGAIN || errno == EWOULDBLOCK ? Received::kNothing : Received::kClosed;
    if (n == 0) return Received::kClosed;
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

void WorkerProcess::Retire() {
  if (request_fd_ >= 0) ::shutdown(request_fd_, SHUT_WR);
}

void WorkerProcess::Kill() {
  if (!waited_ && pid_ > 0) ::kill(pid_, SIGKILL);
}

int WorkerProcess::Wait() {
  int status = 0;
  while (!waited_) {
    const pid_t r = ::waitpid(pid_, &status, 0);
    if (r < 0 && errno == EINTR) continue;
    waited_ = true;
    if (r < 0) status = 0;
  }
  return status;
}

void ServeTrials(
    const std::function<void(const fs::path& config, const fs::path& out)>& run_trial) {
  // the channel stays this process's: programs a trial starts (ffmpeg) must not hold it open
  ::fcntl(kChannelFd, F_SETFD, FD_CLOEXEC);
  const int saved_out = ::fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 10);
  const int saved_err = ::fcntl(STDERR_FILENO, F_DUPFD_CLOEXEC, 10);
  std::string pending, config, out;
  while (ReadRequest(kChannelFd, &pending, &config, &out)) {
    const double cpu_before = CpuSeconds();
    RedirectOutput(fs::path(out) / "trial.log");
    run_trial(config, out);  // an exception ends the worker, its message in trial.log
    std::fflush(stdout);
    std::fflush(stderr);
    ::dup2(saved_out, STDOUT_FILENO);
    ::dup2(saved_err, STDERR_FILENO);
    char reply[96];
    std::snprintf(reply, sizeof reply, "0 %.6f %ld\n", CpuSeconds() - cpu_before, ResidentKb());
    if (!WriteAll(kChannelFd, reply)) return;  // the runner is gone
  }
}

}  // namespace teleassist::sweep
