#include "fala/experiment/simulate.h"

#include <cstdio>

#include "fala/core/error.h"
#include "fala/experiment/session.h"
#include "fala/phonetics/inventory.h"
#include "fala/visemes/viseme.h"

#include "random.h"

namespace fala::experiment {

std::vector<ItemInfo> itemClasses(const stimuli::Protocol& protocol) {
  const visemes::VisemeModel civ = visemes::VisemeModel::builtin("civ");
  const auto& inventory = phonetics::Inventory::brazilianPortuguese();
  std::vector<ItemInfo> out;
  for (const stimuli::Item& item : protocol.items) {
    std::vector<phonetics::Phone> phones;
    double t = 0;
    for (const std::string& ipa : item.transcription.phoneSequence()) phones.push_back({ipa, t, t += 0.1});
    std::string cls = item.id;
    for (size_t i = 0; i < phones.size(); ++i) {
      const phonetics::PhoneInfo* info = inventory.lookup(phones[i].ipa);
      if (info && info->cls == phonetics::PhoneClass::Consonant) {
        cls = civ.choose(phones, i).viseme;
        break;
      }
    }
    out.push_back({item.id, cls});
  }
  return out;
}

std::string simulatedSubjectCode(const std::string& prefix, int index) {
  char number[16];
  std::snprintf(number, sizeof number, "%03d", index + 1);
  return prefix + number;
}

void checkSimulationOptions(const SimulationOptions& o) {
  if (o.subjects < 1) throw InputError({"", 0, "--subjects"}, "expected at least 1 subject");
  // The longest code is the last one's.
  const std::string last = simulatedSubjectCode(o.codePrefix, o.subjects - 1);
  try {
    checkSubjectCode(last, "--prefix");
  } catch (const InputError&) {
    throw InputError({"", 0, "--prefix"},
                     "prefix '" + o.codePrefix + "' makes subject codes such as '" + last +
                         "': a prefix may hold only letters, digits, '-' and '_', and the codes at most 32 "
                         "bytes (here the prefix at most " +
                         std::to_string(32 - static_cast<int>(last.size() - o.codePrefix.size())) + ")");
  }
}

SimulationSummary simulateSubjects(const StimulusSetInfo& set, Store& store, const SimulationOptions& o) {
  checkSimulationOptions(o);
  const std::vector<ItemInfo> items = itemClasses(set.protocol);
  SimulationSummary summary;
  for (int s = 0; s < o.subjects; ++s) {
    Session session(store, set.spec, simulatedSubjectCode(o.codePrefix, s), "simulated");
    // The observer's answers depend only on the seed and the trial, so a
    // resumed subject answers the remaining trials as it would have.
    const uint64_t observerSeed =
        detail::SplitMix64(o.seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(s)).next();
    SimulatedObserver observer(o.observer, items, set.conditionKinds, observerSeed);
    while (!session.done()) {
      const ScheduledTrial& t = session.current();
      Response r;
      r.answer = observer.answer(t.stimulus, static_cast<uint64_t>(t.index));
      r.rtFromEnd_ms = 600 + 40.0 * (t.index % 17);
      r.rtFromStart_ms = r.rtFromEnd_ms + 2500;
      r.clipStartUtc = r.clipEndUtc = utcNow();
      const bool right = r.answer == t.stimulus.item;
      session.answer(std::move(r));
      ++summary.answered;
      summary.correct += right;
      if (o.progress) o.progress(s, session.position(), session.total());
    }
    session.close();
    ++summary.subjects;
  }
  return summary;
}

}  // namespace fala::experiment
