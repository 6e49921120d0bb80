#pragma once
// Numeric command-line options that report a bad value the way the rest of faceanim
// does: `faceanim say: error: --spp must be an integer from 1 to 1024, not "1.5"` (exit
// 1), instead of CLI11's bare "Could not convert: --spp = 1.5".

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

#include "core/error.h"

namespace faceanim::app {

/// The frame rates `say` and `plan` accept (frames per second).
inline constexpr double kMinFps = 1.0;
inline constexpr double kMaxFps = 240.0;

namespace detail {

template <class T>
struct Unwrapped {
  using type = T;
};
template <class T>
struct Unwrapped<std::optional<T>> {
  using type = T;
};

/// `text` as a number of type N when all of it is one (an optional leading '+'; for
/// floating point also 1e3, never nan or inf), else nullopt.
template <class N>
std::optional<N> parseNumber(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty() || text.front() == '+' || (std::is_unsigned_v<N> && text.front() == '-'))
    return std::nullopt;
  N v{};
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || p != end) return std::nullopt;
  if constexpr (std::is_floating_point_v<N>) {
    if (!std::isfinite(v)) return std::nullopt;
  }
  return v;
}

}  // namespace detail

/// Adds the option `name` (e.g. "--spp") to `cmd`, stored in `value` (an integer or
/// floating-point variable, or a std::optional of one) like CLI::App::add_option. Its
/// value must be a number of that type from `lo` to `hi`; anything else is
/// core::InputError `faceanim CMD: error: NAME must be an integer from LO to HI, not
/// "TEXT"` ("a number" for floating point), raised while the command line is parsed.
template <class T, class N = typename detail::Unwrapped<T>::type>
CLI::Option* addNumberOption(CLI::App* cmd, const std::string& name, T& value,
                             const std::string& description, N lo, N hi) {
  static_assert(std::is_arithmetic_v<N>);
  const std::string command = cmd->get_name();
  const std::string option =
      name.substr(name.rfind(',') == std::string::npos ? 0 : name.rfind(',') + 1);
  CLI::Validator check(
      [command, option, lo, hi](std::string& text) -> std::string {
        const std::optional<N> v = detail::parseNumber<N>(text);
        if (!v || *v < lo || *v > hi) {
          throw core::InputError(
              fmt::format("faceanim {}: error: {} must be {} from {} to {}, not \"{}\"", command,
                          option, std::is_integral_v<N> ? "an integer" : "a number", lo, hi, text));
        }
        return {};
      },
      "", "");
  return cmd->add_option(name, value, description)->check(check);
}

}  // namespace faceanim::app
