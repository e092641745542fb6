#include "alula/config/names.hpp"

#include <algorithm>
#include <numeric>

#include "alula/config/format.hpp"

namespace alula::config {
namespace {

// Bounds the work on hostile input: only this many leading bytes are compared.
constexpr std::size_t kMaxCompared = 128;

}  // namespace

std::size_t edit_distance(std::string_view a, std::string_view b) {
  a = a.substr(0, std::min(a.size(), kMaxCompared));
  b = b.substr(0, std::min(b.size(), kMaxCompared));
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  // Three rows of the optimal-string-alignment table.
  std::vector<std::size_t> before(m + 1), previous(m + 1), current(m + 1);
  std::iota(previous.begin(), previous.end(), std::size_t{0});
  for (std::size_t i = 1; i <= n; ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      current[j] =
          std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        current[j] = std::min(current[j], before[j - 2] + 1);
      }
    }
    std::swap(before, previous);
    std::swap(previous, current);
  }
  return previous[m];
}

std::vector<std::string> closest_names(std::string_view word,
                                       const std::vector<std::string>& candidates,
                                       std::size_t max_count) {
  struct Scored {
    std::size_t distance;
    std::size_t order;
  };
  const std::size_t limit = std::max<std::size_t>(1, (word.size() + 1) / 3);
  std::vector<Scored> scored;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const std::string& candidate = candidates[k];
    if (candidate.empty() || candidate == word) continue;
    std::size_t d = edit_distance(word, candidate);
    const bool prefix = word.size() >= 3 && candidate.size() >= 3 &&
                        (candidate.starts_with(word) || word.starts_with(candidate));
    if (d <= limit || prefix) scored.push_back({prefix ? std::min(d, limit) : d, k});
  }
  std::stable_sort(scored.begin(), scored.end(), [](const Scored& x, const Scored& y) {
    return x.distance < y.distance;
  });
  std::vector<std::string> out;
  for (const Scored& s : scored) {
    if (out.size() >= max_count) break;
    if (std::find(out.begin(), out.end(), candidates[s.order]) == out.end()) {
      out.push_back(candidates[s.order]);
    }
  }
  return out;
}

std::string did_you_mean(const std::vector<std::string>& names) {
  if (names.empty()) return {};
  std::string out = "did you mean ";
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (k > 0) out += ", ";
    out += quote(names[k]);
  }
  return out + "?";
}

std::string suggest(std::string_view word, const std::vector<std::string>& candidates,
                    std::string_view noun) {
  if (candidates.empty()) return "no " + std::string(noun) + " is defined";
  const std::vector<std::string> close = closest_names(word, candidates);
  if (!close.empty()) return did_you_mean(close);
  constexpr std::size_t kListed = 8;
  std::string out = "expected one of ";
  for (std::size_t k = 0; k < candidates.size() && k < kListed; ++k) {
    if (k > 0) out += ", ";
    out += quote(candidates[k]);
  }
  if (candidates.size() > kListed) {
    out += " and " + std::to_string(candidates.size() - kListed) + " more";
  }
  return out;
}

}  // namespace alula::config
