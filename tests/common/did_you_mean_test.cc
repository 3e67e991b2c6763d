// The edit distance and closest-command suggestion behind "did you mean …?".
#include "common/did_you_mean.h"

#include <gtest/gtest.h>

namespace dpw {
namespace {

const std::vector<std::string> kCommands = {"sweep", "resume",  "status",  "results", "export",
                                            "plot",  "compare", "list",    "show",    "delete",
                                            "note",  "tag",     "security"};

TEST(EditDistance, CountsInsertionsDeletionsSubstitutionsAndSwaps) {
  EXPECT_EQ(EditDistance("", ""), 0u);
  EXPECT_EQ(EditDistance("abc", ""), 3u);
  EXPECT_EQ(EditDistance("", "ab"), 2u);
  EXPECT_EQ(EditDistance("result", "results"), 1u);
  EXPECT_EQ(EditDistance("staus", "status"), 1u);
  EXPECT_EQ(EditDistance("stauts", "status"), 1u);  // one swap
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(EditDistance("plot", "plot"), 0u);
}

TEST(ClosestMatch, SuggestsLikelyTyposOnly) {
  EXPECT_EQ(ClosestMatch("result", kCommands), "results");
  EXPECT_EQ(ClosestMatch("lst", kCommands), "list");
  EXPECT_EQ(ClosestMatch("stats", kCommands), "status");
  EXPECT_EQ(ClosestMatch("delet", kCommands), "delete");
  EXPECT_EQ(ClosestMatch("secur", kCommands), "security");  // a prefix of one command
  EXPECT_EQ(ClosestMatch("frobnicate", kCommands), "");
  EXPECT_EQ(ClosestMatch("", kCommands), "");
  EXPECT_EQ(ClosestMatch("xy", kCommands), "");
}

TEST(UnknownCommandMessage, NamesTheWordTheSuggestionAndEveryCommand) {
  const std::string m = UnknownCommandMessage("dpw-coordinator", "result",
                                              {{"results", "per cell"}, {"list", "every sweep"}});
  EXPECT_EQ(m.rfind("error: unknown command 'result' — did you mean 'results'?\n", 0), 0u) << m;
  EXPECT_NE(m.find("  results  per cell\n"), std::string::npos) << m;
  EXPECT_NE(m.find("  list     every sweep\n"), std::string::npos) << m;
  EXPECT_NE(m.find("dpw-coordinator COMMAND --help"), std::string::npos);
  const std::string none = UnknownCommandMessage("dpw-worker", "zzzzzz\n", {{"run-one", "x"}});
  EXPECT_EQ(none.rfind("error: unknown command 'zzzzzz\\n'\n", 0), 0u) << none;
}

}  // namespace
}  // namespace dpw
