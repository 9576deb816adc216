#include "apps/name_suggestion.h"

#include <algorithm>
#include <cctype>

namespace tide {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

std::string closest_name(std::string_view name, const std::vector<std::string>& valid) {
  // Letter case is not a typo: FLIP is nearer to flip than any misspelling is.
  auto lower = [](std::string_view text) {
    std::string out(text);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
  };
  const std::string typed = lower(name);
  // In half edits: a name that differs in case only is half an edit away, nearer than any typo.
  std::size_t best = 2 * 3;
  std::string suggestion;
  for (const std::string& v : valid) {
    std::size_t d = 2 * edit_distance(typed, lower(v));
    if (d == 0 && v != name) d = 1;
    if (d < best) {
      best = d;
      suggestion = v;
    }
  }
  return suggestion;
}

}  // namespace tide
