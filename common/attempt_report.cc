#include "common/attempt_report.h"

namespace dpw {

const char* AttemptKindName(AttemptKind k) {
  switch (k) {
    case AttemptKind::kAccepted: return "accepted";
    case AttemptKind::kDone: return "done";
    case AttemptKind::kFailed: return "failed";
    case AttemptKind::kInterrupted: return "interrupted";
  }
  return "unknown";
}

}  // namespace dpw
