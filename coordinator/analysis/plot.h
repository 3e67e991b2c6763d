// `plot`: the mean curve of every cell of one or more sweeps with its 95% confidence band,
// one line per value of a key (`--by`, default λ; `sweep` across sweeps), one panel per
// combination of the other varied keys, drawn by gnuplot from a generated script. By a
// sampled key ([sample]) it draws each cell's final return ± 95% CI against the key
// instead, one panel per combination of the grid keys. The data (FIG.dat) and the script (FIG.gp)
// stay beside the figure so that a user can restyle it and rerun `gnuplot FIG.gp`.
#pragma once

#include <string>
#include <vector>

#include "common/status.h"
#include "coordinator/analysis/grid_keys.h"
#include "coordinator/store/results_reader.h"

namespace dpw {

// What to plot and where. Value type.
struct PlotOptions {
  std::string out;                  // FIG.png or FIG.svg; FIG.dat and FIG.gp go beside it
  Metric metric = Metric::kTrain;   // train_return at every episode, or test_return
  std::string sweep;                // the sweep's name (title), when `sweeps` is empty
  std::vector<std::string> sweeps;  // several sweeps in one figure (`sweep` a key)
  std::string by;                   // the lines' key; "" = λ (then it need not vary)
  SweepKeys keys;                   // key orders and the sampled keys, from the specs
  int64_t window = 20;              // by a sampled key: the final return's episodes
  std::string description;          // the spec's description (subtitle); may be empty
  std::string db;                   // the DB path, named in the script's header
  std::string gnuplot = "gnuplot";  // the program: a name looked up on PATH, or a path
};

// The arrangement of a figure's panels. Value type.
struct PlotLayout {
  // One panel: its title and its curves (indices into the curves), in `values` order.
  struct Panel {
    std::string title;  // "init = 1, variant = plain"; empty when the grid has only `by`
    std::vector<size_t> curves;
  };
  std::string by = "lambda";      // the lines' key
  std::vector<std::string> dims;  // the cell keys other than `by`, outermost first
  std::vector<Panel> panels;      // row by row
  int rows = 1, cols = 1;
  std::vector<ParamValue> values;  // every value of `by` (KeyLevels order): a line's colour
                                   // is its value's index
};

// Returns curve `c`'s value of `key`: from its cell, else its parameters, else (λ) its
// lambda; nullopt-like empty string when it has none.
ParamValue CurveValue(const CellCurve& c, const std::string& key);

// Returns the layout of `curves` (cells in first-membership order, as CellCurves gives
// them), a line per value of `by`: the cell keys other than `by` ordered outermost first by how
// rarely their value changes from one cell to the next, panels in row-major order of those keys'
// values (in order of first appearance); a full grid of two or more keys has the innermost key's
// values as columns, else at most 4 panels are side by side and more fill a near-square grid.
PlotLayout LayoutPlot(const std::vector<CellCurve>& curves, const std::string& by = "lambda");

// The texts of a figure's files. Value type.
struct PlotFiles {
  std::string data;    // gnuplot data: one block (index) per panel × λ
  std::string script;  // reads `data_name`, writes `figure_name` (unless overridden)
};

// Returns the data and the gnuplot script of `curves` laid out as `layout`, the script
// reading `data_name` and writing `figure_name` (a .png or .svg name) by default; the
// gnuplot variables `datafile` and `outfile`, when set (gnuplot -e), override them.
PlotFiles RenderPlot(const std::vector<CellCurve>& curves, const PlotLayout& layout,
                     const PlotOptions& options, const std::string& data_name,
                     const std::string& figure_name);

// One panel of a final-return plot: its title and its cells' points. Value type.
struct FinalPanel {
  std::string title;
  struct Point {
    double x = 0.0, mean = 0.0, ci95 = 0.0;
    int64_t n = 0;
  };
  std::vector<Point> points;  // ascending x
};

// Returns the data and the gnuplot script of a final-return plot against `key`.
PlotFiles RenderFinalPlot(const std::vector<FinalPanel>& panels, const std::string& key,
                          const PlotOptions& options, const std::string& data_name,
                          const std::string& figure_name);

// Draws options.sweeps (or options.sweep) of `store` into options.out (and its .dat and .gp beside
// it): everything is written under temporary names and renamed into place only once gnuplot has
// succeeded, so an error leaves no new file behind. Errors: InvalidArgument for an
// --out that is not .png or .svg or whose folder is missing; NotFound for a sweep with no
// done jobs or (kTest) no test returns; IoError when gnuplot is not found (or a file
// cannot be written); Internal when gnuplot fails (its last message in the error);
// InvalidArgument, listing the keys that vary, for a `by` that does not vary.
Status WritePlot(ResultsReader& store, const PlotOptions& options);

}  // namespace dpw
