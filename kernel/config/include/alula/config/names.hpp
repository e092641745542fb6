// "Did you mean ...?": nearest names by edit distance, for every unknown-name error.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace alula::config {

// Optimal-string-alignment distance (insertions, deletions, substitutions and adjacent
// transpositions cost 1; a change of letter case alone costs 1 too).
std::size_t edit_distance(std::string_view a, std::string_view b);

// Up to max_count candidates close enough to word to be a plausible typo (distance at
// most about a third of the word's length, or a prefix of each other), nearest first,
// ties in candidate order. Empty if none is close.
std::vector<std::string> closest_names(std::string_view word,
                                       const std::vector<std::string>& candidates,
                                       std::size_t max_count = 3);

// "did you mean 'a', 'b'?" ("" for an empty list).
std::string did_you_mean(const std::vector<std::string>& names);

// The hint an unknown-name message ends with: did_you_mean(closest) when some name is
// close, otherwise "expected one of 'a', 'b', ..." (at most 8 listed, then "and N more"),
// or "no <noun> is defined" when there are no candidates.
std::string suggest(std::string_view word, const std::vector<std::string>& candidates,
                    std::string_view noun = "name");

}  // namespace alula::config
