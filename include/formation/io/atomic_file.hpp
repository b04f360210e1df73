#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "formation/io/file_error.hpp"

namespace formation::io {

/// A file that appears at its path whole or not at all. It is written under
/// a temporary name in the same directory (a rename cannot cross file
/// systems there), and commit() flushes it to the disk and closes it,
/// checking both, before renaming it onto the path. A full disk or any
/// other write error is thrown by write() or commit() as a FileError
/// ("cannot write 'PATH': why"), never left as a short file under the path. Not committed (an error, an exception), the
/// temporary is removed when this is destroyed; a killed process leaves it
/// under its temporary name only.
class AtomicFile {
 public:
  /// A new temporary ".tmp-XXXXXX-NAME" beside path, NAME path's own: hidden,
  /// and ending as NAME does for tools that go by the extension (ffmpeg).
  /// Throws FileError when it cannot be made.
  explicit AtomicFile(std::filesystem::path path);
  /// The temporary chosen by the caller, in path's directory: a file
  /// streamed over a long run (trajectory.csv.partial) that a killed run
  /// should leave under a name one can find. An existing one is truncated.
  AtomicFile(std::filesystem::path path, std::filesystem::path temp);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  /// Where the file goes on commit().
  const std::filesystem::path& path() const { return path_; }
  /// Where it is written until then: for writers that open files by name.
  const std::filesystem::path& temp_path() const { return temp_; }

  /// Appends bytes in one write(2) (repeated only for what a short write
  /// left), so a reader, or a killed run, sees them whole or not at all as
  /// far as the system allows. Throws FileError on failure; after one,
  /// nothing more is written.
  void write(std::string_view bytes);
  /// write() for the write callbacks of C libraries (cairo, giflib), which
  /// must not throw: false on failure, which is kept and thrown by check(),
  /// write() and commit().
  bool write_or_keep_failure(std::string_view bytes) noexcept;
  /// Throws the first failure kept, if any.
  void check() const;
  /// Flushes to the disk (fsync), closes and renames onto path(); throws
  /// FileError on failure. Once called, nothing more can be written.
  void commit();

 private:
  void fail(std::string_view why);
  /// Opens temp_ with these flags besides the usual; returns errno, 0 on success.
  int open(int flags);

  std::filesystem::path path_;
  std::filesystem::path temp_;
  int fd_ = -1;
  bool created_ = false;  ///< temp_ is ours to remove
  bool committed_ = false;
  std::string error_;  ///< "cannot write 'PATH': why", the first failure
};

/// Writes bytes to path through an AtomicFile; throws FileError naming the
/// path on failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace formation::io
