// `fala head export -o head.glb [--format glb|gltf]`: writes the generated
// default head (docs/default-head.md) with its landmarks as glTF 2.0.
// `fala head info <file> [--landmarks file]`: parts, triangle counts, bounds
// and landmarks of any glTF head, as the rig will see it.
#include <cstdio>
#include <map>

#include "fala/core/error.h"
#include "fala/face/default_head.h"
#include "fala/face/gltf_export.h"
#include "fala/face/landmarks_io.h"
#include "fala/render/camera.h"

#include "commands/registry.h"

namespace fala::cli {
namespace {

struct ExportOptions {
  std::string out = "head.glb";
  std::string format;  // empty = by extension
};

struct InfoOptions {
  std::string file;
  std::string landmarks;
};

void runExport(const ExportOptions& o) {
  const std::map<std::string, face::GltfFormat> formats{{"glb", face::GltfFormat::Binary},
                                                        {"gltf", face::GltfFormat::Embedded}};
  face::GltfFormat format = face::GltfFormat::ByExtension;
  if (!o.format.empty()) format = formats.at(o.format);  // CLI11 has checked the choice
  const face::DefaultHead head = face::makeDefaultHead();
  face::writeGltf(head.mesh, head.landmarks, o.out, format);
  std::printf("fala head export: %s (%zu parts, %zu triangles, millimetres)\n", o.out.c_str(),
              head.mesh.parts.size(), head.mesh.triangleCount());
}

void runInfo(const InfoOptions& o) {
  std::optional<std::filesystem::path> landmarks;
  if (!o.landmarks.empty()) landmarks = o.landmarks;
  const std::string text = face::describeHead(o.file, landmarks);
  std::fwrite(text.data(), 1, text.size(), stdout);
  // The mouth's size through each camera preset (docs/render.md "Camera presets").
  try {
    const face::LoadedHead head = face::loadHead(o.file, landmarks);
    std::printf("mouth width at 640x480 (px):");
    for (auto preset : {render::CameraPreset::FullFace, render::CameraPreset::LowerFace,
                        render::CameraPreset::ThreeQuarter})
      std::printf(" %s %.0f", render::cameraPresetName(preset),
                  render::mouthWidthPixels(render::framePreset(head.landmarks, 640.0f / 480.0f, preset),
                                           head.landmarks, 640, 480));
    std::printf("\n");
  } catch (const InputError&) {
    // describeHead already said why the landmarks are not usable
  }
}

void setup(CLI::App& app) {
  CLI::App* head = app.add_subcommand("head", "The default head and glTF heads");
  head->require_subcommand(1);

  auto e = std::make_shared<ExportOptions>();
  CLI::App* exp =
      head->add_subcommand("export", "Write the generated default head (with landmarks) as glTF 2.0");
  exp->add_option("-o,--out", e->out, "Output file (.glb binary or .gltf with embedded buffers)")
      ->capture_default_str();
  exp->add_option("--format", e->format, "glb or gltf (default: by the output's extension)")
      ->check(CLI::IsMember({"glb", "gltf"}));
  exp->callback([e] { runExport(*e); });

  auto i = std::make_shared<InfoOptions>();
  CLI::App* info = head->add_subcommand("info", "Print a glTF head's parts, triangle counts and landmarks");
  info->add_option("file", i->file, "A .glb or .gltf head")->required()->check(CLI::ExistingFile);
  info->add_option("--landmarks", i->landmarks, "Landmarks JSON (default: sidecar or the file's extras)")
      ->check(CLI::ExistingFile);
  info->callback([i] { runInfo(*i); });
}

}  // namespace
FALA_COMMAND(setup);
}  // namespace fala::cli
