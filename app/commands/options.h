// Option helpers shared by several subcommands.
#pragma once

#include <string>

#include "fala/visemes/viseme.h"

namespace fala::cli {

/// A frame rate from "30", "29.97" or "30000/1001"; InputError naming the
/// option otherwise.
double parseFps(const std::string& text, const std::string& option = "--fps");

/// A viseme model by name ("cdv", "civ") or by path to a model file (*.toml).
visemes::VisemeModel loadModel(const std::string& nameOrPath);

}  // namespace fala::cli
