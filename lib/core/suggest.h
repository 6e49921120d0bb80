#pragma once

#include <span>
#include <string>
#include <string_view>

namespace faceanim::core {

/// Levenshtein distance, ASCII letters compared without case ("smile" = "SMILE").
int editDistance(std::string_view a, std::string_view b);

/// The candidate closest to a misspelt `word`, or "" when none is close: within
/// max(2, |word| / 3) edits, or `word` being the candidate without a "_suffix"
/// ("fov" for "fov_deg"). Ties go to the earlier candidate.
std::string nearestName(std::string_view word, std::span<const std::string> candidates);

/// " (did you mean "NAME"?)" for nearestName, or "" — ready to append to a message.
std::string didYouMean(std::string_view word, std::span<const std::string> candidates);

}  // namespace faceanim::core
