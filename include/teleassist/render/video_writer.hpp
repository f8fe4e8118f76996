#pragma once
/// @file
/// H.264/MP4 video from RGB frames, encoded by the ffmpeg command-line program through a pipe.

#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace teleassist::render {

struct VideoOptions {
  int fps = 30;                   ///< frames per second, 1..1000
  std::string ffmpeg = "ffmpeg";  ///< the ffmpeg program (looked up in PATH unless it has a '/')
  std::string codec = "libx264";  ///< ffmpeg -c:v
  std::string preset = "veryfast";
  int crf = 23;  ///< constant rate factor (libx264 quality, lower is better)
};

/// Pipes raw rgb24 frames (top row first) into
///   ffmpeg -nostdin -hide_banner -loglevel error -y -f rawvideo -pixel_format rgb24
///          -video_size WxH -framerate FPS -i pipe:0 -vf format=yuv420p -c:v libx264
///          -preset veryfast -crf 23 -movflags +faststart -f mp4 <temporary>
/// and renames the temporary file onto the target on Close(). Rows are not flipped here (the
/// Renderer already returns the top row first).
///
/// SIGPIPE is ignored process-wide from the first VideoWriter on (a dead ffmpeg must not kill the
/// simulation); every write is checked, and any ffmpeg failure (program not found, early exit,
/// broken pipe, nonzero exit code) is a core::IoError naming the target and quoting ffmpeg's
/// error output. Destroyed without Close(), it stops ffmpeg and removes the temporary file.
class VideoWriter {
 public:
  /// @throws std::invalid_argument for odd or non-positive sizes (yuv420p needs even ones) or a
  ///         bad fps; core::IoError when the output folder does not exist or ffmpeg cannot start.
  VideoWriter(const std::filesystem::path& target, int width, int height,
              const VideoOptions& options = {});
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Sends one frame (width·height·3 bytes). @throws std::invalid_argument on a wrong size;
  /// core::IoError when ffmpeg has gone away.
  void AddFrame(const std::vector<std::uint8_t>& rgb);
  /// Ends the stream, waits for ffmpeg, checks its exit code and renames the file into place.
  /// @throws core::IoError.
  void Close();

  int frames() const { return frames_; }
  const std::filesystem::path& temporary() const { return temporary_; }

 private:
  [[noreturn]] void Fail(const std::string& problem);
  std::string ErrorOutput() const;
  void Abandon();

  std::filesystem::path target_;
  std::filesystem::path temporary_;
  std::filesystem::path stderr_file_;
  int width_;
  int height_;
  int fd_ = -1;     // write end of ffmpeg's stdin
  pid_t pid_ = -1;  // the ffmpeg process
  int frames_ = 0;
};

}  // namespace teleassist::render
