#include "rows.hpp"

#include <algorithm>
#include <cmath>

namespace iapf::cli {

bool parse_pairs_mode(const std::string& text, PairsMode& mode) noexcept {
  if (text == "all")
    mode = PairsMode::all;
  else if (text == "linked")
    mode = PairsMode::linked;
  else if (text == "none")
    mode = PairsMode::none;
  else if (text == "auto")
    mode = PairsMode::automatic;
  else
    return false;
  return true;
}

PairsMode resolve(PairsMode mode, std::size_t n) noexcept {
  if (mode != PairsMode::automatic) return mode;
  return n <= kAutoAllPairs ? PairsMode::all : PairsMode::linked;
}

std::size_t record_every(const Scenario<double>& sc, bool* exact) noexcept {
  if (exact) *exact = true;
  if (!(sc.record_interval > 0)) return 1;
  const double ratio = sc.record_interval / sc.dt;
  if (ratio >= 1e15) return static_cast<std::size_t>(1e15);  // effectively: first and last only
  const double r = std::max(1.0, std::round(ratio));
  if (exact) *exact = !(std::abs(r * sc.dt - sc.record_interval) > 1e-9 * sc.record_interval);
  return static_cast<std::size_t>(r);
}

}  // namespace iapf::cli
