// derive.json: everything the derivation measured and decided (docs/derive.md "Report").
#include <cmath>

#include <nlohmann/json.hpp>

#include "fala/core/version.h"
#include "fala/derive/derive.h"

namespace fala::derive {
namespace {

nlohmann::json vec(const glm::dvec3& v) {
  return {v.x, v.y, v.z};
}

nlohmann::json flat(const visemes::Posture& p) {
  const auto f = p.flat();
  return std::vector<double>(f.begin(), f.end());
}

}  // namespace

std::string reportJson(const DeriveResult& r) {
  using nlohmann::json;
  json j;
  j["format"] = "fala-derive-report";
  j["fala"] = versionString();
  j["base_model"] = r.baseModelName;
  j["options"] = {{"restarts", r.options.restarts},
                  {"k_min", r.options.kMin},
                  {"k_max", r.options.kMax},
                  {"seed", r.options.seed},
                  {"one_cluster_mm", r.options.oneCluster_mm},
                  {"smoothing_s", r.options.smoothing_s},
                  {"max_interpolated_gap_s", r.options.tracks.maxInterpolatedGap_s}};
  j["recordings"] = json::array();
  for (const auto& rec : r.recordings) {
    json g = json::array();
    for (const auto& gap : rec.tracks.gaps)
      g.push_back({{"point", gap.what},
                   {"start_s", gap.start_s},
                   {"duration_s", gap.duration_s},
                   {"handled", gap.interpolated ? "interpolated" : "excluded"}});
    json rest = json::array();
    for (const auto& p : rec.restPosition) rest.push_back(vec(p));
    j["recordings"].push_back({{"tracks", rec.tracksFile.string()},
                               {"transcription", rec.transcriptionFile.string()},
                               {"format", rec.tracks.format},
                               {"rate_hz", rec.tracks.rate_hz},
                               {"samples", rec.tracks.size()},
                               {"reference_markers", rec.tracks.referenceMarkers},
                               {"head_motion", rec.tracks.headMotionMethod},
                               {"max_head_rotation_deg", rec.tracks.maxHeadRotation_deg},
                               {"max_head_translation_mm", rec.tracks.maxHeadTranslation_mm},
                               {"rest_s", {rec.rest0_s, rec.rest1_s}},
                               {"rest_position_mm", rest},
                               {"tokens", rec.tokens},
                               {"tokens_used", rec.used},
                               {"gaps", g}});
  }
  j["tokens"] = json::array();
  for (const auto& t : r.tokens) {
    json x = {{"recording", t.recording}, {"phone_index", t.phoneIndex}, {"phone", t.phone},
              {"group", t.group},         {"context", t.context},        {"start_s", t.start_s},
              {"end_s", t.end_s}};
    if (t.excluded.empty()) {
      x["target_mm"] = flat(t.target);
      x["instant_s"] = t.instant_s;
      x["instant"] = t.instantNorm;
      json d = json::array();
      for (const auto& v : t.direction) d.push_back(vec(v));
      x["direction"] = d;
    } else {
      x["excluded"] = t.excluded;
    }
    j["tokens"].push_back(x);
  }
  j["groups"] = json::array();
  for (const auto& g : r.groups) {
    json ctx = json::array();
    for (const auto& c : g.contexts)
      ctx.push_back({{"context", c.context},
                     {"count", c.count},
                     {"mean_mm", flat(c.mean)},
                     {"spread_mm", c.spread_mm},
                     {"instant", c.instant},
                     {"instant_spread", c.instantSpread}});
    json perK = json::array();
    for (const auto& k : g.search.perK)
      perK.push_back({{"k", k.k}, {"davies_bouldin", k.bestDaviesBouldin}, {"sse", k.sse}});
    json vis = json::array();
    for (const auto& v : g.visemes)
      vis.push_back({{"name", v.name},
                     {"contexts", v.contexts},
                     {"tokens", v.tokens},
                     {"target_mm", flat(v.target)},
                     {"instants", v.instants},
                     {"matches_base_viseme", v.matchedPaperViseme}});
    j["groups"].push_back({{"group", g.group},
                           {"kind", g.kind},
                           {"contexts", ctx},
                           {"k", g.search.chosen.k},
                           {"rule", g.search.rule},
                           {"per_k", perK},
                           {"visemes", vis},
                           {"context_viseme", g.contextViseme},
                           {"filled_contexts", g.filled},
                           {"notes", g.notes}});
  }
  j["tmj"] = {{"ok", r.tmj.ok},
              {"centre_from_p4_mm", vec(r.tmj.centreFromP4_mm)},
              {"radius_mm", r.tmj.radius_mm},
              {"residual_rms_mm", r.tmj.residualRms_mm},
              {"frames", r.tmj.frames}};
  if (!r.recordings.empty() && r.tmj.ok) {  // θ(t) and translation of the first recording (Figs. 6, 8)
    const auto& rec = r.recordings.front();
    json th = json::array(), ty = json::array(), tz = json::array(), ts = json::array();
    for (size_t k = 0; k < rec.tracks.size(); ++k) {
      const auto& p4 = rec.tracks.points[k][3];
      if (std::isnan(p4.x)) continue;
      const TmjPoseMm pose = tmjPose(r.tmj, p4 - rec.restPosition[3]);
      ts.push_back(rec.tracks.time(k));
      th.push_back(pose.deltaTheta_rad);
      ty.push_back(pose.ty_mm);
      tz.push_back(pose.tz_mm);
    }
    j["tmj"]["first_recording"] = {{"t_s", ts}, {"delta_theta_rad", th}, {"t_y_mm", ty}, {"t_z_mm", tz}};
  }
  return j.dump(1) + "\n";
}

}  // namespace fala::derive
