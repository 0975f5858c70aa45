// Visemes: articulatory targets of the four fiducial points and the rules that
// pick a context-dependent viseme for each phone (paper §IV, Tables I–II).
//
// All numbers and rules live in data files (data/visemes/*.toml), never in code.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "fala/phonetics/phone.h"

namespace fala::visemes {

/// Fiducial points, in the order of the paper (§III, Fig. 2).
enum Fiducial : int { P1 = 0, P2 = 1, P3 = 2, P4 = 3 };
inline constexpr int kFiducialCount = 4;

/// Tongue parameters (after Baldi's: Cohen, Beskow & Massaro 1998): tip
/// height and advancement, body (dorsum) height and advancement, mm, up and
/// forward positive.
enum TongueParameter : int {
  kTongueTipUp = 0,
  kTongueTipForward = 1,
  kTongueBodyUp = 2,
  kTongueBodyForward = 3
};

/// A 12-D posture: P1 upper-lip middle, P2 left mouth corner, P3 lower-lip
/// middle, P4 chin tip; each (x, y, z) in millimetres as a displacement from
/// the rest posture, head frame: x lateral (speaker's left +), y up, z forward.
struct Posture {
  std::array<glm::dvec3, kFiducialCount> p{};
  /// The tongue (not part of the paper's 12-D posture; docs/face.md "Tongue"):
  /// kTongue* displacements in mm from the rest tongue, in the mandible's frame
  /// (they add to the jaw's motion). Zero unless a trajectory fills them in.
  std::array<double, 4> tongue{};

  /// The 12 numbers P1x,P1y,P1z,…,P4z.
  std::array<double, 12> flat() const;
  static Posture fromFlat(const std::array<double, 12>& v);
};

/// One viseme of a model.
struct Viseme {
  std::string name;                 ///< e.g. "p1", "ʃ2", "i1", "rest"
  std::string kind;                 ///< "consonantal", "vocalic" or "rest"
  std::vector<std::string> phones;  ///< IPA of the homophene group it serves
  Posture target;                   ///< articulatory target
  double instant = 0.5;             ///< target time as a fraction of the segment (may be < 0)
  /// Target instant of each fiducial point P1..P4 (§IV finds each point's own
  /// zero-velocity instant); all equal to `instant` unless the file says `instants`.
  std::array<double, kFiducialCount> instants{0.5, 0.5, 0.5, 0.5};
  /// A constriction the viseme makes by contact, held through its segment by the
  /// physiological timing (docs/trajectories.md): Bilabial (lips touch, [p b m]),
  /// Labiodental (lower lip at the upper incisors, [f v]); None otherwise.
  enum class Contact { None, Bilabial, Labiodental };
  Contact contact = Contact::None;
  bool provisional = true;  ///< true until measured values replace it
  std::string note;         ///< provenance of the numbers
  /// For a context-independent viseme: the context-dependent visemes (of
  /// the cdv model) it averages, with their weights. Empty otherwise.
  std::vector<std::pair<std::string, double>> derivedFrom;
};

struct VisemeSegment;

/// "none", "bilabial" or "labiodental".
std::string_view contactName(Viseme::Contact contact);

/// A viseme set with its context rules, loaded from a TOML data file.
class VisemeModel {
 public:
  /// Loads a model file; InputError (file:line:key) on any problem.
  static VisemeModel load(const std::filesystem::path& path);
  /// load() of a model file's text already in memory; `path` names it in messages.
  static VisemeModel parse(std::string_view text, const std::filesystem::path& path);
  /// A bundled model by name: "cdv" (context-dependent, default) or "civ"
  /// (context-independent baseline), from data/visemes/<name>.toml.
  static VisemeModel builtin(std::string_view name);

  const std::string& name() const;
  const std::string& title() const;
  /// The file it was loaded from.
  const std::filesystem::path& path() const;
  const std::vector<Viseme>& visemes() const;
  /// The viseme called `name`; throws fala::Error when the model lacks it.
  const Viseme& viseme(std::string_view name) const;

  /// The viseme for phones[i] in its context, and the rule that chose it.
  struct Choice {
    std::string viseme;
    std::string rule;     ///< human-readable reason, e.g. "context [a_ɐ] in Table I"
    std::string context;  ///< Table I context key used ("#_a", "a_ɐ" …); empty for vowels, rest
  };
  /// Throws InputError (line = phones[i].sourceLine, key = the phone) when the
  /// model has no viseme for the phone.
  Choice choose(const std::vector<phonetics::Phone>& phones, size_t i) const;

  /// Every phone (IPA, and phonetics::kPause) the model maps to a viseme.
  std::vector<std::string> phones() const;
  /// The homophene group of a phone ("p", "ʃ", "i" …); empty when unknown.
  std::string groupOf(std::string_view phone) const;

  /// Vertical gap between the lips at rest, mm (0 for the closed-mouth rest).
  double restLipGap_mm() const;
  /// Lip aperture of a posture: restLipGap_mm() + P1y − P3y, mm. The lips
  /// touch when it is 0 ("P1 meets P3"); [p b m] targets have exactly 0.
  double lipAperture_mm(const Posture& posture) const;

  struct Impl;
  explicit VisemeModel(std::shared_ptr<const Impl> impl);

 private:
  friend std::vector<VisemeSegment> assignVisemes(const phonetics::Transcription&, const VisemeModel&);
  std::shared_ptr<const Impl> impl_;
};

/// One phone with its viseme, timed.
struct VisemeSegment {
  size_t phoneIndex = 0;
  std::string phone;   ///< IPA, or phonetics::kPause
  std::string viseme;  ///< viseme name
  std::string rule;    ///< why this viseme
  double start_s = 0;
  double end_s = 0;
  double target_s = 0;  ///< start_s + instant × duration
  /// start_s + instants[p] × duration for each fiducial point P1..P4.
  std::array<double, kFiducialCount> pointTarget_s{};
  Viseme::Contact contact = Viseme::Contact::None;
  Posture target;
};
using VisemeTrack = std::vector<VisemeSegment>;

/// Maps every phone of a transcription to its viseme and target instant.
/// Throws InputError naming transcription.sourceFile, the line and the phone
/// when a phone has no viseme.
VisemeTrack assignVisemes(const phonetics::Transcription& transcription, const VisemeModel& model);

}  // namespace fala::visemes
