#include "render/video.hpp"

#include <fcntl.h>
#include <gif_lib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace formation::render {

std::optional<std::string> find_ffmpeg() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/ffmpeg";
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return std::nullopt;
}

namespace {

bool write_all(int fd, const unsigned char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t k = ::write(fd, data, n);
    if (k < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

}  // namespace

VideoEncoder::VideoEncoder(const std::string& ffmpeg, const std::string& path, double fps)
    : ffmpeg_(ffmpeg), path_(path), fps_(fps) {
  if (!(fps_ > 0.0)) throw std::invalid_argument("cannot write video '" + path + "': frames per second must be > 0");
  file_ = std::make_unique<io::AtomicFile>(path);
}

// Not finished (an error elsewhere, an exception): ffmpeg is waited for and
// what it wrote is dropped with file_, never put in place.
VideoEncoder::~VideoEncoder() { stop_ffmpeg(); }

void VideoEncoder::fail(const std::string& why) const {
  throw io::FileError("cannot write video '" + path_ + "': " + why);
}

void VideoEncoder::start(int width, int height) {
  width_ = width;
  height_ = height;
  int fds[2];
  // Close-on-exec: ffmpeg inherits only the read end, as its stdin.
  if (pipe2(fds, O_CLOEXEC) != 0) fail(std::strerror(errno));
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps_);
  // Cairo's RGB24 is 0xXXRRGGBB in native order: bytes B, G, R, X here.
  // H.264 in yuv420p wants even sides, hence the pad.
  std::vector<std::string> args = {ffmpeg_,
                                   "-hide_banner",
                                   "-loglevel",
                                   "error",
                                   "-y",
                                   "-f",
                                   "rawvideo",
                                   "-pix_fmt",
                                   "bgr0",
                                   "-s",
                                   size,
                                   "-r",
                                   rate,
                                   "-i",
                                   "-",
                                   "-vf",
                                   "pad=ceil(iw/2)*2:ceil(ih/2)*2:color=white",
                                   "-c:v",
                                   "libx264",
                                   "-pix_fmt",
                                   "yuv420p",
                                   "-movflags",
                                   "+faststart",
                                   file_->temp_path().string()};
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  child_ = fork();
  if (child_ < 0) {
    const int err = errno;
    close(fds[0]);
    close(fds[1]);
    fail(std::strerror(err));
  }
  if (child_ == 0) {
    signal(SIGPIPE, SIG_DFL);  // the caller ignores it; ffmpeg need not
    dup2(fds[0], STDIN_FILENO);
    close(fds[0]);
    close(fds[1]);
    const int null = open("/dev/null", O_WRONLY);
    if (null >= 0) dup2(null, STDOUT_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(fds[0]);
  fd_ = fds[1];
}

void VideoEncoder::add_frame(const PixelBuffer& frame) {
  if (child_ < 0) start(frame.width, frame.height);
  if (frame.width != width_ || frame.height != height_) fail("frames differ in size");
  for (int y = 0; y < frame.height; ++y) {
    const unsigned char* row = frame.data.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(frame.stride);
    if (!write_all(fd_, row, static_cast<std::size_t>(frame.width) * 4)) {
      fail(std::string("ffmpeg stopped reading (") + std::strerror(errno) + ")");
    }
  }
}

void VideoEncoder::stop_ffmpeg() noexcept {
  if (fd_ >= 0) {
    close(fd_);
    fd_ = -1;
  }
  if (child_ > 0) {
    int status = 0;
    while (waitpid(child_, &status, 0) < 0 && errno == EINTR) {
    }
    child_ = -1;
    status_ = status;
  }
}

void VideoEncoder::finish() {
  stop_ffmpeg();
  if (width_ == 0) fail("no frames");
  if (!(WIFEXITED(status_) && WEXITSTATUS(status_) == 0)) {
    fail("ffmpeg failed (exit status " + std::to_string(WIFEXITED(status_) ? WEXITSTATUS(status_) : -1) + ")");
  }
  // ffmpeg wrote the temporary by name; ours is the same file, flushed and
  // renamed here. Dropped on an error, it is removed with this encoder.
  file_->commit();
}

namespace {

// The palette: a 6x6x6 colour cube (indices 0-215) and 40 greys (216-255).
// Greys get their own ramp because the cube's 6 levels would tint a
// mid-grey obstacle or anti-aliased text with the nearest cube colour.
constexpr int kLevels = 6;
constexpr int kCube = kLevels * kLevels * kLevels;
constexpr int kGreys = 256 - kCube;

int quantize(int value, int levels) { return (value * (levels - 1) + 127) / 255; }

GifPixelType palette_index(int r, int g, int b) {
  if (std::max({r, g, b}) - std::min({r, g, b}) < 16) {
    return static_cast<GifPixelType>(kCube + quantize((r + g + b) / 3, kGreys));
  }
  return static_cast<GifPixelType>((quantize(r, kLevels) * kLevels + quantize(g, kLevels)) * kLevels +
                                   quantize(b, kLevels));
}

// giflib's OutputFunc: the encoder's bytes into its AtomicFile (UserData).
int gif_output(GifFileType* gif, const GifByteType* data, int length) {
  auto* file = static_cast<io::AtomicFile*>(gif->UserData);
  return file->write_or_keep_failure({reinterpret_cast<const char*>(data), static_cast<std::size_t>(length)}) ? length
                                                                                                              : 0;
}

}  // namespace

GifEncoder::GifEncoder(const std::string& path, double delay_s)
    : path_(path), delay_cs_(std::clamp(static_cast<int>(std::lround(delay_s * 100.0)), 2, 65535)) {
  file_ = std::make_unique<io::AtomicFile>(path);
  // giflib hands its bytes to gif_output, which writes them to file_.
  int err = 0;
  GifFileType* gif = EGifOpen(file_.get(), gif_output, &err);
  if (gif == nullptr) fail_gif(err);
  EGifSetGifVersion(gif, true);  // GIF89a: animation needs its extension blocks
  gif_ = gif;
}

// Not finished: giflib's state is freed and the file dropped with file_.
GifEncoder::~GifEncoder() { close_gif(); }

void GifEncoder::fail(const std::string& why) const { throw io::FileError("cannot write GIF '" + path_ + "': " + why); }

void GifEncoder::fail_gif(int gif_error) const {
  // A failed write shows in giflib as E_GIF_ERR_WRITE_FAILED; the file says why.
  file_->check();
  const char* why = GifErrorString(gif_error);
  fail(why != nullptr ? why : "giflib failed");
}

void GifEncoder::add_frame(const PixelBuffer& frame) {
  if (gif_ == nullptr) throw std::logic_error("GifEncoder::add_frame after finish()");
  auto* gif = static_cast<GifFileType*>(gif_);
  if (width_ == 0) {
    width_ = frame.width;
    height_ = frame.height;
    GifColorType colours[256] = {};
    int i = 0;
    for (int r = 0; r < kLevels; ++r) {
      for (int g = 0; g < kLevels; ++g) {
        for (int b = 0; b < kLevels; ++b, ++i) {
          colours[i] = {static_cast<GifByteType>(r * 255 / (kLevels - 1)),
                        static_cast<GifByteType>(g * 255 / (kLevels - 1)),
                        static_cast<GifByteType>(b * 255 / (kLevels - 1))};
        }
      }
    }
    for (int k = 0; k < kGreys; ++k, ++i) {
      const auto v = static_cast<GifByteType>(k * 255 / (kGreys - 1));
      colours[i] = {v, v, v};
    }
    ColorMapObject* map = GifMakeMapObject(256, colours);
    const bool ok = map != nullptr && EGifPutScreenDesc(gif, width_, height_, 8, 0, map) == GIF_OK;
    GifFreeMapObject(map);
    // NETSCAPE2.0 application block: loop forever.
    unsigned char app[] = "NETSCAPE2.0";
    unsigned char loop[] = {1, 0, 0};
    if (!ok || EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE) != GIF_OK ||
        EGifPutExtensionBlock(gif, 11, app) != GIF_OK || EGifPutExtensionBlock(gif, 3, loop) != GIF_OK ||
        EGifPutExtensionTrailer(gif) != GIF_OK) {
      fail_gif(gif->Error);
    }
  }
  if (frame.width != width_ || frame.height != height_) fail("frames differ in size");
  unsigned char control[4] = {0, static_cast<unsigned char>(delay_cs_ & 0xff),
                              static_cast<unsigned char>(delay_cs_ >> 8), 0};
  if (EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, 4, control) != GIF_OK ||
      EGifPutImageDesc(gif, 0, 0, width_, height_, false, nullptr) != GIF_OK) {
    fail_gif(gif->Error);
  }
  std::vector<GifPixelType> line(static_cast<std::size_t>(width_));
  for (int y = 0; y < height_; ++y) {
    const unsigned char* row = frame.data.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(frame.stride);
    for (int x = 0; x < width_; ++x) {
      const unsigned char* px = row + 4 * static_cast<std::ptrdiff_t>(x);  // B, G, R, X
      line[static_cast<std::size_t>(x)] = palette_index(px[2], px[1], px[0]);
    }
    if (EGifPutLine(gif, line.data(), width_) != GIF_OK) fail_gif(gif->Error);
  }
}

int GifEncoder::close_gif() {
  if (gif_ == nullptr) return 0;
  int err = 0;
  const bool closed = EGifCloseFile(static_cast<GifFileType*>(gif_), &err) == GIF_OK;
  gif_ = nullptr;
  return closed ? 0 : (err != 0 ? err : E_GIF_ERR_CLOSE_FAILED);
}

void GifEncoder::finish() {
  if (const int err = close_gif(); err != 0) fail_gif(err);
  if (width_ == 0) fail("no frames");
  // A write giflib failed shows here: commit() throws the file's reason first.
  file_->commit();
}

}  // namespace formation::render
