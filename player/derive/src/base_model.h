// The groups and rules of the base viseme model (its TOML read once more, after
// VisemeModel::load has validated it): what a derived model keeps unchanged.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace fala::derive {

struct BaseException {
  std::string viseme, left, right;
};

struct BaseGroup {
  std::string name;
  std::string kind;
  std::vector<std::string> phones;
  std::string viseme;                           ///< context-independent groups
  std::map<std::string, std::string> contexts;  ///< Table I key → viseme
  std::string contextClass;                     ///< vocalic groups
  std::vector<BaseException> exceptions;        ///< vocalic groups
};

struct BaseModel {
  std::string name;
  std::filesystem::path path;
  double restLipGap_mm = 0;
  std::vector<BaseGroup> groups;  ///< in file order
  std::vector<std::string> neverStressed;
  std::string isolatedContext;
  std::vector<std::pair<std::string, std::string>> fixedRightContext;
};

BaseModel readBaseModel(const std::filesystem::path& path);

}  // namespace fala::derive
