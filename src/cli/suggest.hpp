// "Did you mean ...?" for mistyped keys, enum values and flags: the closest candidate by edit
// distance, if it is close enough to be a plausible typo.
#pragma once

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <string>
#include <vector>

namespace iapf::cli {

/// Levenshtein distance, ASCII case-insensitive (a wrong case counts as no edit).
inline std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      const std::size_t next = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = row[j];
      row[j] = next;
    }
  }
  return row[b.size()];
}

/// The candidate nearest to `word`, or "" when none is within a typo's reach (at most 1 edit for
/// words of up to 4 characters, else up to a third of the length, at most 3) and nearer than
/// every other candidate.
inline std::string closest_match(const std::string& word,
                                 const std::vector<std::string>& candidates) {
  const std::size_t limit = word.size() <= 4 ? 1 : std::min<std::size_t>(3, word.size() / 3);
  std::string best;
  std::size_t best_d = limit + 1;
  bool tie = false;
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
      tie = false;
    } else if (d == best_d && !best.empty()) {
      tie = true;
    }
  }
  return tie ? std::string() : best;  // "A5": A1..A4 are all as close, so none is a suggestion
}

/// "a, b or c".
inline std::string join_alternatives(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += i + 1 == items.size() ? " or " : ", ";
    out += items[i];
  }
  return out;
}

}  // namespace iapf::cli
