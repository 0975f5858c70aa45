// Reads data/articulation/limits.toml (format in the file itself and in
// docs/trajectories.md) with fala's one strict TOML reader
// (core/include/fala/core/toml_reader.h): every problem is an InputError
// naming file:line:col: key, unknown keys included.
#include "fala/motion/articulation_limits.h"

#include <string>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/core/toml_reader.h"

namespace fala::motion {

ArticulationLimits ArticulationLimits::load(const std::filesystem::path& path) {
  const std::string file = path.string();
  const toml::table doc = parseToml(readFile(path), file);
  TomlTableReader root(doc, file, "");
  root.requiredChoice("format", {"fala-articulation-limits"});
  if (root.requiredInteger("format_version") != 1)
    root.fail("format_version", "expected 1 (the only version this fala reads)");
  root.optionalTable("sources");  // free-form references
  ArticulationLimits l;
  l.source = file;
  TomlTableReader speed(root.requiredTable("speed_mm_s"), file, "speed_mm_s");
  for (int p = 0; p < visemes::kFiducialCount; ++p)
    l.maxSpeed_mm_s[static_cast<size_t>(p)] = speed.requiredNumber("P" + std::to_string(p + 1), 1, 5000);
  l.maxApertureSpeed_mm_s = speed.requiredNumber("aperture", 1, 5000);
  speed.rejectUnknownKeys();
  TomlTableReader contact(root.requiredTable("contact"), file, "contact");
  l.bilabialOverlap_mm = contact.requiredNumber("bilabial_overlap_mm", 0, 10);
  l.contactOnsetOffset_s = contact.requiredNumber("onset_offset_s", -0.05, 0.05);
  l.contactReleaseOffset_s = contact.requiredNumber("release_offset_s", -0.05, 0.05);
  contact.rejectUnknownKeys();
  root.rejectUnknownKeys();
  return l;
}

const ArticulationLimits& ArticulationLimits::builtin() {
  static const ArticulationLimits limits = load(findDataFile("articulation/limits.toml"));
  return limits;
}

}  // namespace fala::motion
