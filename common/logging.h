// Logging set-up (spdlog) shared by both executables.
#pragma once

#include <string>

namespace dpw {

// Sends log lines to stderr as "[time] [program] [level] message": info and above by
// default, warnings and above when `quiet`, debug when `verbose`.
void SetUpLogging(const std::string& program, bool quiet, bool verbose);

}  // namespace dpw
