#include "formation/io/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>

namespace formation::io {

namespace fs = std::filesystem;

namespace {

// Six letters or digits: 36^6 names, drawn afresh on a clash.
std::string random_tag() {
  static constexpr char kChars[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  std::random_device rd;
  std::uniform_int_distribution<int> pick(0, static_cast<int>(sizeof kChars) - 2);
  std::string tag(6, 'x');
  for (char& c : tag) c = kChars[pick(rd)];
  return tag;
}

}  // namespace

AtomicFile::AtomicFile(fs::path path) : path_(std::move(path)) {
  // O_EXCL with a name of our own rather than mkstemp: the file gets the
  // usual 0666 less the umask, not mkstemp's private 0600.
  for (int attempt = 0; attempt < 100; ++attempt) {
    temp_ = path_.parent_path() / (".tmp-" + random_tag() + "-" + path_.filename().string());
    if (open(O_EXCL) != EEXIST) break;
    error_.clear();
  }
  if (fd_ < 0) fail("no free temporary name beside it");
  check();
}

AtomicFile::AtomicFile(fs::path path, fs::path temp) : path_(std::move(path)), temp_(std::move(temp)) {
  open(O_TRUNC);
  check();
}

int AtomicFile::open(int flags) {
  fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | flags, 0666);
  if (fd_ >= 0) {
    created_ = true;
    return 0;
  }
  const int err = errno;
  fail(std::strerror(err));
  return err;
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  // A symbolic link put where the temporary goes is removed, never its target.
  if (created_ && !committed_) ::unlink(temp_.c_str());
}

void AtomicFile::fail(std::string_view why) {
  if (error_.empty()) error_ = fmt::format("cannot write '{}': {}", path_.string(), why);
}

void AtomicFile::check() const {
  if (!error_.empty()) throw FileError(error_);
}

bool AtomicFile::write_or_keep_failure(std::string_view bytes) noexcept {
  try {
    if (!error_.empty()) return false;
    if (fd_ < 0) {
      fail("the file is already closed");
      return false;
    }
    while (!bytes.empty()) {
      const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
      if (n < 0) {
        if (errno == EINTR) continue;
        fail(std::strerror(errno));
        return false;
      }
      bytes.remove_prefix(static_cast<std::size_t>(n));
    }
    return true;
  } catch (...) {
    // Only the message's allocation can throw; the failure stays a failure.
    return false;
  }
}

void AtomicFile::write(std::string_view bytes) {
  if (!write_or_keep_failure(bytes)) {
    check();
    throw FileError(fmt::format("cannot write '{}'", path_.string()));
  }
}

void AtomicFile::commit() {
  check();
  if (fd_ < 0) {
    fail("the file is already closed");
    check();
  }
  // Some file systems report a full disk only here (delayed allocation,
  // NFS); EINVAL is a file that cannot be synchronised (a pipe), not a loss.
  if (::fsync(fd_) != 0 && errno != EINVAL) fail(std::strerror(errno));
  // Closed even after an error; on Linux the descriptor is gone whatever close says.
  const int closed = ::close(fd_);
  fd_ = -1;
  if (closed != 0) fail(std::strerror(errno));
  check();
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) fail(std::strerror(errno));
  check();
  committed_ = true;
}

void write_file_atomically(const fs::path& path, std::string_view bytes) {
  AtomicFile file(path);
  file.write(bytes);
  file.commit();
}

}  // namespace formation::io
