#include "tests/golden/golden_compare.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <sstream>
#include <string>

namespace faceanim::golden {

namespace fs = std::filesystem;

testing::AssertionResult matchesReference(const fs::path& actual, const fs::path& reference,
                                          const fs::path& diffPath) {
  if (!fs::exists(reference)) {
    return testing::AssertionFailure() << reference << " is missing: run scripts/update-goldens";
  }
  OIIO::ImageBuf a(actual.string());
  OIIO::ImageBuf b(reference.string());
  if (!a.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
    return testing::AssertionFailure() << "cannot read " << actual << ": " << a.geterror();
  }
  if (!b.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
    return testing::AssertionFailure() << "cannot read " << reference << ": " << b.geterror();
  }
  const OIIO::ImageSpec& sa = a.spec();
  const OIIO::ImageSpec& sb = b.spec();
  if (sa.width != sb.width || sa.height != sb.height || sa.nchannels != sb.nchannels) {
    return testing::AssertionFailure()
           << actual << " is " << sa.width << "x" << sa.height << " with " << sa.nchannels
           << " channels, its reference " << reference << " " << sb.width << "x" << sb.height
           << " with " << sb.nchannels << "\n  if the change is intended, run scripts/update-goldens";
  }

  const OIIO::ImageBufAlgo::CompareResults r =
      OIIO::ImageBufAlgo::compare(a, b, kFailThreshold, kFailThreshold);
  // OIIO 2.4 sets r.error both when the comparison itself failed (it then says why
  // through geterror()) and whenever a pixel exceeds the fail threshold (nfail > 0),
  // which the percentage rule below may allow. So: a message is a compare error; the
  // flag without one must come with failing pixels.
  if (a.has_error() || b.has_error()) {
    return testing::AssertionFailure() << "cannot compare " << actual << " with " << reference << ": "
                                       << a.geterror() << b.geterror();
  }
  if (r.error && r.nfail == 0) {
    return testing::AssertionFailure() << "OIIO could not compare " << actual << " with " << reference
                                       << " and gave no reason";
  }
  const double pixels = static_cast<double>(sa.width) * static_cast<double>(sa.height);
  const double failPercent = 100.0 * static_cast<double>(r.nfail) / pixels;
  if (failPercent <= kFailPercent && r.maxerror <= kHardFail) return testing::AssertionSuccess();

  // Numbers at the stream's default precision (AssertionResult prints every digit).
  std::ostringstream m;
  m << actual.filename().string() << ": " << r.nfail << " pixels (" << failPercent
    << " %) differ by more than " << kFailThreshold << ", max error " << r.maxerror << " at (" << r.maxx
    << ", " << r.maxy << ")\n  new frame: " << actual;
  const OIIO::ImageBuf diff = OIIO::ImageBufAlgo::mul(OIIO::ImageBufAlgo::absdiff(a, b), 8.0f);
  if (diff.has_error() || !diff.write(diffPath.string())) {
    m << "\n  (no diff image: " << diff.geterror() << ")";
  } else {
    m << "\n  diff x8:   " << diffPath;
  }
  m << "\n  if the change is intended, run scripts/update-goldens";
  return testing::AssertionFailure() << m.str();
}

}  // namespace faceanim::golden
