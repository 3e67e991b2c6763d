#include "coordinator/adaptive/halving.h"

#include <algorithm>
#include <cmath>

#include "coordinator/adaptive/adaptive_spec.h"
#include "fmt/format.h"

namespace dpw::adaptive {

StatusOr<std::vector<int64_t>> HalvingRungs(int64_t r, int64_t eta, int64_t episodes) {
  if (Status s = ValidateRungs(r, eta, episodes); !s.ok()) return s;
  std::vector<int64_t> rungs;
  int64_t rung = r;
  while (rung < episodes) {
    rungs.push_back(rung);
    if (rung > episodes / eta) break;  // rung · eta > episodes, without overflow
    rung *= eta;
  }
  rungs.push_back(episodes);
  return rungs;
}

StatusOr<double> RungMetric(const std::vector<std::vector<double>>& returns_by_seed, int64_t rung,
                            int64_t window) {
  if (returns_by_seed.empty()) return Status::InvalidArgument("rung metric: no seed");
  if (window < 1 || window > rung) {
    return Status::InvalidArgument(fmt::format(
        "rung metric: window must be in [1, rung] (window = {}, rung = {})", window, rung));
  }
  double sum_of_means = 0.0;
  for (size_t s = 0; s < returns_by_seed.size(); ++s) {
    const std::vector<double>& curve = returns_by_seed[s];
    if (static_cast<int64_t>(curve.size()) < rung) {
      return Status::InvalidArgument(fmt::format(
          "rung metric: seed {} has {} episodes, the rung needs {}", s, curve.size(), rung));
    }
    double sum = 0.0;
    for (int64_t e = rung - window; e < rung; ++e) {
      if (!std::isfinite(curve[e])) {
        return Status::InvalidArgument(
            fmt::format("rung metric: seed {} episode {} is not finite ({})", s, e, curve[e]));
      }
      sum += curve[e];
    }
    sum_of_means += sum / static_cast<double>(window);
  }
  return sum_of_means / static_cast<double>(returns_by_seed.size());
}

StatusOr<HalvingRungResult> HalvingRung(std::vector<HalvingCell> cells, int64_t eta) {
  if (eta <= 1) {
    return Status::InvalidArgument(fmt::format("halving rung: eta must be > 1 ({})", eta));
  }
  if (cells.empty()) return Status::InvalidArgument("halving rung: no cell");
  std::sort(cells.begin(), cells.end(),
            [](const HalvingCell& x, const HalvingCell& y) { return x.cell < y.cell; });
  for (size_t i = 0; i < cells.size(); ++i) {
    if (i > 0 && cells[i].cell == cells[i - 1].cell) {
      return Status::InvalidArgument(
          fmt::format("halving rung: cell {} given twice", cells[i].cell));
    }
    if (!std::isfinite(cells[i].metric)) {
      return Status::InvalidArgument(
          fmt::format("halving rung: cell {} has a metric that is not finite ({})", cells[i].cell,
                      cells[i].metric));
    }
  }
  // The ranking: highest metric first, equal metrics by cell index (stable over the
  // cell-sorted input).
  std::vector<size_t> order(cells.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t x, size_t y) { return cells[x].metric > cells[y].metric; });
  HalvingRungResult rung;
  rung.eta = eta;
  const int64_t n = static_cast<int64_t>(cells.size());
  rung.keep = n / eta + (n % eta != 0 ? 1 : 0);  // ⌈n/η⌉ >= 1 for n >= 1, no overflow
  rung.cells.resize(cells.size());
  for (size_t k = 0; k < order.size(); ++k) {
    HalvingCellResult& r = rung.cells[order[k]];
    r.cell = cells[order[k]].cell;
    r.metric = cells[order[k]].metric;
    r.rank = static_cast<int64_t>(k) + 1;
    r.verdict = r.rank <= rung.keep ? Verdict::kSurvives : Verdict::kEliminated;
  }
  return rung;
}

}  // namespace dpw::adaptive
