#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace formation::io {

/// A file that appears at its path whole or not at all. It is written under
/// a temporary name in the same directory (a rename cannot cross file
/// systems there), and commit() flushes it to the disk and closes it,
/// checking both, before renaming it onto the path. A full disk or any
/// other write error is reported by write() or commit(), never left as a
/// short file under the path. Not committed (an error, an exception), the
/// temporary is removed when this is destroyed; a killed process leaves it
/// under its temporary name only.
class AtomicFile {
 public:
  /// A new temporary ".tmp-XXXXXX-NAME" beside path, NAME path's own: hidden,
  /// and ending as NAME does for tools that go by the extension (ffmpeg).
  explicit AtomicFile(std::filesystem::path path);
  /// The temporary chosen by the caller, in path's directory: a file
  /// streamed over a long run (trajectory.csv.partial) that a killed run
  /// should leave under a name one can find. An existing one is truncated.
  AtomicFile(std::filesystem::path path, std::filesystem::path temp);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  bool ok() const { return error_.empty(); }
  /// "cannot write 'PATH': why"; empty while all is well. The first error is kept.
  const std::string& error() const { return error_; }
  /// Where the file goes on commit().
  const std::filesystem::path& path() const { return path_; }
  /// Where it is written until then: for writers that open files by name.
  const std::filesystem::path& temp_path() const { return temp_; }

  /// Appends bytes in one write(2) (repeated only for what a short write
  /// left), so a reader, or a killed run, sees them whole or not at all as
  /// far as the system allows. False, with error(), on failure; after one,
  /// nothing more is written.
  bool write(std::string_view bytes);
  /// Flushes to the disk (fsync), closes and renames onto path(). Returns
  /// error(): empty on success. Once called, nothing more can be written.
  const std::string& commit();

 private:
  void fail(std::string_view why);
  /// Opens temp_ with these flags besides the usual; returns errno, 0 on success.
  int open(int flags);

  std::filesystem::path path_;
  std::filesystem::path temp_;
  int fd_ = -1;
  bool created_ = false;  ///< temp_ is ours to remove
  bool committed_ = false;
  std::string error_;
};

/// Writes bytes to path through an AtomicFile. Returns an error naming the
/// path, empty on success.
std::string write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace formation::io
