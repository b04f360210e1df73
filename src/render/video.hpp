#pragma once

#include <sys/types.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "formation/io/atomic_file.hpp"
#include "formation/render/final_image.hpp"

namespace formation::render {

/// The ffmpeg on PATH, if there is one.
std::optional<std::string> find_ffmpeg();

/// Streams frames into an H.264 MP4 through an ffmpeg child process (no
/// shell: the path reaches ffmpeg as one argument). Every frame must have
/// the first frame's size. The caller should ignore SIGPIPE, so a failing
/// ffmpeg shows as an io::FileError here rather than ending the program.
/// ffmpeg writes a temporary beside path (an io::AtomicFile's), renamed onto
/// path by finish() once ffmpeg has succeeded. Every failure is thrown as an
/// io::FileError naming the path.
class VideoEncoder {
 public:
  /// Makes the temporary; ffmpeg starts with the first frame.
  VideoEncoder(const std::string& ffmpeg, const std::string& path, double fps);
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;
  ~VideoEncoder();

  void add_frame(const PixelBuffer& frame);
  /// Closes the stream, waits for ffmpeg and puts the file in place.
  void finish();

 private:
  [[noreturn]] void fail(const std::string& why) const;
  void start(int width, int height);
  /// Closes ffmpeg's input and waits for it to end, keeping its wait status.
  void stop_ffmpeg() noexcept;

  std::string ffmpeg_;
  std::string path_;
  std::unique_ptr<io::AtomicFile> file_;
  double fps_;
  int width_ = 0;
  int height_ = 0;
  int fd_ = -1;
  pid_t child_ = -1;
  int status_ = -1;  // ffmpeg's wait status once it ended; -1: it never ran
};

/// Writes an animated GIF (looping) with a fixed palette: a 6x6x6 colour
/// cube and a ramp of 40 greys, through an io::AtomicFile: the file is at
/// path only once finish() has written it whole. Every failure is thrown as
/// an io::FileError naming the path.
class GifEncoder {
 public:
  /// Opens path; frames are shown for delay_s each.
  GifEncoder(const std::string& path, double delay_s);
  GifEncoder(const GifEncoder&) = delete;
  GifEncoder& operator=(const GifEncoder&) = delete;
  ~GifEncoder();

  void add_frame(const PixelBuffer& frame);
  /// Writes the trailer, closes the file and puts it in place.
  void finish();

 private:
  [[noreturn]] void fail(const std::string& why) const;
  /// Throws the write failure the file kept, else fail(giflib's reason).
  [[noreturn]] void fail_gif(int gif_error) const;
  /// Writes the trailer (when frames came) and frees giflib's state;
  /// returns giflib's error code, 0 when all went well.
  int close_gif();

  void* gif_ = nullptr;  // GifFileType*, kept out of this header
  std::string path_;
  std::unique_ptr<io::AtomicFile> file_;
  int delay_cs_;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace formation::render
