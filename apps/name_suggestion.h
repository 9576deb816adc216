#pragma once
// "Did you mean ...?" for names a user types: scene keys (scene_config.cpp) and command-line
// options (apps/tide/main.cpp).

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace tide {

// Optimal-string-alignment distance: Levenshtein plus adjacent transpositions.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The name of `valid` nearest to `name` if it is within edit distance 2 (the first of equals),
// else "". Letter case is ignored in the distance, and a name that differs in case only is
// nearer than any with a typo.
std::string closest_name(std::string_view name, const std::vector<std::string>& valid);

}  // namespace tide
