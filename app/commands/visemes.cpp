// `fala visemes <transcription>`: the viseme of every phone, as TSV.
#include <cstdio>

#include "fala/phonetics/transcription_io.h"
#include "fala/visemes/viseme.h"

#include "commands/options.h"
#include "commands/registry.h"
#include "commands/tables.h"

namespace fala::cli {
namespace {

struct Options {
  std::string transcription;
  std::string model = "cdv";
  std::string phoneTier;
  bool explain = false;
};

void run(const Options& o) {
  phonetics::ReadOptions read;
  read.phoneTier = o.phoneTier;
  const phonetics::Transcription t = phonetics::readTranscription(o.transcription, read);
  const visemes::VisemeModel model = loadModel(o.model);
  const std::string text = visemeTable(visemes::assignVisemes(t, model), o.explain);
  std::fwrite(text.data(), 1, text.size(), stdout);
}

void setup(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "visemes",
      "Print the context-dependent viseme of every phone of a timed transcription as TSV:\n"
      "start_s, end_s (the phone's interval, seconds), phone (IPA, 'sil' for pauses),\n"
      "viseme (its name in the model), target_s (when its articulatory target is reached).");
  cmd->add_option("transcription", o->transcription, "TextGrid, HTK/MFA .lab, or phone-duration text")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-m,--model", o->model, "Viseme model: cdv, civ, or a model file")->capture_default_str();
  cmd->add_option("--phone-tier", o->phoneTier,
                  "TextGrid tier with the phones (default: phones/phone/segments)");
  cmd->add_flag("--explain", o->explain, "Add a 'rule' column saying why each viseme was chosen");
  cmd->callback([o] { run(*o); });
}

}  // namespace
FALA_COMMAND(setup);
}  // namespace fala::cli
