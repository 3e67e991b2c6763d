#include "coordinator/adaptive/decision_record.h"

#include "fmt/format.h"

namespace dpw::adaptive {
namespace {

// Returns the reason for a race decision on `c` in `round`.
std::string RaceReason(const RaceRoundResult& round, const RaceCellResult& c) {
  if (c.cell == round.best_cell) {
    return fmt::format("survives: best of {} cells (mean {:.6g} over {} seeds)", round.cells.size(),
                       c.mean, round.seeds);
  }
  const std::string test = fmt::format(
      "mean {:.6g} below best cell {} by {:.6g} over {} seeds, paired t = {:.6g}, "
      "df = {:.0f}, p = {:.4g}, Holm p = {:.4g} over {} comparisons",
      c.mean, round.best_cell, c.mean_diff, round.seeds, c.t, c.df, c.p_raw, c.p_holm,
      round.comparisons);
  if (c.verdict == Verdict::kEliminated) {
    return fmt::format("eliminated: {} <= alpha = {:.4g}", test, round.alpha);
  }
  return fmt::format("survives: not significantly worse, {} vs alpha = {:.4g}", test, round.alpha);
}

// Returns the reason for a halving decision on `c` at `rung`.
std::string HalvingReason(const HalvingRungResult& rung, const HalvingCellResult& c) {
  return fmt::format("{}: rank {} of {} with metric {:.6g}, the top {} (1/{}) go on",
                     c.verdict == Verdict::kSurvives ? "survives" : "eliminated", c.rank,
                     rung.cells.size(), c.metric, rung.keep, rung.eta);
}

}  // namespace

const char* MethodName(Method method) { return method == Method::kRacing ? "racing" : "halving"; }

std::vector<DecisionRecord> RaceDecisions(const RaceRoundResult& round, int64_t stage) {
  std::vector<DecisionRecord> records;
  records.reserve(round.cells.size());
  for (const RaceCellResult& c : round.cells) {
    DecisionRecord d;
    d.method = Method::kRacing;
    d.stage = stage;
    d.budget = round.seeds;
    d.cell = c.cell;
    d.statistic = c.t;
    d.p = c.p_holm;
    d.verdict = c.verdict;
    d.reason = RaceReason(round, c);
    records.push_back(std::move(d));
  }
  return records;
}

std::vector<DecisionRecord> HalvingDecisions(const HalvingRungResult& rung, int64_t stage,
                                             int64_t episodes) {
  std::vector<DecisionRecord> records;
  records.reserve(rung.cells.size());
  for (const HalvingCellResult& c : rung.cells) {
    DecisionRecord d;
    d.method = Method::kHalving;
    d.stage = stage;
    d.budget = episodes;
    d.cell = c.cell;
    d.statistic = c.metric;
    d.rank = c.rank;
    d.verdict = c.verdict;
    d.reason = HalvingReason(rung, c);
    records.push_back(std::move(d));
  }
  return records;
}

}  // namespace dpw::adaptive
