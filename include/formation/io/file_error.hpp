#pragma once

#include <stdexcept>

namespace formation::io {

/// A file or directory could not be read, written or made, or what was read
/// is not what it should be. The message names it ("cannot write 'PATH':
/// why", "PATH:LINE: expected ..."). Every layer that reads or writes files
/// (io, render, run) reports its failures so, and only so.
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace formation::io
