#include "coordinator/spec/toml_limits.h"

#include <string>

namespace dpw {

Status CheckTomlLimits(std::string_view text) {
  if (text.size() > kMaxSpecBytes)
    return Status::InvalidArgument("spec: " + std::to_string(text.size()) +
                                   " bytes exceed the limit of " + std::to_string(kMaxSpecBytes));
  enum class In { kCode, kComment, kBasic, kLiteral, kMultiBasic, kMultiLiteral };
  In in = In::kCode;
  int brackets = 0;  // open [ and {
  int dots = 0;      // dots since the last '=', ',', bracket or line end
  size_t line = 1;
  const auto starts = [&](size_t i, const char* s) { return text.compare(i, 3, s) == 0; };
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') ++line;
    switch (in) {
      case In::kComment:
        if (c == '\n') in = In::kCode;
        continue;
      case In::kBasic:
        if (c == '\\')
          ++i;  // an escape: skip the escaped byte ("\n" cannot end a line here)
        else if (c == '"' || c == '\n')
          in = In::kCode;
        continue;
      case In::kLiteral:
        if (c == '\'' || c == '\n') in = In::kCode;
        continue;
      case In::kMultiBasic:
        if (c == '\\') {
          if (i + 1 < text.size() && text[i + 1] == '\n') ++line;
          ++i;
        } else if (starts(i, "\"\"\"")) {
          in = In::kCode;
          i += 2;
        }
        continue;
      case In::kMultiLiteral:
        if (starts(i, "'''")) {
          in = In::kCode;
          i += 2;
        }
        continue;
      case In::kCode:
        break;
    }
    switch (c) {
      case '#':
        in = In::kComment;
        break;
      case '"':
        if (starts(i, "\"\"\"")) {
          in = In::kMultiBasic;
          i += 2;
        } else {
          in = In::kBasic;
        }
        break;
      case '\'':
        if (starts(i, "'''")) {
          in = In::kMultiLiteral;
          i += 2;
        } else {
          in = In::kLiteral;
        }
        break;
      case '[':
      case '{':
        ++brackets, dots = 0;
        break;
      case ']':
      case '}':
        brackets = brackets > 0 ? brackets - 1 : 0, dots = 0;
        break;
      case '.':
        ++dots;
        break;
      case '=':
      case ',':
      case '\n':
        dots = 0;
        break;
      default:
        break;
    }
    if (brackets + dots > kMaxSpecNesting)
      return Status::InvalidArgument("spec: line " + std::to_string(line) + " nests deeper than " +
                                     std::to_string(kMaxSpecNesting) +
                                     " levels (arrays, inline tables and dotted keys)");
  }
  return Status::Ok();
}

}  // namespace dpw
