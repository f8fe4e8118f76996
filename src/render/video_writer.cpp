#include "teleassist/render/video_writer.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/error.hpp"

extern char** environ;

namespace teleassist::render {
namespace {

constexpr std::size_t kMaxErrorText = 2000;  // characters of ffmpeg's output quoted in errors

void IgnoreSigpipe() {
  static std::once_flag once;
  std::call_once(once, [] { std::signal(SIGPIPE, SIG_IGN); });
}

std::string ExitDescription(int status) {
  if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "status " + std::to_string(status);
}

}  // namespace

VideoWriter::VideoWriter(const std::filesystem::path& target, int width, int height,
                         const VideoOptions& options)
    : target_(target), temporary_(core::TemporaryNameFor(target)), width_(width), height_(height) {
  if (width < 2 || height < 2 || width % 2 != 0 || height % 2 != 0) {
    throw std::invalid_argument("render::VideoWriter(" + target.string() + "): frame size " +
                                std::to_string(width) + "x" + std::to_string(height) +
                                " refused: H.264 in yuv420p needs an even width and height");
  }
  if (options.fps < 1 || options.fps > 1000) {
    throw std::invalid_argument("render::VideoWriter(" + target.string() + "): fps " +
                                std::to_string(options.fps) + " out of range 1..1000");
  }
  IgnoreSigpipe();
  const std::filesystem::path folder = target.parent_path();
  std::error_code ec;
  if (!folder.empty() && !std::filesystem::is_directory(folder, ec)) {
    throw core::IoError(target.string(), "cannot create output file (folder '" + folder.string() +
                                             "' does not exist)");
  }

  // ffmpeg's stderr goes to a private temporary file, quoted when it fails
  std::string error_template =
      (std::filesystem::temp_directory_path() / "teleassist_ffmpeg_XXXXXX").string();
  const int error_fd = ::mkstemp(error_template.data());
  if (error_fd < 0) {
    throw core::IoError(target.string(), std::string("cannot create a temporary file for ffmpeg's "
                                                     "messages: ") +
                                             std::strerror(errno));
  }
  stderr_file_ = error_template;
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) {
    const int err = errno;
    ::close(error_fd);
    std::filesystem::remove(stderr_file_, ec);
    throw core::IoError(target.string(),
                        std::string("cannot create a pipe: ") + std::strerror(err));
  }

  // the command line (rows arrive top first: no vflip)
  const std::vector<std::string> args = {options.ffmpeg,
                                         "-nostdin",
                                         "-hide_banner",
                                         "-loglevel",
                                         "error",
                                         "-y",
                                         "-f",
                                         "rawvideo",
                                         "-pixel_format",
                                         "rgb24",
                                         "-video_size",
                                         std::to_string(width) + "x" + std::to_string(height),
                                         "-framerate",
                                         std::to_string(options.fps),
                                         "-i",
                                         "pipe:0",
                                         "-vf",
                                         "format=yuv420p",
                                         "-c:v",
                                         options.codec,
                                         "-preset",
                                         options.preset,
                                         "-crf",
                                         std::to_string(options.crf),
                                         "-movflags",
                                         "+faststart",
                                         "-f",
                                         "mp4",
                                         temporary_.string()};
  std::vector<char*> argv;
  for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
  argv.push_back(nullptr);

  // spawn with stdin from the pipe, stdout to /dev/null, stderr to the file, SIGPIPE default
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, error_fd, STDERR_FILENO);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t default_signals;
  sigemptyset(&default_signals);
  sigaddset(&default_signals, SIGPIPE);
  posix_spawnattr_setsigdefault(&attributes, &default_signals);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGDEF);
  const int spawn_error =
      ::posix_spawnp(&pid_, options.ffmpeg.c_str(), &actions, &attributes, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  ::close(pipe_fds[0]);
  ::close(error_fd);
  if (spawn_error != 0) {
    ::close(pipe_fds[1]);
    pid_ = -1;
    std::filesystem::remove(stderr_file_, ec);
    throw core::IoError(target.string(), "cannot run the video encoder '" + options.ffmpeg +
                                             "': " + std::strerror(spawn_error));
  }
  fd_ = pipe_fds[1];
}

VideoWriter::~VideoWriter() { Abandon(); }

void VideoWriter::Abandon() {
  std::error_code ec;
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
  }
  std::filesystem::remove(temporary_, ec);
  if (!stderr_file_.empty()) std::filesystem::remove(stderr_file_, ec);
}

std::string VideoWriter::ErrorOutput() const {
  std::ifstream in(stderr_file_);
  std::ostringstream text;
  text << in.rdbuf();
  std::string out = text.str();
  while (!out.empty() && std::isspace(static_cast<unsigned char>(out.back()))) out.pop_back();
  for (char& c : out) {
    if (c == '\n') c = ' ';
  }
  if (out.size() > kMaxErrorText) out = out.substr(0, kMaxErrorText) + "...";
  return out;
}

void VideoWriter::Fail(const std::string& problem) {
  // end the stream and collect ffmpeg's exit status and messages before cleaning up
  std::string description = problem;
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (pid_ > 0) {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    description += " (ffmpeg " + ExitDescription(status) + ")";
  }
  const std::string output = ErrorOutput();
  if (!output.empty()) description += ": " + output;
  Abandon();
  throw core::IoError(target_.string(), description);
}

void VideoWriter::AddFrame(const std::vector<std::uint8_t>& rgb) {
  const std::size_t expected = static_cast<std::size_t>(width_) * height_ * 3;
  if (rgb.size() != expected) {
    throw std::invalid_argument("render::VideoWriter::AddFrame(): " + std::to_string(rgb.size()) +
                                " bytes, expected " + std::to_string(expected) + " for " +
                                std::to_string(width_) + "x" + std::to_string(height_) + " rgb24");
  }
  if (fd_ < 0) throw std::logic_error("render::VideoWriter::AddFrame(): the writer is closed");
  const std::uint8_t* data = rgb.data();
  std::size_t left = rgb.size();
  while (left > 0) {
    const ssize_t written = ::write(fd_, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      Fail(err == EPIPE
               ? "the video encoder stopped reading frames (broken pipe) at frame " +
                     std::to_string(frames_)
               : std::string("cannot write a frame to the video encoder: ") + std::strerror(err));
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  ++frames_;
}

void VideoWriter::Close() {
  if (pid_ <= 0) throw std::logic_error("render::VideoWriter::Close(): already closed");
  if (frames_ == 0) Fail("no frames were added");
  ::close(fd_);
  fd_ = -1;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string description = "the video encoder failed (ffmpeg " + ExitDescription(status) + ")";
    const std::string output = ErrorOutput();
    if (!output.empty()) description += ": " + output;
    Abandon();
    throw core::IoError(target_.string(), description);
  }
  std::error_code ec;
  std::filesystem::rename(temporary_, target_, ec);
  if (ec) {
    Abandon();
    throw core::IoError(target_.string(),
                        "cannot rename the finished video into place: " + ec.message());
  }
  std::filesystem::remove(stderr_file_, ec);
  stderr_file_.clear();
}

}  // namespace teleassist::render
