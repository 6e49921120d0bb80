#include "face/fibres.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "core/diagnostics.h"
#include "core/error.h"
#include "core/suggest.h"
#include "face/face.h"

namespace faceanim::face {

namespace {

constexpr std::string_view kFibresFormat = "faceanim-fibres-1";
constexpr std::array<std::string_view, 3> kKindNames{"hair", "brow", "lash"};

/// One whitespace-separated field of a line and its 1-based column.
struct Field {
  std::string_view text;
  int column = 1;
};

std::vector<Field> splitFields(std::string_view line) {
  std::vector<Field> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i >= line.size() || line[i] == '#') break;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '#') ++i;
    out.push_back({line.substr(start, i - start), static_cast<int>(start) + 1});
  }
  return out;
}

/// The fibre file's reader: each error names the line and the field's column.
class Reader {
 public:
  Reader(const std::string& source, core::Diagnostics& d) : source_(source), d_(d) {}

  void startLine(int line, std::string_view text) {
    line_ = line;
    text_ = text;
  }
  void error(const Field& f, std::string message) {
    d_.error({source_, line_, f.column}, std::move(message), std::string(text_),
             std::max(1, static_cast<int>(f.text.size())));
  }
  void error(int column, std::string message) {
    d_.error({source_, line_, column}, std::move(message), std::string(text_), 1);
  }

  /// A finite number in [lo, hi]; false (and an error) otherwise.
  bool number(const Field& f, std::string_view what, double lo, double hi, float& out) {
    double v = 0.0;
    const char* end = f.text.data() + f.text.size();
    const auto [ptr, ec] = std::from_chars(f.text.data(), end, v);
    if (ec != std::errc() || ptr != end || !std::isfinite(v)) {
      error(f, fmt::format("{} must be a number, not \"{}\"", what, f.text));
      return false;
    }
    if (v < lo || v > hi) {
      error(f, fmt::format("{} = {} is out of range ({} to {})", what, f.text, lo, hi));
      return false;
    }
    out = static_cast<float>(v);
    return true;
  }

  bool index(const Field& f, std::string_view what, std::size_t count, std::uint32_t& out) {
    std::uint64_t v = 0;
    const char* end = f.text.data() + f.text.size();
    const auto [ptr, ec] = std::from_chars(f.text.data(), end, v);
    if (ec != std::errc() || ptr != end) {
      error(f, fmt::format("{} must be a whole number, not \"{}\"", what, f.text));
      return false;
    }
    if (v >= count) {
      error(f, fmt::format("{} {} is past the skin's last triangle ({})", what, f.text,
                           count == 0 ? std::string("none") : std::to_string(count - 1)));
      return false;
    }
    out = static_cast<std::uint32_t>(v);
    return true;
  }

  int line() const { return line_; }

 private:
  const std::string& source_;
  core::Diagnostics& d_;
  int line_ = 0;
  std::string_view text_;
};

std::vector<std::string> recordNames() {
  std::vector<std::string> names{"format", "radius"};
  for (std::string_view k : kKindNames) names.emplace_back(k);
  return names;
}

}  // namespace

std::string_view fibreKindName(FibreKind k) {
  const auto i = static_cast<std::size_t>(k);
  return i < kKindNames.size() ? kKindNames[i] : std::string_view("?");
}

FibreKind fibreKindFromName(std::string_view name) {
  for (std::size_t i = 0; i < kKindNames.size(); ++i)
    if (kKindNames[i] == name) return static_cast<FibreKind>(i);
  return FibreKind::kCount;
}

std::string fibresText(const Fibres& fibres) {
  std::string o =
      "# faceanim fibres: hair, brows and lashes rooted on the skin (data/face/README.md).\n"
      "# KIND TRIANGLE B1 B2 LENGTH_MM AZIMUTH_DEG ELEVATION_DEG CURVATURE_PER_MM\n";
  o += fmt::format("format {}\n", kFibresFormat);
  std::array<bool, 3> used{};
  for (const Fibre& f : fibres.fibres) used[static_cast<std::size_t>(f.kind)] = true;
  for (std::size_t k = 0; k < used.size(); ++k) {
    if (used[k])
      o += fmt::format("radius {} {} {}\n", kKindNames[k], fibres.rootRadiusMm[k],
                       fibres.tipRadiusMm[k]);
  }
  for (const Fibre& f : fibres.fibres) {
    o += fmt::format("{} {} {:.4f} {:.4f} {:.2f} {:.1f} {:.1f} {:.4f}\n", fibreKindName(f.kind),
                     f.triangle, f.bary.x, f.bary.y, f.lengthMm, f.azimuthDeg, f.elevationDeg,
                     f.curvaturePerMm);
  }
  return o;
}

Fibres parseFibres(std::string_view text, const std::string& sourceName, const TriMesh& skin) {
  core::Diagnostics d;
  Reader r(sourceName, d);
  Fibres out;
  std::array<bool, 3> haveRadius{};
  std::array<int, 3> firstUse{};  // line of the first fibre of each kind
  bool haveFormat = false;
  const std::vector<std::string> names = recordNames();
  int lineNo = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string_view line =
        text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    r.startLine(lineNo, line);
    const std::vector<Field> f = splitFields(line);
    if (f.empty()) continue;
    const std::string_view rec = f[0].text;
    if (!haveFormat) {
      if (rec != "format" || f.size() != 2 || f[1].text != kFibresFormat) {
        r.error(f[0], fmt::format("a fibres file starts with \"format {}\"", kFibresFormat));
        throw core::InputError(std::move(d));
      }
      haveFormat = true;
      continue;
    }
    if (rec == "radius") {
      if (f.size() != 4) {
        r.error(f[0], fmt::format("radius needs KIND ROOT_MM TIP_MM, not {} fields", f.size() - 1));
        continue;
      }
      const FibreKind k = fibreKindFromName(f[1].text);
      if (k == FibreKind::kCount) {
        r.error(f[1], fmt::format("unknown fibre kind \"{}\"; expected one of: hair, brow, lash",
                                  f[1].text));
        continue;
      }
      const auto ki = static_cast<std::size_t>(k);
      if (haveRadius[ki]) r.error(f[1], fmt::format("a second radius line for {}", f[1].text));
      haveRadius[ki] = true;
      r.number(f[2], "root radius", 0.001, 2.0, out.rootRadiusMm[ki]);
      r.number(f[3], "tip radius", 0.001, 2.0, out.tipRadiusMm[ki]);
      continue;
    }
    const FibreKind k = fibreKindFromName(rec);
    if (k == FibreKind::kCount) {
      r.error(f[0], fmt::format("unknown record \"{}\"{}", rec, core::didYouMean(rec, names)));
      continue;
    }
    if (f.size() != 8) {
      r.error(f[0], fmt::format("a fibre needs 7 fields after its kind (TRIANGLE B1 B2 LENGTH_MM "
                                "AZIMUTH_DEG ELEVATION_DEG CURVATURE_PER_MM), not {}",
                                f.size() - 1));
      continue;
    }
    if (out.fibres.size() >= kMaxFibres) {
      r.error(f[0], fmt::format("more than {} fibres", kMaxFibres));
      throw core::InputError(std::move(d));
    }
    Fibre fb;
    fb.kind = k;
    bool ok = r.index(f[1], "triangle", skin.triangles.size(), fb.triangle);
    ok = r.number(f[2], "b1", 0.0, 1.0, fb.bary.x) && ok;
    ok = r.number(f[3], "b2", 0.0, 1.0, fb.bary.y) && ok;
    if (ok && fb.bary.x + fb.bary.y > 1.0f + 1e-4f)
      r.error(f[2], fmt::format("b1 + b2 = {} is more than 1: the root is outside its triangle",
                                fb.bary.x + fb.bary.y));
    ok = r.number(f[4], "length_mm", 0.01, 1000.0, fb.lengthMm) && ok;
    ok = r.number(f[5], "azimuth_deg", -360.0, 360.0, fb.azimuthDeg) && ok;
    ok = r.number(f[6], "elevation_deg", -90.0, 90.0, fb.elevationDeg) && ok;
    ok = r.number(f[7], "curvature_per_mm", -10.0, 10.0, fb.curvaturePerMm) && ok;
    const auto ki = static_cast<std::size_t>(k);
    if (firstUse[ki] == 0) {
      firstUse[ki] = lineNo;
      if (!haveRadius[ki])
        r.error(f[0], fmt::format("a {} fibre before the \"radius {}\" line", rec, rec));
    }
    if (ok) out.fibres.push_back(fb);
  }
  if (!haveFormat) {
    d.error({sourceName, 1, 1},
            fmt::format("a fibres file starts with \"format {}\"", kFibresFormat));
  }
  if (d.hasErrors()) throw core::InputError(std::move(d));
  return out;
}

}  // namespace faceanim::face
