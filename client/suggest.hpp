// "Did you mean": the nearest of some names to a mistyped word.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace grainstorm::client {

// The name among `names` fewest edits (insertions, deletions, substitutions, swaps of neighbours)
// away from `word`; nullopt when even that one needs more than a third of the word changed.
std::optional<std::string> nearest_name(std::string_view word,
                                        const std::vector<std::string>& names);

}  // namespace grainstorm::client
