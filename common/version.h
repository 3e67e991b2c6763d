// The dpwsweep version string.
#pragma once

namespace dpw {

// The version of this build, announced by workers and stored in the DB.
inline constexpr const char* kDpwVersion = "0.1.0";

}  // namespace dpw
