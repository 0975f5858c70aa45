#include "fala/stimuli/set_check.h"

#include <exception>
#include <map>
#include <set>
#include <tuple>

#include <nlohmann/json.hpp>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/core/text.h"
#include "fala/stimuli/manifest.h"

namespace fala::stimuli {
namespace fs = std::filesystem;
using nlohmann::json;

bool staysInside(const fs::path& dir, std::string_view relative) {
  if (relative.empty() || relative.find('\0') != std::string_view::npos) return false;
  const fs::path p(relative);
  if (p.is_absolute() || p.has_root_name() || p.has_root_directory()) return false;
  for (const fs::path& part : p)
    if (part == "..") return false;
  // A symbolic link inside the folder may still lead out of it.
  std::error_code ec;
  const fs::path base = fs::weakly_canonical(dir, ec);
  if (ec) return true;  // the folder itself cannot be resolved: the lexical check stands
  const fs::path target = fs::weakly_canonical(dir / p, ec);
  if (ec) return true;
  auto b = base.begin(), t = target.begin();
  for (; b != base.end(); ++b, ++t)
    if (t == target.end() || *b != *t) return false;
  return true;
}

namespace {

constexpr const char* kPathKeys[] = {"file", "clean_speech", "master"};

struct Checker {
  const fs::path& dir;
  SetFolderCheck& out;
  void fail(const std::string& what) { out.problems.push_back(what); }

  void selfHash(const json& m, std::string_view text) {
    if (!m.contains("manifest_sha256") || !m["manifest_sha256"].is_string()) {
      fail(
          "manifest.json: no manifest_sha256 (its own hash): not a manifest written by this fala; rebuild "
          "the set");
      return;
    }
    if (m["manifest_sha256"].get<std::string>() != manifestContentHash(text))
      fail("manifest.json: edited since the build (its content no longer matches its manifest_sha256)");
  }

  void protocolFile(const json& m) {
    const fs::path path = dir / "protocol.toml";
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
      fail("protocol.toml: missing (the set's copy of its protocol; sessions read it)");
      return;
    }
    try {
      out.protocol = loadProtocol(path);
    } catch (const InputError& e) {
      fail(std::string("protocol.toml: cannot be read: ") + e.what());
      return;
    }
    const auto field = m.find("protocol_sha256");
    const std::string recorded = field != m.end() && field->is_string() ? field->get<std::string>() : "";
    if (recorded != out.protocol->hash)
      fail("protocol.toml: edited since the build (SHA-256 " + out.protocol->hash.substr(0, 12) +
           ", the manifest's protocol_sha256 " + text::excerpt(recorded, 12) + ")");
  }

  void paths(const json& row, const std::string& where) {
    for (const char* key : kPathKeys) {
      if (!row.contains(key) || row[key].is_null()) continue;
      if (!row[key].is_string()) {
        fail(where + "." + key + ": expected a path (string)");
        continue;
      }
      const std::string path = row[key].get<std::string>();
      if (!staysInside(dir, path))
        fail(where + "." + key + ": \"" + text::excerpt(path) +
             "\" leads outside the set's folder (expected a relative path inside it)");
    }
  }

  // Entries against the protocol: its items × SNRs × conditions, each once.
  void entries(const json& files) {
    const bool adaptive = out.protocol && out.protocol->procedure.adaptive();
    std::map<std::string, size_t> fileAt;  // file → first entry index
    std::map<std::tuple<std::string, std::string, std::string>, size_t> seen;
    for (size_t i = 0; i < files.size(); ++i) {
      const json& row = files[i];
      const std::string where = "manifest.json: files[" + std::to_string(i) + "]";
      if (!row.is_object()) {
        fail(where + ": expected an object");
        continue;
      }
      paths(row, where);
      const bool typed = row.contains("file") && row["file"].is_string() && row.contains("item") &&
                         row["item"].is_string() && row.contains("condition") &&
                         row["condition"].is_string() && row.contains("target_snr_db") &&
                         (row["target_snr_db"].is_number() || (adaptive && row["target_snr_db"].is_null()));
      if (!typed) {
        fail(where + ": expected file, item, condition (strings) and target_snr_db (number" +
             (adaptive ? std::string(", null for an adaptive set's clean clips") : std::string()) + ")");
        continue;
      }
      const std::string file = row["file"].get<std::string>();
      if (auto [it, fresh] = fileAt.emplace(file, i); !fresh)
        fail(where + ": \"" + text::excerpt(file) + "\" is listed twice (also files[" +
             std::to_string(it->second) + "]): a subject would get it twice");
      if (!out.protocol) continue;
      const Protocol& p = *out.protocol;
      const std::string item = row["item"].get<std::string>(), cond = row["condition"].get<std::string>();
      const double snr = adaptive ? 0.0 : row["target_snr_db"].get<double>();
      bool known = true;
      if (!p.findItem(item)) {
        fail(where + ": item \"" + text::excerpt(item) + "\" is not in protocol.toml");
        known = false;
      }
      if (!p.findCondition(cond)) {
        fail(where + ": condition \"" + text::excerpt(cond) + "\" is not in protocol.toml");
        known = false;
      }
      bool snrKnown = adaptive;  // an adaptive set has one clean clip per item × condition
      for (double s : p.noise.snrs_db) snrKnown = snrKnown || s == snr;
      if (!snrKnown) {
        fail(where + ": target_snr_db " + snrLabel(snr) + " dB is not one of protocol.toml's snrs_db");
        known = false;
      }
      if (!known) continue;
      if (auto [it, fresh] = seen.emplace(std::make_tuple(item, snrLabel(snr), cond), i); !fresh)
        fail(where + ": item " + item + ", SNR " + snrLabel(snr) + " dB, condition " + cond +
             " is listed twice (also files[" + std::to_string(it->second) + "])");
    }
    if (!out.protocol) return;
    const Protocol& p = *out.protocol;
    size_t missing = 0;
    std::string first;
    const std::vector<double> snrs = adaptive ? std::vector<double>{0.0} : p.noise.snrs_db;
    for (const Item& item : p.items)
      for (double snr : snrs)
        for (const Condition& c : p.conditions)
          if (!seen.count(std::make_tuple(item.id, snrLabel(snr), c.id)) && missing++ == 0)
            first = "item " + item.id + ", SNR " + snrLabel(snr) + " dB, condition " + c.id;
    if (missing > 0)
      fail("manifest.json: " + std::to_string(missing) +
           " stimulus(es) of protocol.toml have no entry (first: " + first + ")");
  }
};

}  // namespace

SetFolderCheck checkSetFolder(const fs::path& dir, std::string_view manifestText) {
  SetFolderCheck out;
  Checker c{dir, out};
  json m;
  try {
    m = json::parse(manifestText);
  } catch (const json::exception& e) {
    c.fail(std::string("manifest.json: not valid JSON: ") + e.what());
    return out;
  }
  if (!m.is_object()) {
    c.fail("manifest.json: expected a JSON object (a fala manifest)");
    return out;
  }
  c.selfHash(m, manifestText);
  c.protocolFile(m);
  if (!m.contains("files") || !m["files"].is_array()) {
    c.fail("manifest.json: files: expected an array of stimulus files");
    return out;
  }
  c.entries(m["files"]);
  return out;
}

}  // namespace fala::stimuli
