// The derived model as a viseme model file (format: docs/visemes.md, as
// data/visemes/cdv.toml), loadable by VisemeModel::load and `--model <path>`.
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "fala/core/version.h"
#include "fala/derive/derive.h"

#include "base_model.h"

namespace fala::derive {
namespace {

std::string q(const std::string& s) {  // a TOML basic string
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string num(double v, int digits = 3) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, v == 0 ? 0.0 : v);  // no "-0.000"
  std::string s = b;
  if (s.find_first_not_of("-0.") == std::string::npos) return digits ? "0." + std::string(digits, '0') : "0";
  return s;
}

std::string list(const std::vector<std::string>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + q(v[i]);
  return s + "]";
}

std::string targetArray(const visemes::Posture& p) {
  std::string s = "[";
  const auto f = p.flat();
  for (size_t i = 0; i < f.size(); ++i) s += (i ? ", " : "") + num(f[i]);
  return s + "]";
}

std::string instantsArray(const std::array<double, 4>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i], 4);
  return s + "]";
}

void writeViseme(std::ostream& o, const std::string& name, const std::string& kind,
                 const visemes::Posture& target, double instant, const std::array<double, 4>& instants,
                 visemes::Viseme::Contact contact, bool provisional, const std::string& note) {
  o << "\n[[visemes]]\nname = " << q(name) << "\nkind = " << q(kind) << "\ntarget = " << targetArray(target)
    << "\ninstant = " << num(instant, 4) << "\ninstants = " << instantsArray(instants) << "\n";
  if (contact != visemes::Viseme::Contact::None)
    o << "contact = " << q(std::string(visemes::contactName(contact))) << "\n";
  o << "provisional = " << (provisional ? "true" : "false") << "\nnote = " << q(note) << "\n";
}

const GroupResult* resultOf(const DeriveResult& r, const std::string& group) {
  for (const auto& g : r.groups)
    if (g.group == group && !g.visemes.empty()) return &g;
  return nullptr;
}

std::string spreadNote(const GroupResult& g, const DerivedViseme& v) {
  double s2 = 0;
  int n = 0;
  for (const auto& c : g.contexts)
    if (std::find(v.contexts.begin(), v.contexts.end(), c.context) != v.contexts.end())
      for (double s : c.spread_mm) {
        s2 += s * s;
        ++n;
      }
  std::ostringstream o;
  o << "measured (fala derive, §IV): " << v.tokens << " tokens in " << v.contexts.size()
    << " context(s); token spread " << num(n ? std::sqrt(s2 / n) : 0.0, 2) << " mm RMS per coordinate";
  if (!v.matchedPaperViseme.empty())
    o << "; matches the contexts of the base viseme " << v.matchedPaperViseme;
  return o.str();
}

}  // namespace

std::string modelToml(const DeriveResult& r, const std::string& modelName) {
  const BaseModel bm = readBaseModel(r.baseModelPath);
  const visemes::VisemeModel base = visemes::VisemeModel::load(r.baseModelPath);
  std::ostringstream o;
  size_t used = 0;
  for (const auto& t : r.tokens) used += t.excluded.empty();
  o << "# fala viseme model \"" << modelName << "\": visemes derived from measured fiducial tracks by\n"
    << "# `fala derive` (fala " << versionString()
    << "; method: docs/derive.md, after §IV of De Martino & Violaro).\n"
    << "# Targets: P1 upper-lip middle, P2 LEFT mouth corner, P3 lower-lip middle, P4 chin tip;\n"
    << "# 12 numbers P1x..P4z in mm from the rest posture, head frame x lateral (speaker's left +),\n"
    << "# y up, z forward. instants: each point's target time as a fraction of the segment.\n"
    << "# Groups, contexts and rules are those of the base model '" << r.baseModelName << "'; measured\n"
    << "# visemes have provisional = false, visemes of groups without tokens are copied from the base.\n\n"
    << "format = \"fala-visemes\"\nformat_version = 1\nname = " << q(modelName) << "\ntitle = "
    << q("Visemes derived from measured motion (fala derive, " + std::to_string(r.recordings.size()) +
         " recordings, " + std::to_string(used) + " tokens)")
    << "\nrest_lip_gap_mm = " << num(bm.restLipGap_mm) << "\n\n[sources]\n"
    << "paper = "
    << q("De Martino, J. M., Violaro, F. The Development of a Brazilian Talking Head (§IV: targets, "
         "instants, K-means clusters with the Davies-Bouldin index)")
    << "\ndavies_bouldin1979 = "
    << q("Davies, D. L., Bouldin, D. W. (1979). A cluster separation measure. IEEE TPAMI 1(2), 224-227")
    << "\nbase_model = "
    << q(r.baseModelName + " (" + r.baseModelPath.filename().string() + "): groups, contexts and rules")
    << "\n\n# Provenance: what was measured and how the clusters were chosen.\n[sources.derived]\n"
    << "tool = " << q("fala derive " + versionString()) << "\nrecordings = [";
  for (size_t i = 0; i < r.recordings.size(); ++i)
    o << (i ? ", " : "") << q(r.recordings[i].tracksFile.filename().string());
  o << "]\ntokens = " << r.tokens.size() << "\ntokens_used = " << used
    << "\nrestarts = " << r.options.restarts
    << "\nk_range = " << q(std::to_string(r.options.kMin) + ":" + std::to_string(r.options.kMax))
    << "\nseed = " << r.options.seed << "\n";
  o << "# Per group: [K, smallest Davies-Bouldin index over the restarts] for every K tried, and the K "
       "chosen.\n"
    << "[sources.derived.davies_bouldin]\n";
  for (const auto& g : r.groups) {
    if (g.visemes.empty()) continue;
    o << q(g.group) << " = { chosen_k = " << g.search.chosen.k << ", per_k = [";
    for (size_t i = 0; i < g.search.perK.size(); ++i)
      o << (i ? ", " : "") << "[" << g.search.perK[i].k << ", " << num(g.search.perK[i].bestDaviesBouldin, 4)
        << "]";
    o << "] }\n";
  }
  o << "\n[rules]\nnever_stressed = " << list(bm.neverStressed)
    << "\nisolated_context = " << q(bm.isolatedContext) << "\n";
  if (!bm.fixedRightContext.empty()) {
    o << "[rules.fixed_right_context]\n";
    for (const auto& [p, c] : bm.fixedRightContext) o << q(p) << " = " << q(c) << "\n";
  }
  std::set<std::string> defined = {"rest"}, needed;
  for (const auto& g : r.groups)
    for (const auto& v : g.visemes) defined.insert(v.name);
  for (const BaseGroup& bg : bm.groups) {
    o << "\n[groups." << q(bg.name) << "]\nkind = " << q(bg.kind) << "\nphones = " << list(bg.phones) << "\n";
    if (bg.kind == "vocalic") o << "context_class = " << q(bg.contextClass) << "\n";
    const GroupResult* g = bg.kind == "rest" ? nullptr : resultOf(r, bg.name);
    if (bg.kind == "rest") {
      o << "viseme = \"rest\"\n";
    } else if (!g) {  // no tokens: as in the base model
      o << "# no tokens measured: as in the base model\n";
      if (!bg.viseme.empty()) {
        o << "viseme = " << q(bg.viseme) << "\n";
        needed.insert(bg.viseme);
      }
      if (!bg.contexts.empty()) {
        o << "[groups." << q(bg.name) << ".contexts]\n";
        for (const auto& [k, v] : bg.contexts) {
          o << q(k) << " = { viseme = " << q(v)
            << ", reading = \"reconstructed\", note = " << q("not measured: the base model's viseme")
            << " }\n";
          needed.insert(v);
        }
      }
      if (!bg.exceptions.empty()) {
        o << "exceptions = [\n";
        for (const auto& x : bg.exceptions) {
          o << "  { viseme = " << q(x.viseme) << ", left = " << q(x.left) << ", right = " << q(x.right)
            << " },\n";
          needed.insert(x.viseme);
        }
        o << "]\n";
      }
    } else if (bg.kind == "vocalic") {
      o << "viseme = " << q(g->visemes.front().name) << "\n";
      if (g->visemes.size() > 1) {
        o << "exceptions = [\n";
        for (size_t j = 1; j < g->visemes.size(); ++j)
          for (const auto& ctx : g->visemes[j].contexts) {
            const size_t bar = ctx.find('|');
            o << "  { viseme = " << q(g->visemes[j].name) << ", left = " << q(ctx.substr(0, bar))
              << ", right = " << q(ctx.substr(bar + 1)) << " },\n";
          }
        o << "]\n";
      }
    } else if (bg.contexts.empty()) {
      o << "viseme = " << q(g->visemes.front().name) << "\n";
    } else {
      o << "[groups." << q(bg.name) << ".contexts]\n";
      for (const auto& [ctx, bv] : bg.contexts) {
        const std::string v = g->contextViseme.at(ctx);
        const auto f = g->filled.find(ctx);
        int count = 0;
        for (const auto& c : g->contexts)
          if (c.context == ctx) count = c.count;
        if (f == g->filled.end())
          o << q(ctx) << " = { viseme = " << q(v)
            << ", reading = \"read\", note = " << q("measured: " + std::to_string(count) + " tokens")
            << " }\n";
        else
          o << q(ctx) << " = { viseme = " << q(v) << ", reading = \"reconstructed\", note = " << q(f->second)
            << " }\n";
      }
    }
  }
  o << "\n# ---------------------------------------------------------------------------\n# The visemes.\n";
  writeViseme(o, "rest", "rest", {}, 0.5, {0.5, 0.5, 0.5, 0.5}, visemes::Viseme::Contact::None, false,
              "the rest posture itself (the mean over each recording's rest interval): all displacements 0");
  for (const auto& g : r.groups)
    for (const auto& v : g.visemes)
      writeViseme(o, v.name, v.kind, v.target, v.instant, v.instants, v.contact, false, spreadNote(g, v));
  for (const auto& name : needed) {
    if (defined.count(name)) continue;
    const visemes::Viseme& b = base.viseme(name);
    writeViseme(o, b.name, b.kind, b.target, b.instant, b.instants, b.contact, b.provisional,
                "not measured, from the base model " + r.baseModelName + ": " + b.note);
    defined.insert(name);
  }
  return o.str();
}

std::string tmjJson(const DeriveResult& r) {
  nlohmann::json j;
  j["format"] = "fala-derive-tmj";
  j["ok"] = r.tmj.ok;
  j["tmj_centre_from_p4_mm"] = {r.tmj.centreFromP4_mm.x, r.tmj.centreFromP4_mm.y, r.tmj.centreFromP4_mm.z};
  j["radius_mm"] = r.tmj.radius_mm;
  j["residual_rms_mm"] = r.tmj.residualRms_mm;
  j["frames"] = r.tmj.frames;
  j["frame"] =
      "head frame at rest, mm: x speaker's left, y up, z forward; relative to the chin tip P4 at rest";
  j["head_sidecar"] =
      "a head's landmarks take it as tmj_centre = p4 + tmj_centre_from_p4_mm * units_per_mm (docs/derive.md)";
  return j.dump(2) + "\n";
}

}  // namespace fala::derive
