// Internal entry points of the context rules (context_rules.cpp).
#pragma once

#include <string>
#include <vector>

#include "model_impl.h"

namespace fala::visemes {

/// True when any phone carries a stress mark; otherwise stress is judged by
/// vowel quality (rules.never_stressed).
bool hasStressMarks(const std::vector<phonetics::Phone>& phones);

/// The viseme of phones[i]; InputError at sourceFile:line naming the phone
/// when the model has none.
VisemeModel::Choice chooseViseme(const VisemeModel::Impl& m, const std::vector<phonetics::Phone>& phones,
                                 size_t i, bool marks, const std::string& sourceFile);

}  // namespace fala::visemes
