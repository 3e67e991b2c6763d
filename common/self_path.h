// Where this program's executable lives (to find its companions: dpw-worker, modules).
#pragma once

#include <string>

namespace dpw {

// Returns the directory of the running executable (from /proc/self/exe, no trailing
// slash), or "" when it cannot be read.
std::string ExecutableDir();

}  // namespace dpw
