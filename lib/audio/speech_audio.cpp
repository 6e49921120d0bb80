#include "audio/speech_audio.h"

#include <espeak-ng/speak_lib.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <string_view>

#include "anim/timing.h"
#include "core/error.h"
#include "core/utf8.h"
#include "text/turkish.h"

namespace faceanim::audio {

namespace {

/// The input's own spelling of a letter when it is one Turkish letter (either case, or
/// â î û); 0 when the letter comes from something else (digits, "x" read "ks").
char32_t sourceSpelling(const text::Item& item, bool alone) {
  const std::u32string cps = core::decodeLossy(item.sourceText);
  if (!alone || cps.size() != 1) return 0;
  const text::CharClass cls = text::classify(cps[0]).cls;
  return cls == text::CharClass::kLetter || cls == text::CharClass::kCircumflex ? cps[0] : 0;
}

/// The punctuation espeak-ng is given for a pause: the input's , ; : . ? ! when it has
/// one of the pause's length, otherwise "," (short) or "." (long).
std::string pauseMarks(const text::Item& item) {
  const bool isLong = item.pause == text::PauseKind::kLong;
  std::string marks;
  bool ofItsLength = false;
  for (char c : item.sourceText) {
    if (std::string_view(",;:.?!").find(c) == std::string_view::npos) continue;
    marks += c;
    ofItsLength =
        ofItsLength || (std::string_view(".?!").find(c) != std::string_view::npos) == isLong;
  }
  return ofItsLength ? marks : std::string(isLong ? "." : ",");
}

}  // namespace

SpokenText spokenText(const text::Script& script) {
  SpokenText out;
  std::size_t chars = 0;  // code points in out.utf8
  bool inWord = false;
  bool sentenceStart = true;
  auto put = [&](char32_t c) {
    core::appendUtf8(out.utf8, c);
    ++chars;
  };
  for (std::size_t i = 0; i < script.items.size(); ++i) {
    const text::Item& item = script.items[i];
    switch (item.kind) {
      case text::ItemKind::kLetter: {
        if (!inWord) {
          if (!out.utf8.empty()) put(U' ');
          out.words.push_back({out.letters.size(), 0, chars, item.loc});
          inWord = true;
        }
        // One input character read as one letter: the input's spelling. ("x" gives k
        // and s from one place; digits give words.)
        const auto sameSource = [&](std::size_t j) {
          return j < script.items.size() && script.items[j].kind == text::ItemKind::kLetter &&
                 script.items[j].loc.line == item.loc.line &&
                 script.items[j].loc.column == item.loc.column;
        };
        const bool alone = !(i > 0 && sameSource(i - 1)) && !sameSource(i + 1);
        char32_t c = sourceSpelling(item, alone);
        if (c == 0) c = item.letter;
        if (sentenceStart && text::turkishLower(c) == c) c = text::turkishUpper(item.letter);
        sentenceStart = false;
        put(c);
        out.letters.push_back(item.letter);
        ++out.words.back().letterCount;
        break;
      }
      case text::ItemKind::kWordBreak:
        inWord = false;
        break;
      case text::ItemKind::kPause:
        // The voice's intonation follows the punctuation: a question rises.
        for (char c : pauseMarks(item)) put(static_cast<char32_t>(c));
        if (item.pause == text::PauseKind::kLong) sentenceStart = true;
        inWord = false;
        break;
      case text::ItemKind::kExpression:
        break;
    }
  }
  return out;
}

namespace {

/// espeak-ng's Turkish phonemes for each letter (espeak-ng 1.51, voice tr: "a" "tS" …;
/// a length mark ":" is ignored). docs/audio.md, "Alignment".
std::string_view soundsOf(char32_t letter) {
  switch (letter) {
    case U'a':
      return "a";
    case U'b':
      return "b";
    case U'c':
      return "dZ";
    case U'ç':
      return "tS";
    case U'd':
      return "d";
    case U'e':
      return "e E &";
    case U'f':
      return "f";
    case U'g':
      return "g J";
    case U'ğ':
      return "j";
    case U'h':
      return "h x";
    case U'ı':
      return "@";
    case U'i':
      return "i I";
    case U'j':
      return "Z";
    case U'k':
      return "k c";
    case U'l':
      return "l L";
    case U'm':
      return "m";
    case U'n':
      return "n N";
    case U'o':
      return "o O";
    case U'ö':
      return "W";
    case U'p':
      return "p";
    case U'r':
      return "R * r";
    case U's':
      return "s";
    case U'ş':
      return "S";
    case U't':
      return "t";
    case U'u':
      return "u U";
    case U'ü':
      return "y Y";
    case U'v':
      return "v w";
    case U'y':
      return "j";
    case U'z':
      return "z";
    default:
      return "";
  }
}

bool soundsLike(char32_t letter, std::string phoneme) {
  while (!phoneme.empty() && phoneme.back() == ':') phoneme.pop_back();
  if (phoneme.empty()) return false;
  std::string_view list = soundsOf(letter);
  while (!list.empty()) {
    const std::size_t space = list.find(' ');
    if (list.substr(0, space) == phoneme) return true;
    list = space == std::string_view::npos ? std::string_view() : list.substr(space + 1);
  }
  return false;
}

/// Letters that espeak-ng gives no time (a phoneme that starts when the next one does:
/// the l of "nasılsın" is the end of the vowel before it) take kShortestSoundSec each
/// (at most a quarter of what they take it from) from the time before them, the letter
/// before and any silence after it, or else from the letter after them. The letters of
/// a word the voice skipped (`skipped`) keep their instant.
void giveTimeToInstants(std::vector<anim::SoundSpan>& spans, const std::vector<bool>& skipped) {
  constexpr double kShortestSoundSec = 0.015;
  constexpr double kInstantSec = 1e-9;
  const std::size_t n = spans.size();
  const auto instant = [&](std::size_t i, double at) {
    return !skipped[i] && spans[i].endSec - spans[i].startSec < kInstantSec &&
           std::abs(spans[i].startSec - at) < kInstantSec;
  };
  for (std::size_t a = 0; a < n;) {
    const double at = spans[a].startSec;
    std::size_t b = a;
    while (b < n && instant(b, at)) ++b;
    if (b == a) {
      ++a;
      continue;
    }
    const double k = static_cast<double>(b - a);
    const double roomBefore = a > 0 ? at - spans[a - 1].startSec : 0.0;
    const double roomAfter = b < n ? spans[b].endSec - at : 0.0;
    if (roomBefore > kInstantSec) {
      const double each = std::min(kShortestSoundSec, roomBefore / (4.0 * k));
      for (std::size_t i = a; i < b; ++i) {
        spans[i] = {at - static_cast<double>(b - i) * each,
                    at - static_cast<double>(b - i - 1) * each};
      }
      spans[a - 1].endSec = std::min(spans[a - 1].endSec, spans[a].startSec);
    } else if (roomAfter > kInstantSec) {
      const double each = std::min(kShortestSoundSec, roomAfter / (4.0 * k));
      for (std::size_t i = a; i < b; ++i) {
        spans[i] = {at + static_cast<double>(i - a) * each,
                    at + static_cast<double>(i - a + 1) * each};
      }
      spans[b].startSec = std::max(spans[b].startSec, spans[b - 1].endSec);
    }
    a = b;
  }
}

}  // namespace

std::vector<int> matchSounds(std::u32string_view letters,
                             const std::vector<std::string>& phonemes) {
  const std::size_t n = letters.size(), m = phonemes.size();
  // A letter may go without a sound of its own: ğ, and a vowel right after a ğ.
  const auto silentOk = [&](std::size_t i) {
    return letters[i] == U'ğ' || (i > 0 && letters[i - 1] == U'ğ' && text::isVowel(letters[i]));
  };
  // done[i][j]: letters i.. can be matched with phonemes j.. (filled from the end).
  std::vector<std::vector<char>> done(n + 1, std::vector<char>(m + 1, 0));
  done[n][m] = 1;
  for (std::size_t i = n; i-- > 0;) {
    for (std::size_t j = m + 1; j-- > 0;) {
      done[i][j] = (j < m && done[i + 1][j + 1] && soundsLike(letters[i], phonemes[j])) ||
                   (silentOk(i) && done[i + 1][j]);
    }
  }
  if (!done[0][0]) return {};
  std::vector<int> match(n, -1);
  for (std::size_t i = 0, j = 0; i < n; ++i) {
    if (j < m && done[i + 1][j + 1] && soundsLike(letters[i], phonemes[j])) {
      match[i] = static_cast<int>(j++);
    }
  }
  return match;
}

LetterAlignment alignLetters(const SpokenText& text, const std::vector<VoiceEvent>& events,
                             double durationSec, const anim::TimingModel& timing) {
  const std::size_t nWords = text.words.size();
  // Each word's phonemes: their spans and names.
  std::vector<std::vector<anim::SoundSpan>> phonemes(nWords);
  std::vector<std::vector<std::string>> names(nWords);
  std::size_t word = nWords;  // none yet
  for (std::size_t e = 0; e < events.size(); ++e) {
    const VoiceEvent& ev = events[e];
    // A sound lasts until the next sound or silence: espeak-ng may give the next word's
    // event the instant the last phoneme of this word starts ("kalem öğretmen": m).
    std::size_t n = e + 1;
    while (n < events.size() && events[n].kind == VoiceEvent::Kind::kWord) ++n;
    const double next = n < events.size() ? events[n].timeSec : durationSec;
    if (ev.kind == VoiceEvent::Kind::kWord) {
      // The word that holds this position, or the next one when it points between two
      // (espeak-ng may split one of ours in two, or point at the space before a word).
      const auto it = std::lower_bound(text.words.begin(), text.words.end(), ev.textPosition,
                                       [](const SpokenText::Word& w, std::size_t pos) {
                                         return w.charStart + w.letterCount < pos;
                                       });
      word = static_cast<std::size_t>(it - text.words.begin());
    } else if (ev.kind == VoiceEvent::Kind::kPhoneme && word < nWords) {
      phonemes[word].push_back({ev.timeSec, std::max(next, ev.timeSec)});
      names[word].push_back(ev.phoneme);
    } else if (ev.kind == VoiceEvent::Kind::kSilence) {
      word = nWords;  // a pause: nothing belongs to a word until the next word event
    }
  }

  // A letter's share of a span it shares: its letterSec, a closure letter weighed as a
  // consonant.
  anim::TimingModel weights = timing;
  weights.closureLetters.clear();
  const auto share = [&](std::size_t first, std::size_t count, double startSec, double endSec,
                         std::vector<anim::SoundSpan>& spans) {
    double total = 0.0;
    for (std::size_t i = 0; i < count; ++i) total += weights.letterSec(text.letters[first + i]);
    double t = startSec;
    for (std::size_t i = 0; i < count; ++i) {
      const double d = (endSec - startSec) * weights.letterSec(text.letters[first + i]) / total;
      spans[first + i] = {t, t + d};
      t += d;
    }
    spans[first + count - 1].endSec = endSec;  // exactly, whatever the rounding
  };

  LetterAlignment out;
  std::vector<anim::SoundSpan>& spans = out.spans;
  spans.resize(text.letters.size());
  for (const std::vector<anim::SoundSpan>& ph : phonemes) out.sounds.push_back(ph.size());
  double previousEnd = 0.0;
  for (std::size_t w = 0; w < nWords; ++w) {
    const SpokenText::Word& wd = text.words[w];
    const std::vector<anim::SoundSpan>& ph = phonemes[w];
    if (ph.empty()) {  // said as nothing: zero-length letters where the last word ended
      for (std::size_t i = 0; i < wd.letterCount; ++i)
        spans[wd.firstLetter + i] = {previousEnd, previousEnd};
      out.unmatched.push_back(w);
      continue;
    }
    const std::u32string_view letters =
        std::u32string_view(text.letters).substr(wd.firstLetter, wd.letterCount);
    std::vector<int> match;
    if (ph.size() == wd.letterCount) {
      for (std::size_t i = 0; i < wd.letterCount; ++i) match.push_back(static_cast<int>(i));
    } else {
      match = matchSounds(letters, names[w]);
    }
    if (match.empty()) {
      share(wd.firstLetter, wd.letterCount, ph.front().startSec, ph.back().endSec, spans);
      out.unmatched.push_back(w);
    } else {
      // Each sound with the silent letters after it (the first one also with any before it).
      for (std::size_t i = 0; i < wd.letterCount;) {
        std::size_t owner = i;
        while (match[owner] < 0) ++owner;  // matchSounds matches at least one letter
        std::size_t end = owner + 1;
        while (end < wd.letterCount && match[end] < 0) ++end;
        const anim::SoundSpan& sound = ph[static_cast<std::size_t>(match[owner])];
        share(wd.firstLetter + i, end - i, sound.startSec, sound.endSec, spans);
        i = end;
      }
    }
    previousEnd = spans[wd.firstLetter + wd.letterCount - 1].endSec;
  }
  std::vector<bool> skipped(spans.size(), false);
  for (std::size_t w : out.unmatched) {
    if (out.sounds[w] > 0) continue;
    for (std::size_t i = 0; i < text.words[w].letterCount; ++i)
      skipped[text.words[w].firstLetter + i] = true;
  }
  giveTimeToInstants(spans, skipped);
  return out;
}

namespace {

struct Collector {
  std::vector<std::int16_t> samples;
  std::vector<VoiceEvent> events;
};

Collector* collector = nullptr;  // the running synthesize() call's (under espeakMutex)

int onSynth(short* wav, int count, espeak_EVENT* ev) {
  if (collector == nullptr) return 0;
  for (espeak_EVENT* e = ev; e && e->type != espeakEVENT_LIST_TERMINATED; ++e) {
    const double t = e->audio_position / 1000.0;
    if (e->type == espeakEVENT_WORD) {
      collector->events.push_back(
          {VoiceEvent::Kind::kWord, t, static_cast<std::size_t>(e->text_position)});
    } else if (e->type == espeakEVENT_PHONEME) {
      // espeak-ng's pause phonemes are "_", "_:", "_!" …; every other name is a sound.
      const bool silence = e->id.string[0] == '_';
      // The name fills id.string, zero-terminated unless it takes all 8 bytes.
      const std::string name(e->id.string, strnlen(e->id.string, sizeof e->id.string));
      collector->events.push_back(
          {silence ? VoiceEvent::Kind::kSilence : VoiceEvent::Kind::kPhoneme, t, 0,
           silence ? "" : name});
    }
  }
  if (wav && count > 0) collector->samples.insert(collector->samples.end(), wav, wav + count);
  return 0;
}

std::mutex espeakMutex;

}  // namespace

Speech synthesize(const text::Script& script, const anim::TimingModel& timing,
                  const VoiceOptions& options) {
  const SpokenText text = spokenText(script);
  const std::lock_guard lock(espeakMutex);
  // espeak-ng starts once per process and stays (it is global; restarting it after
  // espeak_Terminate is not reliable).
  static const int rate =
      espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                        espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
  if (rate <= 0)
    throw core::IoError("espeak-ng cannot start (is the espeak-ng-data package installed?)");
  if (espeak_SetVoiceByName(options.voice.c_str()) != EE_OK) {
    throw core::InputError(fmt::format(
        "--voice: error: espeak-ng has no voice \"{}\"; Turkish is \"tr\", with variants such as "
        "\"tr+f3\" (female) or \"tr+m3\" (`espeak-ng --voices=tr` and `--voices=variant` list "
        "them)",
        options.voice));
  }
  // espeak-ng's rate is in words per minute, 175 by default, 80–450 in its range.
  const int wpm = static_cast<int>(std::lround(std::clamp(175.0 * options.rate, 80.0, 450.0)));
  espeak_SetParameter(espeakRATE, wpm, 0);
  espeak_SetParameter(espeakPITCH, std::clamp(options.pitch, 0, 100), 0);
  Collector c;
  collector = &c;
  struct Release {
    ~Release() { collector = nullptr; }
  } release;
  espeak_SetSynthCallback(onSynth);
  if (!text.utf8.empty()) {
    const espeak_ERROR err = espeak_Synth(text.utf8.c_str(), text.utf8.size() + 1, 0, POS_CHARACTER,
                                          0, espeakCHARS_UTF8, nullptr, nullptr);
    // Synchronous output: espeak_Synth returns when the whole text has been said.
    if (err != EE_OK)
      throw core::InternalError(
          fmt::format("espeak-ng could not synthesise the text ({})", static_cast<int>(err)));
  }
  Speech s;
  s.sampleRate = rate;
  s.samples = std::move(c.samples);
  s.voice = options.voice;
  s.engine = fmt::format("espeak-ng {}", espeak_Info(nullptr));
  LetterAlignment aligned = alignLetters(text, c.events, s.durationSec(), timing);
  s.letters = std::move(aligned.spans);
  for (std::size_t w : aligned.unmatched) {
    const SpokenText::Word& wd = text.words[w];
    Speech::UnmatchedWord u;
    for (std::size_t i = 0; i < wd.letterCount; ++i)
      core::appendUtf8(u.text, text.letters[wd.firstLetter + i]);
    u.loc = wd.loc;
    u.sounds = aligned.sounds[w];
    s.unmatched.push_back(std::move(u));
  }
  return s;
}

void warnUnmatched(const Speech& speech, core::Diagnostics& diags) {
  for (const Speech::UnmatchedWord& u : speech.unmatched) {
    diags.warning(
        u.loc,
        u.sounds == 0
            ? fmt::format("espeak-ng does not say \"{}\"; the mouth skips it", u.text)
            : fmt::format("espeak-ng says \"{}\" in {} sounds that do not match its letters one "
                          "by one; its letters share the word's time",
                          u.text, u.sounds));
  }
}

}  // namespace faceanim::audio
