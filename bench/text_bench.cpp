// Google Benchmark of the text front end (lib/text): parseScript on inputs of 1, 4, 16
// and 64 KiB, so that the time per KiB shows whether parsing stays linear in the input.
// The inputs are the shapes that once grew quadratically (docs/text.md, "Cost"): one
// long line of foreign letters (a warning each), a digit run read digit by digit, tags
// on one line, a letter with combining marks, and ordinary Turkish prose for scale.

#include <benchmark/benchmark.h>

#include <string>

#include "core/diagnostics.h"
#include "text/script.h"
#include "text/test_catalogue.h"

namespace {

using namespace faceanim;

/// `unit` repeated to `bytes` bytes (whole units), after `prefix`.
std::string repeat(std::string_view prefix, std::string_view unit, std::size_t bytes) {
  std::string s(prefix);
  while (s.size() + unit.size() <= bytes) s += unit;
  return s;
}

void parse(benchmark::State& state, const std::string& text) {
  const text::ExpressionCatalogue catalogue = text::testing::testCatalogue();
  for (auto _ : state) {
    core::Diagnostics diags;
    text::Script script = text::parseScript("bench.txt", text, catalogue, diags);
    benchmark::DoNotOptimize(script.items.data());
    benchmark::DoNotOptimize(diags.warningCount());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
  // Seconds per KiB of input (printed with an SI prefix: 5.2u is 5.2 µs per KiB).
  state.counters["sec_per_KiB"] = benchmark::Counter(
      static_cast<double>(text.size()) / 1024.0,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

std::size_t bytesOf(const benchmark::State& state) {
  return static_cast<std::size_t>(state.range(0)) * 1024;
}

void BM_Prose(benchmark::State& state) {
  parse(state, repeat("", "\\b{SMILE 2} merhaba, nasılsın? Çok iyiyim, teşekkürler. \\e{SMILE 2}\n",
                      bytesOf(state)));
}

void BM_ForeignLettersOneLine(benchmark::State& state) {
  parse(state, repeat("", "q", bytesOf(state)));
}

void BM_DigitRun(benchmark::State& state) {
  parse(state, repeat("", "7", bytesOf(state)));
}

void BM_TagsOneLine(benchmark::State& state) {
  parse(state, repeat("a", "\\e{FEAR 1}", bytesOf(state)));
}

void BM_TagsBetweenPauses(benchmark::State& state) {
  parse(state, repeat("a", ".\\b{SMILE 1}\\e{SMILE 1}", bytesOf(state)));
}

void BM_CombiningMarks(benchmark::State& state) {
  parse(state, repeat("a", "\u0301", bytesOf(state)));
}

// Sizes in KiB. The time per KiB is the same at every size when the cost is linear.
#define FACEANIM_TEXT_SIZES ->Arg(1)->Arg(4)->Arg(16)->Arg(64)->Unit(benchmark::kMicrosecond)

BENCHMARK(BM_Prose) FACEANIM_TEXT_SIZES;
BENCHMARK(BM_ForeignLettersOneLine) FACEANIM_TEXT_SIZES;
BENCHMARK(BM_DigitRun) FACEANIM_TEXT_SIZES;
BENCHMARK(BM_TagsOneLine) FACEANIM_TEXT_SIZES;
BENCHMARK(BM_TagsBetweenPauses) FACEANIM_TEXT_SIZES;
BENCHMARK(BM_CombiningMarks) FACEANIM_TEXT_SIZES;

}  // namespace

BENCHMARK_MAIN();
