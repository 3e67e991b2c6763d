#include "coordinator/adaptive/racing.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "coordinator/adaptive/holm.h"
#include "coordinator/stats/paired_t.h"
#include "fmt/format.h"

namespace dpw::adaptive {
namespace {

// Returns ok when `cells` (sorted by index) form a complete matrix of finite values with
// at least 2 seeds, else the error naming the first problem.
Status CheckMatrix(const std::vector<RaceCell>& cells) {
  if (cells.empty()) return Status::InvalidArgument("race round: no cell");
  const size_t seeds = cells.front().values.size();
  if (seeds < 2) {
    return Status::InvalidArgument(
        fmt::format("race round: a paired test needs at least 2 seeds per cell (cell {} has {})",
                    cells.front().cell, seeds));
  }
  for (size_t i = 0; i < cells.size(); ++i) {
    const RaceCell& c = cells[i];
    if (i > 0 && c.cell == cells[i - 1].cell) {
      return Status::InvalidArgument(fmt::format("race round: cell {} given twice", c.cell));
    }
    if (c.values.size() != seeds) {
      return Status::InvalidArgument(fmt::format(
          "race round: the matrix must be complete, cell {} has {} values and cell {} has {}",
          c.cell, c.values.size(), cells.front().cell, seeds));
    }
    for (double v : c.values) {
      if (!std::isfinite(v)) {
        return Status::InvalidArgument(
            fmt::format("race round: cell {} has a value that is not finite ({})", c.cell, v));
      }
    }
  }
  return Status::Ok();
}

// Returns the mean of `values`, summed in seed order.
double Mean(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

// Returns the position in `results` of the best cell: the highest mean, equal means to
// the lowest cell index (results are by ascending cell index, so the first of them).
size_t BestPosition(const std::vector<RaceCellResult>& results) {
  size_t best = 0;
  for (size_t i = 1; i < results.size(); ++i) {
    if (results[i].mean > results[best].mean) best = i;
  }
  return best;
}

}  // namespace

StatusOr<RaceRoundResult> RaceRound(std::vector<RaceCell> cells, double alpha) {
  if (!(alpha > 0.0 && alpha < 1.0)) {
    return Status::InvalidArgument(fmt::format("race round: alpha must be in (0, 1) ({})", alpha));
  }
  std::sort(cells.begin(), cells.end(),
            [](const RaceCell& x, const RaceCell& y) { return x.cell < y.cell; });
  if (Status s = CheckMatrix(cells); !s.ok()) return s;
  RaceRoundResult round;
  round.seeds = static_cast<int64_t>(cells.front().values.size());
  round.alpha = alpha;
  round.cells.resize(cells.size());
  for (size_t i = 0; i < cells.size(); ++i) {
    round.cells[i].cell = cells[i].cell;
    round.cells[i].mean = Mean(cells[i].values);
    round.cells[i].df = static_cast<double>(round.seeds - 1);
  }
  const size_t best = BestPosition(round.cells);
  round.best_cell = cells[best].cell;
  // The paired tests of the best against every other cell, in cell order.
  std::vector<size_t> others;
  std::vector<double> p_raw;
  for (size_t i = 0; i < cells.size(); ++i) {
    if (i == best) continue;
    const stats::PairedResult test = stats::PairedTTest(cells[best].values, cells[i].values);
    RaceCellResult& r = round.cells[i];
    r.mean_diff = test.mean;
    r.t = test.t;
    r.p_raw = test.p;
    others.push_back(i);
    p_raw.push_back(test.p);
  }
  const std::vector<double> p_holm = HolmAdjust(p_raw);
  round.comparisons = static_cast<int64_t>(others.size());
  round.survivors = 1;
  for (size_t k = 0; k < others.size(); ++k) {
    RaceCellResult& r = round.cells[others[k]];
    r.p_holm = p_holm[k];
    // Worse than the best (not merely different: a difference of rounding's sign is kept).
    const bool worse = r.mean_diff > 0.0 && r.p_holm <= alpha;
    r.verdict = worse ? Verdict::kEliminated : Verdict::kSurvives;
    if (r.verdict == Verdict::kSurvives) ++round.survivors;
  }
  return round;
}

std::vector<int64_t> RacingRounds(const RacingSpec& spec) {
  std::vector<int64_t> rounds;
  int64_t seeds = spec.min_seeds;
  while (true) {
    rounds.push_back(seeds);
    if (seeds >= spec.max_seeds || spec.step < 1) break;
    seeds = spec.step >= spec.max_seeds - seeds ? spec.max_seeds : seeds + spec.step;
  }
  return rounds;
}

bool RaceIsOver(const RacingSpec& spec, const RaceRoundResult& round) {
  return round.survivors <= 1 || round.seeds >= spec.max_seeds;
}

}  // namespace dpw::adaptive
