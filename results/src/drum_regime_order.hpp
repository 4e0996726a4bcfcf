#pragma once
// The drum's regimes in the order the drum passes them with speed, so that each keeps its
// colour in every figure (and a tie between seeds goes to the slower one).

#include <cstddef>
#include <iterator>
#include <string>
#include <vector>

namespace sweep::results {

inline constexpr const char* kRegimes[] = {"slipping", "rolling", "cataracting", "centrifuging"};
inline constexpr const char* kRegimeColours[] = {"#7f7f7f", "#1f77b4", "#ff7f0e", "#d62728"};

inline std::vector<std::string> regime_order() {
  return {std::begin(kRegimes), std::end(kRegimes)};
}

/// The colour of the k-th regime of a figure's order (those after the known four share one).
inline std::string regime_colour(std::size_t k) {
  return k < std::size(kRegimeColours) ? kRegimeColours[k] : "#9467bd";
}

}  // namespace sweep::results
