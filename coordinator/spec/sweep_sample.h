// The points of a spec's [sample] table: `samples` draws of a scrambled Sobol sequence
// ("sobol") or of Rng(sample_seed) ("random"), each coordinate u ∈ [0, 1) mapped to its
// key's distribution; a pure function of the spec (bit-identical on every host).
#pragma once

#include <string>
#include <vector>

#include "common/param.h"
#include "coordinator/spec/sweep_spec.h"

namespace dpw {

// Returns the value of `p` at u ∈ [0, 1): uniform lo + u(hi − lo); loguniform
// exp(ln lo + u(ln hi − ln lo)) by DetLog/DetExp; int floor(lo + u(hi − lo + 1)); choice
// choices[floor(u·k)]; numbers clamped to [lo, hi]. Reals as double, ints as int64_t.
ParamValue SampleValue(const SampledParam& p, double u);

// Returns the distinct points of `spec`'s [sample] table in draw order, each one value per
// spec.sample key (in that order): draws 0 … samples − 1, a draw equal to an earlier one
// (possible with int and choice keys) dropped. Empty when the spec has no [sample].
std::vector<std::vector<ParamValue>> SamplePoints(const SweepSpec& spec);

// Returns the keys of a cell of `spec`: the grid keys, then the sampled keys, each in
// file order.
std::vector<std::string> CellKeys(const SweepSpec& spec);

}  // namespace dpw
