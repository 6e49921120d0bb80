#include "audio/speech_audio.h"

#include <espeak-ng/speak_lib.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "anim/timing.h"
#include "core/error.h"
#include "core/utf8.h"

namespace faceanim::audio {

SpokenText spokenText(const text::Script& script) {
  SpokenText out;
  std::size_t chars = 0;  // code points in out.utf8
  bool inWord = false;
  auto put = [&](std::string_view s) {
    out.utf8 += s;
    chars += s.size();  // ASCII only
  };
  for (const text::Item& item : script.items) {
    switch (item.kind) {
      case text::ItemKind::kLetter:
        if (!inWord) {
          if (!out.utf8.empty() && out.utf8.back() != ' ') put(" ");
          out.words.push_back({out.letters.size(), 0, chars});
          inWord = true;
        }
        core::appendUtf8(out.utf8, item.letter);
        ++chars;
        out.letters.push_back(item.letter);
        ++out.words.back().letterCount;
        break;
      case text::ItemKind::kWordBreak:
        inWord = false;
        break;
      case text::ItemKind::kPause:
        // The voice's intonation follows the punctuation: a question rises.
        if (item.pause == text::PauseKind::kShort) {
          put(", ");
        } else {
          put(item.sourceText.find('?') != std::string::npos   ? "? "
              : item.sourceText.find('!') != std::string::npos ? "! "
                                                                : ". ");
        }
        inWord = false;
        break;
      case text::ItemKind::kExpression:
        break;
    }
  }
  return out;
}

std::vector<anim::SoundSpan> alignLetters(const SpokenText& text, const std::vector<VoiceEvent>& events,
                                          double durationSec, const anim::TimingModel& timing) {
  const std::size_t nWords = text.words.size();
  // Each word's phoneme start times and where its last phoneme ends.
  std::vector<std::vector<anim::SoundSpan>> phonemes(nWords);
  std::vector<double> wordStart(nWords, -1.0), wordEnd(nWords, -1.0);
  std::size_t word = nWords;  // none yet
  for (std::size_t e = 0; e < events.size(); ++e) {
    const VoiceEvent& ev = events[e];
    // A sound lasts until the next sound or silence: espeak-ng may give the next word's
    // event the instant the last phoneme of this word starts ("kalem öğretmen": m).
    std::size_t n = e + 1;
    while (n < events.size() && events[n].kind == VoiceEvent::Kind::kWord) ++n;
    const double next = n < events.size() ? events[n].timeSec : durationSec;
    if (ev.kind == VoiceEvent::Kind::kWord) {
      // The word whose text holds this position (espeak may split one of ours in two).
      const auto it = std::upper_bound(text.words.begin(), text.words.end(), ev.textPosition,
                                       [](std::size_t pos, const SpokenText::Word& w) { return pos < w.charStart + 1; });
      word = it == text.words.begin() ? nWords : static_cast<std::size_t>(it - text.words.begin()) - 1;
      if (word < nWords && wordStart[word] < 0.0) wordStart[word] = ev.timeSec;
    } else if (ev.kind == VoiceEvent::Kind::kPhoneme && word < nWords) {
      phonemes[word].push_back({ev.timeSec, std::max(next, ev.timeSec)});
      wordEnd[word] = std::max(next, ev.timeSec);
    } else if (ev.kind == VoiceEvent::Kind::kSilence) {
      word = nWords;  // a pause: nothing belongs to a word until the next word event
    }
  }

  // A letter's share of a word said in another number of phonemes: its letterSec, a
  // closure letter weighed as a consonant.
  anim::TimingModel weights = timing;
  weights.closureLetters.clear();
  std::vector<anim::SoundSpan> spans(text.letters.size());
  double previousEnd = 0.0;
  for (std::size_t w = 0; w < nWords; ++w) {
    const SpokenText::Word& wd = text.words[w];
    const std::vector<anim::SoundSpan>& ph = phonemes[w];
    if (ph.empty()) {  // said as nothing: zero-length letters where the last word ended
      for (std::size_t i = 0; i < wd.letterCount; ++i) spans[wd.firstLetter + i] = {previousEnd, previousEnd};
      continue;
    }
    if (ph.size() == wd.letterCount) {
      for (std::size_t i = 0; i < wd.letterCount; ++i) spans[wd.firstLetter + i] = ph[i];
    } else {
      double total = 0.0;
      for (std::size_t i = 0; i < wd.letterCount; ++i) total += weights.letterSec(text.letters[wd.firstLetter + i]);
      const double start = ph.front().startSec;
      const double length = wordEnd[w] - start;
      double t = start;
      for (std::size_t i = 0; i < wd.letterCount; ++i) {
        const double d = length * weights.letterSec(text.letters[wd.firstLetter + i]) / total;
        spans[wd.firstLetter + i] = {t, t + d};
        t += d;
      }
    }
    previousEnd = spans[wd.firstLetter + wd.letterCount - 1].endSec;
  }
  return spans;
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
      collector->events.push_back({VoiceEvent::Kind::kWord, t, static_cast<std::size_t>(e->text_position)});
    } else if (e->type == espeakEVENT_PHONEME) {
      // espeak-ng's pause phonemes are "_", "_:", "_!" …; every other name is a sound.
      const bool silence = e->id.string[0] == '_';
      collector->events.push_back({silence ? VoiceEvent::Kind::kSilence : VoiceEvent::Kind::kPhoneme, t, 0});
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
  static const int rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                                            espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
  if (rate <= 0) throw core::IoError("espeak-ng cannot start (is the espeak-ng-data package installed?)");
  if (espeak_SetVoiceByName(options.voice.c_str()) != EE_OK) {
    throw core::InputError(fmt::format(
        "--voice: error: espeak-ng has no voice \"{}\"; Turkish is \"tr\", with variants such as "
        "\"tr+f3\" (female) or \"tr+m3\" (`espeak-ng --voices=tr` and `--voices=variant` list them)",
        options.voice));
  }
  // espeak-ng's rate is in words per minute, 175 by default, 80–450 in its range.
  const int wpm = static_cast<int>(std::lround(std::clamp(175.0 * options.rate, 80.0, 450.0)));
  espeak_SetParameter(espeakRATE, wpm, 0);
  Collector c;
  collector = &c;
  struct Release {
    ~Release() { collector = nullptr; }
  } release;
  espeak_SetSynthCallback(onSynth);
  if (!text.utf8.empty()) {
    const espeak_ERROR err = espeak_Synth(text.utf8.c_str(), text.utf8.size() + 1, 0, POS_CHARACTER, 0,
                                          espeakCHARS_UTF8, nullptr, nullptr);
    // Synchronous output: espeak_Synth returns when the whole text has been said.
    if (err != EE_OK) throw core::InternalError(fmt::format("espeak-ng could not synthesise the text ({})", static_cast<int>(err)));
  }
  Speech s;
  s.sampleRate = rate;
  s.samples = std::move(c.samples);
  s.voice = options.voice;
  s.engine = fmt::format("espeak-ng {}", espeak_Info(nullptr));
  s.letters = alignLetters(text, c.events, s.durationSec(), timing);
  return s;
}

}  // namespace faceanim::audio
