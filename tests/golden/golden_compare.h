#pragma once

// The one comparison of a frame with its golden reference, for tests/golden and the
// `faceanim say` goldens in tests/e2e.

#include <gtest/gtest.h>

#include <filesystem>

namespace faceanim::golden {

/// The thresholds of OpenImageIO's own testsuite (testsuite/runtest.py): a pixel fails
/// when a channel differs by more than kFailThreshold; up to kFailPercent % of the
/// pixels may fail, none by more than kHardFail.
constexpr float kFailThreshold = 0.004f;
constexpr double kFailPercent = 0.02;
constexpr double kHardFail = 0.012;

/// Whether the image file `actual` matches the image file `reference` (same size and
/// channels, within the thresholds above). A failure says why: a file OIIO cannot read
/// or compare (with its geterror()), a missing reference, a size mismatch, or how many
/// pixels differ and by how much, with `diffPath` then holding |actual − reference| · 8
/// and a pointer to scripts/update-goldens.
testing::AssertionResult matchesReference(const std::filesystem::path& actual,
                                          const std::filesystem::path& reference,
                                          const std::filesystem::path& diffPath);

}  // namespace faceanim::golden
