#include "coordinator/spec/toml_limits.h"

#include <string>

namespace dpw {
namespace {

// Where the scanner is: in code, a comment or one of TOML's four kinds of string.
enum class In { kCode, kComment, kBasic, kLiteral, kMultiBasic, kMultiLiteral };

// What nests in code: open [ and {, and the dots since the last '=', ',', bracket or line end.
struct Nesting {
  int brackets = 0;
  int dots = 0;
};

// Whether `text` holds the three characters `s` at `i`.
bool StartsAt(std::string_view text, size_t i, const char* s) { return text.compare(i, 3, s) == 0; }

// The state after byte *i of a comment or string (`in`), moving *i past an escaped byte
// or closing triple quotes and counting in *line a line end that an escape continues.
In StepOutsideCode(std::string_view text, In in, size_t* i, size_t* line) {
  const char c = text[*i];
  switch (in) {
    case In::kComment:
      if (c == '\n') in = In::kCode;
      break;
    case In::kBasic:
      if (c == '\\')
        ++*i;  // an escape: skip the escaped byte ("\n" cannot end a line here)
      else if (c == '"' || c == '\n')
        in = In::kCode;
      break;
    case In::kLiteral:
      if (c == '\'' || c == '\n') in = In::kCode;
      break;
    case In::kMultiBasic:
      if (c == '\\') {
        if (*i + 1 < text.size() && text[*i + 1] == '\n') ++*line;
        ++*i;
      } else if (StartsAt(text, *i, "\"\"\"")) {
        in = In::kCode;
        *i += 2;
      }
      break;
    case In::kMultiLiteral:
      if (StartsAt(text, *i, "'''")) {
        in = In::kCode;
        *i += 2;
      }
      break;
    case In::kCode:
      break;
  }
  return in;
}

// The state after code byte *i: a comment or string may open (*i moves past opening
// triple quotes); brackets, dots and separators update `n`.
In StepCode(std::string_view text, size_t* i, Nesting* n) {
  In in = In::kCode;
  switch (text[*i]) {
    case '#':
      in = In::kComment;
      break;
    case '"':
      if (StartsAt(text, *i, "\"\"\"")) {
        in = In::kMultiBasic;
        *i += 2;
      } else {
        in = In::kBasic;
      }
      break;
    case '\'':
      if (StartsAt(text, *i, "'''")) {
        in = In::kMultiLiteral;
        *i += 2;
      } else {
        in = In::kLiteral;
      }
      break;
    case '[':
    case '{':
      ++n->brackets, n->dots = 0;
      break;
    case ']':
    case '}':
      n->brackets = n->brackets > 0 ? n->brackets - 1 : 0, n->dots = 0;
      break;
    case '.':
      ++n->dots;
      break;
    case '=':
    case ',':
    case '\n':
      n->dots = 0;
      break;
    default:
      break;
  }
  return in;
}

}  // namespace

Status CheckTomlLimits(std::string_view text) {
  if (text.size() > kMaxSpecBytes)
    return Status::InvalidArgument("spec: " + std::to_string(text.size()) +
                                   " bytes exceed the limit of " + std::to_string(kMaxSpecBytes));
  In in = In::kCode;
  Nesting nesting;
  size_t line = 1;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') ++line;
    if (in != In::kCode) {
      in = StepOutsideCode(text, in, &i, &line);
      continue;
    }
    in = StepCode(text, &i, &nesting);
    if (nesting.brackets + nesting.dots > kMaxSpecNesting)
      return Status::InvalidArgument("spec: line " + std::to_string(line) + " nests deeper than " +
                                     std::to_string(kMaxSpecNesting) +
                                     " levels (arrays, inline tables and dotted keys)");
  }
  return Status::Ok();
}

}  // namespace dpw
