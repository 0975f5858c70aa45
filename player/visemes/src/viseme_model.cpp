// VisemeModel: loading by path or bundled name, accessors, and the timed
// viseme track of a transcription (target_s = start_s + instant × duration).
#include <algorithm>
#include <string>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/visemes/viseme.h"

#include "context_rules.h"
#include "model_impl.h"

namespace fala::visemes {

const Group* VisemeModel::Impl::group(std::string_view phone) const {
  const auto it = groupOfPhone.find(phone);
  return it == groupOfPhone.end() ? nullptr : &groups[it->second];
}

VisemeModel::VisemeModel(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

VisemeModel VisemeModel::load(const std::filesystem::path& path) {
  return VisemeModel(loadModel(path));
}

VisemeModel VisemeModel::parse(std::string_view text, const std::filesystem::path& path) {
  return VisemeModel(parseModel(text, path));
}

VisemeModel VisemeModel::builtin(std::string_view name) {
  // A name not bundled is the caller's input error; a bundled model missing
  // from the installation is the environment's (findDataFile: SystemError).
  if (name != "cdv" && name != "civ")
    throw InputError({"", 0, "model"},
                     "unknown viseme model '" + std::string(name) + "'; expected cdv or civ");
  return load(findDataFile("visemes/" + std::string(name) + ".toml"));
}

const std::string& VisemeModel::name() const {
  return impl_->name;
}
const std::string& VisemeModel::title() const {
  return impl_->title;
}
const std::filesystem::path& VisemeModel::path() const {
  return impl_->path;
}
const std::vector<Viseme>& VisemeModel::visemes() const {
  return impl_->visemes;
}

const Viseme& VisemeModel::viseme(std::string_view name) const {
  const auto it = impl_->visemeIndex.find(name);
  if (it == impl_->visemeIndex.end())
    throw Error("viseme model '" + impl_->name + "' has no viseme '" + std::string(name) + "'");
  return impl_->visemes[it->second];
}

VisemeModel::Choice VisemeModel::choose(const std::vector<phonetics::Phone>& phones, size_t i) const {
  return chooseViseme(*impl_, phones, i, hasStressMarks(phones), "");
}

std::vector<std::string> VisemeModel::phones() const {
  std::vector<std::string> out;
  for (const auto& [p, g] : impl_->groupOfPhone) out.push_back(p);
  return out;
}

std::string VisemeModel::groupOf(std::string_view phone) const {
  const Group* g = impl_->group(phone);
  return g ? g->name : std::string();
}

double VisemeModel::restLipGap_mm() const {
  return impl_->restLipGap_mm;
}

double VisemeModel::lipAperture_mm(const Posture& posture) const {
  return impl_->restLipGap_mm + posture.p[P1].y - posture.p[P3].y;
}

VisemeTrack assignVisemes(const phonetics::Transcription& transcription, const VisemeModel& model) {
  const auto& phones = transcription.phones;
  const bool marks = hasStressMarks(phones);
  VisemeTrack track;
  track.reserve(phones.size());
  for (size_t i = 0; i < phones.size(); ++i) {
    const VisemeModel::Choice c = chooseViseme(*model.impl_, phones, i, marks, transcription.sourceFile);
    const Viseme& v = model.viseme(c.viseme);
    const phonetics::Phone& p = phones[i];
    VisemeSegment seg{i, p.ipa, c.viseme, c.rule, p.start_s, p.end_s, p.start_s + v.instant * p.duration_s()};
    for (int k = 0; k < kFiducialCount; ++k)
      seg.pointTarget_s[static_cast<size_t>(k)] =
          p.start_s + v.instants[static_cast<size_t>(k)] * p.duration_s();
    seg.contact = v.contact;
    seg.target = v.target;
    track.push_back(std::move(seg));
  }
  return track;
}

std::string_view contactName(Viseme::Contact contact) {
  switch (contact) {
    case Viseme::Contact::Bilabial:
      return "bilabial";
    case Viseme::Contact::Labiodental:
      return "labiodental";
    case Viseme::Contact::None:
      break;
  }
  return "none";
}

}  // namespace fala::visemes
