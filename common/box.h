// Points and boxes in R^D: the vocabulary of observations and actions.
#pragma once

#include <array>

namespace dpw {

// A point of a D-dimensional real space.
template <int D>
using Vec = std::array<double, D>;

// An axis-aligned box lo <= x <= hi (actions are drawn from lo <= x < hi). Value type.
template <int D>
struct Box {
  Vec<D> lo{};
  Vec<D> hi{};
};

}  // namespace dpw
