#include "anim/timing.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "text/turkish.h"

namespace faceanim::anim {

double TimingModel::letterSec(char32_t letter) const {
  const double base = letter == U'ğ'            ? softGSec
                      : text::isVowel(letter)     ? vowelSec
                      : holdsClosure(letter)      ? closureSec
                                                  : consonantSec;
  return base / rate;
}

bool TimingModel::holdsClosure(char32_t letter) const {
  return closureLetters.find(letter) != std::u32string::npos;
}

double TimingModel::closureHoldFor(double spanSec) const {
  return std::min(closureHoldSec, 0.5 * std::max(spanSec, 0.0));
}

void TimingModel::validate() const {
  if (!std::isfinite(rate) || rate < kMinRate || rate > kMaxRate) {
    throw core::InputError(fmt::format("--rate {} is out of range: 0.1 to 10", rate));
  }
  for (double v : {vowelSec, consonantSec, softGSec, wordGapSec, shortPauseSec, longPauseSec,
                   leadInSec, tailSec, pauseReleaseSec, expressionRampSec, closureSec,
                   closureHoldSec}) {
    if (!std::isfinite(v) || v < 0.0 || v > 60.0) {
      throw core::InputError(fmt::format("timing value {} is out of range: 0 to 60 s", v));
    }
  }
  if (vowelSec <= 0.0 || consonantSec <= 0.0 || softGSec <= 0.0 || closureSec <= 0.0) {
    throw core::InputError("letter durations must be positive");
  }
}

}  // namespace faceanim::anim
