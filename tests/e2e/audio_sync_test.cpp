// Lip sync with the voice, measured: every letter's keyframe of `faceanim plan --audio`
// against the onset of its phoneme in an independent espeak-ng run over the text as a
// user would give it to espeak-ng (the file without its tags), and speech.wav's length
// against the frames'. docs/audio.md, "Measured sync", quotes what this prints.

#include <espeak-ng/speak_lib.h>
#include <gtest/gtest.h>
#include <sndfile.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/utf8.h"
#include "run.h"

namespace {

namespace fs = std::filesystem;

using e2e::kBin;
using e2e::kSource;

/// Keyframes may lead or lag their phoneme by this much (the issue's bound).
constexpr double kToleranceSec = 0.020;
/// A closure letter's keyframe may come up to the closure hold earlier (docs/anim.md,
/// "Closure hold": the lips close before the burst espeak-ng marks).
constexpr double kClosureLeadSec = 0.050;
const std::u32string kClosureLetters = U"bmpfv";

using e2e::readBytes;

/// Runs faceanim with `args`; its stdout, and the exit code in `code`.
std::string faceanim(const std::string& args, int& code) {
  const fs::path out =
      fs::temp_directory_path() / ("faceanim_sync_out_" + std::to_string(::getpid()));
  const int status = std::system((kBin + " " + args + " >" + out.string()).c_str());
  code = e2e::exitCode(status);
  std::string text = readBytes(out);
  fs::remove(out);
  return text;
}

// --- The reference: espeak-ng's own events over the plain text -----------------------

/// A character of the plain text and where it stands in the file (1-based).
struct PlainChar {
  char32_t c = 0;
  int line = 0;
  int column = 0;
};

/// The file without its \b{…} and \e{…} tags, each character with its line:column.
std::vector<PlainChar> plainText(const std::string& utf8) {
  const std::u32string cps = faceanim::core::decodeLossy(utf8);
  std::vector<PlainChar> out;
  int line = 1, column = 1;
  for (std::size_t i = 0; i < cps.size(); ++i) {
    if (cps[i] == U'\\' && i + 2 < cps.size() && (cps[i + 1] == U'b' || cps[i + 1] == U'e') &&
        cps[i + 2] == U'{') {
      while (i < cps.size() && cps[i] != U'}') {
        ++i;
        ++column;
      }
      ++column;
      continue;
    }
    out.push_back({cps[i], line, column});
    if (cps[i] == U'\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return out;
}

struct Event {
  espeak_EVENT_TYPE type;
  double timeSec;
  int position;  // 1-based character
  int length;
  std::string phoneme;
};

std::vector<Event>* events = nullptr;

int collect(short*, int, espeak_EVENT* ev) {
  for (espeak_EVENT* e = ev; e && e->type != espeakEVENT_LIST_TERMINATED; ++e) {
    std::string name;
    if (e->type == espeakEVENT_PHONEME)
      name.assign(e->id.string, strnlen(e->id.string, sizeof e->id.string));
    events->push_back({e->type, e->audio_position / 1000.0, e->text_position, e->length, name});
  }
  return 0;
}

/// espeak-ng's events for `text`, said in a child process: espeak-ng's wave generator
/// carries state from one text to the next within a process, and faceanim says each
/// text once in a fresh one.
std::vector<Event> speak(const std::vector<PlainChar>& text) {
  std::string utf8;
  for (const PlainChar& p : text) faceanim::core::appendUtf8(utf8, p.c);
  const fs::path file =
      fs::temp_directory_path() / ("faceanim_sync_events_" + std::to_string(::getpid()));
  const pid_t child = ::fork();
  if (child == 0) {
    const int rate =
        espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                          espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
    std::vector<Event> out;
    events = &out;
    espeak_SetSynthCallback(collect);
    if (rate <= 0 || espeak_SetVoiceByName("tr") != EE_OK ||
        espeak_Synth(utf8.c_str(), utf8.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8, nullptr,
                     nullptr) != EE_OK) {
      ::_exit(1);
    }
    std::ofstream o(file);
    for (const Event& e : out) {
      o << static_cast<int>(e.type) << ' ' << e.timeSec << ' ' << e.position << ' ' << e.length
        << ' ' << (e.phoneme.empty() ? "-" : e.phoneme) << '\n';
    }
    o.close();
    ::_exit(o ? 0 : 1);
  }
  int status = -1;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "espeak-ng failed";
  std::vector<Event> out;
  std::ifstream in(file);
  int type = 0;
  Event e{};
  while (in >> type >> e.timeSec >> e.position >> e.length >> e.phoneme) {
    e.type = static_cast<espeak_EVENT_TYPE>(type);
    if (e.phoneme == "-") e.phoneme.clear();
    out.push_back(e);
  }
  fs::remove(file);
  return out;
}

/// The Turkish letter a character of the text reads as (lower case; â î û as a i u), or 0.
char32_t letterOf(char32_t c) {
  static const std::map<char32_t, char32_t> upper{
      {U'Ç', U'ç'}, {U'Ğ', U'ğ'}, {U'I', U'ı'}, {U'İ', U'i'}, {U'Ö', U'ö'},
      {U'Ş', U'ş'}, {U'Ü', U'ü'}, {U'Â', U'a'}, {U'Î', U'i'}, {U'Û', U'u'},
      {U'â', U'a'}, {U'î', U'i'}, {U'û', U'u'}};
  if (const auto it = upper.find(c); it != upper.end()) return it->second;
  if (c >= U'A' && c <= U'Z') c = c - U'A' + U'a';
  return std::u32string_view(U"abcçdefgğhıijklmnoöprsştuüvyz").find(c) != std::u32string_view::npos
             ? c
             : 0;
}

/// The letters each espeak-ng Turkish phoneme writes (written from espeak-ng's -X
/// output, independently of lib/audio's table).
bool writes(const std::string& phoneme, char32_t letter) {
  static const std::map<std::string, std::u32string> table{
      {"a", U"a"},  {"b", U"b"}, {"dZ", U"c"}, {"tS", U"ç"}, {"d", U"d"},  {"e", U"e"}, {"E", U"e"},
      {"&", U"e"},  {"f", U"f"}, {"g", U"g"},  {"J", U"g"},  {"h", U"h"},  {"@", U"ı"}, {"i", U"i"},
      {"I", U"iı"}, {"Z", U"j"}, {"k", U"k"},  {"c", U"k"},  {"l", U"l"},  {"L", U"l"}, {"m", U"m"},
      {"n", U"n"},  {"N", U"n"}, {"o", U"o"},  {"O", U"o"},  {"W", U"ö"},  {"p", U"p"}, {"R", U"r"},
      {"*", U"r"},  {"r", U"r"}, {"s", U"s"},  {"S", U"ş"},  {"t", U"t"},  {"u", U"u"}, {"U", U"u"},
      {"y", U"ü"},  {"Y", U"ü"}, {"v", U"v"},  {"w", U"v"},  {"j", U"yğ"}, {"z", U"z"}};
  std::string base = phoneme;
  while (!base.empty() && base.back() == ':') base.pop_back();
  const auto it = table.find(base);
  return it != table.end() && it->second.find(letter) != std::u32string::npos;
}

/// Where each letter of the file (by line:column) starts to sound, on the audio's clock:
/// an edit-distance alignment of each word's letters with its phonemes; a letter paired
/// with a phoneme that writes it gets that phoneme's onset. `unsounded` gets the letters
/// without one (ğ, a vowel espeak-ng merges across a ğ).
std::map<std::pair<int, int>, double> phonemeOnsets(const fs::path& file,
                                                    std::vector<std::string>& unsounded) {
  const std::vector<PlainChar> text = plainText(readBytes(file));
  const std::vector<Event> ev = speak(text);
  struct Word {
    int position, length;
    std::vector<std::pair<std::string, double>> phonemes;
  };
  std::vector<Word> words;
  bool open = false;
  for (const Event& e : ev) {
    if (e.type == espeakEVENT_WORD) {
      words.push_back({e.position, e.length, {}});
      open = true;
    } else if (e.type == espeakEVENT_PHONEME) {
      if (e.phoneme.rfind('_', 0) == 0) {
        open = false;  // a pause: the word is over
      } else if (open) {
        words.back().phonemes.push_back({e.phoneme, e.timeSec});
      }
    }
  }
  std::map<std::pair<int, int>, double> onsets;
  for (const Word& w : words) {
    std::vector<const PlainChar*> letters;
    for (int i = w.position - 1; i < w.position - 1 + w.length && i < static_cast<int>(text.size());
         ++i) {
      if (i >= 0 && letterOf(text[static_cast<std::size_t>(i)].c) != 0)
        letters.push_back(&text[static_cast<std::size_t>(i)]);
    }
    const std::size_t n = letters.size(), m = w.phonemes.size();
    // cost[i][j]: aligning letters i.. with phonemes j..
    std::vector<std::vector<int>> cost(n + 1, std::vector<int>(m + 1, 0));
    for (std::size_t i = n + 1; i-- > 0;) {
      for (std::size_t j = m + 1; j-- > 0;) {
        if (i == n && j == m) continue;
        int best = 1 << 20;
        if (i < n) best = std::min(best, 1 + cost[i + 1][j]);
        if (j < m) best = std::min(best, 1 + cost[i][j + 1]);
        if (i < n && j < m) {
          best = std::min(best, (writes(w.phonemes[j].first, letterOf(letters[i]->c)) ? 0 : 2) +
                                    cost[i + 1][j + 1]);
        }
        cost[i][j] = best;
      }
    }
    for (std::size_t i = 0, j = 0; i < n;) {
      const bool pair = j < m && writes(w.phonemes[j].first, letterOf(letters[i]->c));
      if (pair && cost[i][j] == cost[i + 1][j + 1]) {
        onsets[{letters[i]->line, letters[i]->column}] = w.phonemes[j].second;
        ++i;
        ++j;
      } else if (j < m && cost[i][j] == 1 + cost[i][j + 1]) {
        ++j;  // a phoneme of no letter
      } else {
        // A letter without a phoneme of its own (or with one that does not write it).
        std::string s =
            std::to_string(letters[i]->line) + ":" + std::to_string(letters[i]->column) + " ";
        faceanim::core::appendUtf8(s, letters[i]->c);
        unsounded.push_back(s);
        if (cost[i][j] != 1 + cost[i + 1][j]) ++j;
        ++i;
      }
    }
  }
  return onsets;
}

}  // namespace

namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size()))) - 1;
  return v[std::min(k, v.size() - 1)];
}

/// Measures one text; the figures are printed for docs/audio.md.
void measure(const fs::path& file) {
  SCOPED_TRACE(file.string());
  // The run a user makes: its speech.wav and frame count (one frame rendered suffices:
  // every --frames shard writes the whole speech.wav and timing.json).
  const fs::path dir = fs::temp_directory_path() / ("faceanim_sync_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  int code = -1;
  faceanim("say " + file.string() + " -o " + dir.string() +
               " --audio --frames 1-1 --size 32x24 --spp 1 --quiet",
           code);
  ASSERT_EQ(code, 0);
  const nlohmann::json timing = nlohmann::json::parse(readBytes(dir / "timing.json"));
  const double offsetSec = timing["audio"]["offset_s"];
  const int frameCount = timing["frame_count"];
  const double fps = timing["fps"];
  SF_INFO info{};
  SNDFILE* wav = sf_open((dir / "speech.wav").c_str(), SFM_READ, &info);
  ASSERT_NE(wav, nullptr);
  sf_close(wav);
  fs::remove_all(dir);
  // Exactly as long as the frames: round(frame_count / fps · rate) samples.
  EXPECT_EQ(info.frames, std::llround(frameCount / fps * info.samplerate));
  EXPECT_EQ(info.channels, 1);

  // The schedule say renders (plan --audio prints it) against the reference onsets.
  const nlohmann::json plan =
      nlohmann::json::parse(faceanim("plan --audio --json " + file.string(), code));
  ASSERT_EQ(code, 0);
  std::vector<std::string> unsounded;
  const std::map<std::pair<int, int>, double> onsets = phonemeOnsets(file, unsounded);
  std::map<std::pair<int, int>, int>
      keysAt;  // letters read from one place ("x", digits) are skipped
  for (const nlohmann::json& k : plan["keyframes"]) {
    if (k["kind"] == "letter" && !k.value("hold", false))
      ++keysAt[{k["line"].get<int>(), k["column"].get<int>()}];
  }
  std::vector<double> errors;  // |key − onset| of the letters that are not closures
  double closureLead = 0.0, closureLag = -1.0, worst = 0.0;
  std::string worstAt;
  int letters = 0, zeroLength = 0, closures = 0, missing = 0;
  for (const nlohmann::json& k : plan["keyframes"]) {
    if (k["kind"] != "letter") continue;
    const std::string at = k["source"];
    if (k["duration_s"].get<double>() <= 0.0) {
      ++zeroLength;
      ADD_FAILURE() << at << " " << k["label"] << " has a zero-length keyframe";
    }
    if (k.value("hold", false)) continue;
    ++letters;
    const std::pair<int, int> loc{k["line"].get<int>(), k["column"].get<int>()};
    if (keysAt[loc] != 1) continue;
    const auto onset = onsets.find(loc);
    if (onset == onsets.end()) {
      ++missing;
      continue;
    }
    const double error = k["time_s"].get<double>() - offsetSec - onset->second;
    const std::u32string letter = faceanim::core::decodeLossy(k["label"].get<std::string>());
    if (kClosureLetters.find(letter) != std::u32string::npos) {
      ++closures;
      closureLead = std::max(closureLead, -error);
      closureLag = std::max(closureLag, error);
      EXPECT_GE(error, -kClosureLeadSec - 1e-6) << at << " " << k["label"];
      EXPECT_LE(error, kToleranceSec) << at << " " << k["label"];
    } else {
      errors.push_back(std::abs(error));
      if (std::abs(error) > std::max(worst, 1e-6)) {
        worst = std::abs(error);
        worstAt = at + " " + k["label"].get<std::string>();
      }
      EXPECT_LE(std::abs(error), kToleranceSec)
          << at << " " << k["label"] << ": " << error * 1000.0 << " ms";
    }
  }
  EXPECT_EQ(zeroLength, 0);
  const double p95 = percentile(errors, 0.95);
  EXPECT_LE(p95, kToleranceSec);
  // Every letter is measured but those without a phoneme of their own.
  EXPECT_EQ(missing, static_cast<int>(unsounded.size()));
  std::string without;
  for (const std::string& u : unsounded) without += " " + u;
  std::printf(
      "%s: %d letters, %zu measured, %d closure letters; |key - onset| median %.1f ms, p95 %.1f "
      "ms, "
      "max %.1f ms (%s); closures lead by up to %.1f ms, lag up to %.1f ms; %d without a sound of "
      "their own:%s; zero-length %d of %d; speech.wav %lld samples = %d frames / %g fps at %d Hz\n",
      file.filename().c_str(), letters, errors.size() + static_cast<std::size_t>(closures),
      closures, percentile(errors, 0.5) * 1000.0, p95 * 1000.0, worst * 1000.0, worstAt.c_str(),
      closureLead * 1000.0, std::max(closureLag, 0.0) * 1000.0, missing, without.c_str(),
      zeroLength, letters, static_cast<long long>(info.frames), frameCount, fps, info.samplerate);
}

TEST(AudioSync, PaperExample) {
  measure(kSource / "examples/paper.txt");
}
TEST(AudioSync, Paragraph) {
  measure(kSource / "examples/paragraph.txt");
}
TEST(AudioSync, OneMinuteText) {
  measure(kSource / "tests/e2e/data/one_minute.txt");
  if (fs::exists(kSource / "examples/minute.txt")) measure(kSource / "examples/minute.txt");
}

}  // namespace
