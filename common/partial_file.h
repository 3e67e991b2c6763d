// A file written under a temporary name beside its final path and renamed to it only
// when complete, so that a reader (or a process killed meanwhile) never finds a part of
// it under the final name.
#pragma once

#include <string>

#include "common/status.h"

namespace dpw {

// The temporary name of one file to be written, and its rename. Removes the temporary
// file on destruction unless Commit() succeeded. Not copyable; not thread-safe.
class PartialFile {
 public:
  // Prepares to write `path` as PATH.partial-PID, or, with `keep_extension` (for
  // libraries that choose a format by the extension), DIR/NAME.partial-PID.EXT.
  explicit PartialFile(std::string path, bool keep_extension = false);
  ~PartialFile();
  PartialFile(const PartialFile&) = delete;
  PartialFile& operator=(const PartialFile&) = delete;

  // Returns the final path, the temporary one (write there), and the temporary file's
  // name without its folder.
  const std::string& path() const { return path_; }
  const std::string& temp() const { return temp_; }
  std::string temp_name() const;
  // Renames the temporary file to the final path (replacing it). On failure removes the
  // temporary file and returns an IoError naming both paths and the reason.
  Status Commit();

 private:
  std::string path_, temp_;
  bool committed_ = false;
};

}  // namespace dpw
