// Raw intervals → the phone sequence of a Transcription: validation, label
// resolution, gap filling with pauses and pause merging (rules in
// docs/phonetics.md, "Rules common to all readers").
#include <cmath>
#include <cstdio>

#include "fala/core/error.h"
#include "fala/core/text.h"

#include "reader_common.h"

namespace fala::phonetics::detail {
namespace {

// Boundaries closer than this are the same instant (1 ns; far below any
// audio sample period), so rounding in seconds-based files is not a gap.
constexpr double kBoundaryTolerance_s = 1e-9;

std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", t);
  return buf;
}

void validateInterval(const RawInterval& iv, const RawInterval* previous, const std::string& name) {
  const SourceLocation where{name, iv.line};
  if (iv.start_s > iv.end_s)
    throw InputError(where, "interval \"" + text::excerpt(iv.label) + "\" starts at " + seconds(iv.start_s) +
                                " s after it ends (" + seconds(iv.end_s) + " s): expected start < end");
  if (iv.start_s == iv.end_s)
    throw InputError(where, "zero-length interval \"" + text::excerpt(iv.label) + "\" at " +
                                seconds(iv.start_s) + " s: expected a positive duration");
  if (!previous) return;
  if (iv.start_s < previous->start_s)
    throw InputError(where, "intervals are not sorted: this one starts at " + seconds(iv.start_s) +
                                " s, before the previous one (line " + std::to_string(previous->line) + ", " +
                                seconds(previous->start_s) + " s)");
  if (iv.start_s < previous->end_s - kBoundaryTolerance_s)
    throw InputError(where, "interval starting at " + seconds(iv.start_s) +
                                " s overlaps the previous one (line " + std::to_string(previous->line) +
                                ", ending at " + seconds(previous->end_s) + " s)");
}

void appendPhone(std::vector<Phone>& out, Phone p) {
  if (!out.empty() && p.isPause() && out.back().isPause()) {
    out.back().end_s = p.end_s;  // consecutive pauses are one pause
    return;
  }
  out.push_back(std::move(p));
}

void appendPause(std::vector<Phone>& out, double start_s, double end_s, int line) {
  if (end_s - start_s > kBoundaryTolerance_s) appendPhone(out, Phone{kPause, start_s, end_s, false, line});
}

// One interval → phones. Multi-phone labels share the interval equally;
// absorbed labels (espeak "@-") extend the previous phone, or the next one
// when they come first (PendingStart).
struct PendingStart {
  bool active = false;
  double start_s = 0;
  double valueOr(double v) const { return active ? start_s : v; }
};

void resolveInterval(const RawInterval& iv, const std::string& name, AliasScheme scheme,
                     std::vector<Phone>& out, PendingStart& pending) {
  const Inventory& inv = Inventory::brazilianPortuguese();
  const double start_s = pending.valueOr(iv.start_s);
  if (inv.isPauseLabel(iv.label)) {
    pending.active = false;
    appendPhone(out, Phone{kPause, start_s, iv.end_s, false, iv.line});
    return;
  }
  const auto phones = inv.expandOrThrow(iv.label, {name, iv.line}, scheme);
  if (phones.empty()) {
    if (!out.empty() && !out.back().isPause() && out.back().end_s >= iv.start_s - kBoundaryTolerance_s)
      out.back().end_s = iv.end_s;
    else
      pending = {true, start_s};
    return;
  }
  pending.active = false;
  const bool stressed = Inventory::strip(iv.label).primaryStress;
  const double step_s = (iv.end_s - start_s) / static_cast<double>(phones.size());
  for (size_t k = 0; k < phones.size(); ++k) {
    const double a = start_s + step_s * static_cast<double>(k);
    const double b = k + 1 == phones.size() ? iv.end_s : start_s + step_s * static_cast<double>(k + 1);
    appendPhone(out, Phone{phones[k]->ipa, a, b, stressed && k == 0, iv.line});
  }
}

}  // namespace

std::vector<Phone> assemblePhones(const RawTier& tier, const std::string& name, AliasScheme scheme) {
  if (tier.intervals.empty()) throw InputError({name, 0}, "no phones: expected at least one timed phone");
  std::vector<Phone> out;
  PendingStart pending;
  const RawInterval* previous = nullptr;
  if (tier.xmin_s && tier.intervals.front().start_s > *tier.xmin_s)
    appendPause(out, *tier.xmin_s, tier.intervals.front().start_s, tier.intervals.front().line);
  for (const RawInterval& iv : tier.intervals) {
    validateInterval(iv, previous, name);
    if (previous && iv.start_s > previous->end_s + kBoundaryTolerance_s) {
      // Gap → pause; an absorbed label waiting for a phone before the gap becomes part of it
      // (fuzz regression lab_absorbed_label_before_gap: the next phone took its start across the pause).
      appendPause(out, pending.valueOr(previous->end_s), iv.start_s, iv.line);
      pending.active = false;
    }
    RawInterval snapped = iv;
    if (previous && !out.empty() && std::abs(iv.start_s - previous->end_s) <= kBoundaryTolerance_s)
      snapped.start_s = out.back().end_s;
    resolveInterval(snapped, name, scheme, out, pending);
    previous = &iv;
  }
  if (pending.active)
    appendPause(out, pending.start_s, tier.intervals.back().end_s, tier.intervals.back().line);
  if (out.empty())
    throw InputError({name, tier.intervals.front().line}, "no phones: every label is a modifier");
  if (tier.xmax_s && *tier.xmax_s > out.back().end_s)
    appendPause(out, out.back().end_s, *tier.xmax_s, tier.intervals.back().line);
  return out;
}

std::vector<Word> assembleWords(const RawTier& tier, const std::string& name) {
  std::vector<Word> out;
  const RawInterval* previous = nullptr;
  const Inventory& inv = Inventory::brazilianPortuguese();
  for (const RawInterval& iv : tier.intervals) {
    validateInterval(iv, previous, name);
    previous = &iv;
    const std::string_view text = text::trim(iv.label);
    if (text.empty() || inv.isPauseLabel(text)) continue;
    out.push_back(Word{std::string(text), iv.start_s, iv.end_s});
  }
  return out;
}

}  // namespace fala::phonetics::detail
