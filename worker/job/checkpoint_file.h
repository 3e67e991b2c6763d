// Checkpoint records as files: written atomically, read whole.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/status.h"

namespace dpw {

// Replaces `path` by `bytes` atomically: writes PATH.partial-PID, fsyncs it, renames it over
// `path`. A reader (or a process killed meanwhile) sees the old file or the new one,
// never a part. Returns ok or an I/O error naming the path.
Status WriteFileAtomically(const std::string& path, const std::vector<uint8_t>& bytes);

// Returns the bytes of the file at `path`, or an I/O error naming it.
StatusOr<std::vector<uint8_t>> ReadFileBytes(const std::string& path);

}  // namespace dpw
