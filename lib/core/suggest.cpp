#include "core/suggest.h"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

namespace faceanim::core {
namespace {

char asciiUpper(char c) { return (c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c; }

}  // namespace

int editDistance(std::string_view a, std::string_view b) {
  std::vector<int> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int cost = asciiUpper(a[i - 1]) == asciiUpper(b[j - 1]) ? 0 : 1;
      const int next = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
      diagonal = row[j];
      row[j] = next;
    }
  }
  return row[b.size()];
}

std::string nearestName(std::string_view word, std::span<const std::string> candidates) {
  const int limit = std::max(2, static_cast<int>(word.size()) / 3);
  std::string best;
  int bestDistance = limit + 1;
  for (const std::string& c : candidates) {
    int d = editDistance(word, c);
    // A key typed without its unit suffix: "fov" for "fov_deg".
    if (word.size() >= 3 && c.size() > word.size() && c.compare(0, word.size(), word) == 0 &&
        c[word.size()] == '_') {
      d = std::min(d, 1);
    }
    if (d < bestDistance) {
      bestDistance = d;
      best = c;
    }
  }
  return best;
}

std::string didYouMean(std::string_view word, std::span<const std::string> candidates) {
  const std::string n = nearestName(word, candidates);
  return n.empty() ? std::string() : fmt::format(" (did you mean \"{}\"?)", n);
}

}  // namespace faceanim::core
