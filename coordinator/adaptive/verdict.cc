#include "coordinator/adaptive/verdict.h"

namespace dpw::adaptive {

const char* VerdictName(Verdict verdict) {
  return verdict == Verdict::kSurvives ? "survives" : "eliminated";
}

}  // namespace dpw::adaptive
