// Reading fiducial tracks: the fala track CSV and the OpenFace 2.x landmark CSV
// (docs/derive.md "Tracks"). Every problem is an InputError at file:line:column.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <string>
#include <string_view>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/derive/tracks.h"

namespace fala::derive {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

void splitCsv(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    cells.push_back(trim(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) return;
    start = comma + 1;
  }
}

/// A cell: a number, or missing (empty, NaN in any case).
bool parseCell(std::string_view s, double& v) {
  if (s.empty() || s == "NaN" || s == "nan" || s == "NAN" || s == "-nan" || s == "NA") {
    v = kMissing;
    return true;
  }
  if (s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(v);
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;  // column-major
  std::vector<int> lines;                    // source line of each row
};

Table readCsv(const std::filesystem::path& file) {
  const std::string text = readFile(file);
  Table t;
  std::vector<std::string_view> cells;
  size_t pos = 0;
  int line = 0;
  const std::string where = file.string();
  while (pos < text.size()) {
    size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    std::string_view row(text.data() + pos, nl - pos);
    pos = nl + 1;
    ++line;
    if (trim(row).empty() || trim(row).front() == '#') continue;
    splitCsv(row, cells);
    if (t.header.empty()) {
      for (auto c : cells) t.header.emplace_back(c);
      if (line == 1 && t.header[0].size() >= 3 && t.header[0].compare(0, 3, "\xEF\xBB\xBF") == 0)
        t.header[0].erase(0, 3);  // UTF-8 BOM
      t.columns.resize(t.header.size());
      continue;
    }
    if (cells.size() != t.header.size())
      throw InputError({where, line, ""}, "expected " + std::to_string(t.header.size()) +
                                              " comma-separated cells as in the header, got " +
                                              std::to_string(cells.size()));
    for (size_t c = 0; c < cells.size(); ++c) {
      double v;
      if (!parseCell(cells[c], v))
        throw InputError({where, line, t.header[c]},
                         "expected a number, an empty cell or NaN, got \"" + std::string(cells[c]) + "\"");
      t.columns[c].push_back(v);
    }
    t.lines.push_back(line);
  }
  if (t.header.empty()) throw InputError({where, 0, ""}, "empty file: expected a CSV header line");
  if (t.lines.size() < 3) throw InputError({where, 0, ""}, "expected at least 3 samples");
  return t;
}

int columnIndex(const Table& t, std::string_view name) {
  for (size_t i = 0; i < t.header.size(); ++i)
    if (t.header[i] == name) return static_cast<int>(i);
  return -1;
}

/// Constant rate from the time column; InputError at the first uneven interval.
double checkRate(const Table& t, int timeCol, const std::string& file, const TrackOptions& o) {
  const auto& ts = t.columns[timeCol];
  for (size_t k = 0; k < ts.size(); ++k)
    if (std::isnan(ts[k])) throw InputError({file, t.lines[k], t.header[timeCol]}, "missing time");
  const double step = (ts.back() - ts.front()) / static_cast<double>(ts.size() - 1);
  if (!(step > 0)) throw InputError({file, t.lines[1], t.header[timeCol]}, "expected increasing times");
  for (size_t k = 1; k < ts.size(); ++k) {
    const double d = ts[k] - ts[k - 1];
    if (std::abs(d - step) > o.rateTolerance * step)
      throw InputError({file, t.lines[k], t.header[timeCol]},
                       "unequal sampling: interval " + std::to_string(d * 1000) +
                           " ms where the file's mean is " + std::to_string(step * 1000) + " ms (" +
                           std::to_string(1 / step) + " Hz); expected a constant rate (resample first)");
  }
  return 1.0 / step;
}

Tracks readFalaCsv(const Table& t, const std::filesystem::path& file, const TrackOptions& o) {
  const std::string where = file.string();
  Tracks tr;
  tr.file = file;
  tr.format = "fala-tracks";
  const int timeCol = columnIndex(t, "t_s");
  std::vector<std::string> missing;
  if (timeCol < 0) missing.push_back("t_s");
  std::array<std::array<int, 3>, 4> pcol{};
  const char* axes = "xyz";
  for (int p = 0; p < 4; ++p)
    for (int a = 0; a < 3; ++a) {
      const std::string name = "P" + std::to_string(p + 1) + "_" + axes[a];
      pcol[p][a] = columnIndex(t, name);
      if (pcol[p][a] < 0) missing.push_back(name);
    }
  if (!missing.empty()) {
    std::string list;
    for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
    throw InputError(
        {where, 1, missing.front()},
        "missing column(s) " + list + "; expected t_s, P1_x … P4_z (mm), optionally R1_x … Rn_z");
  }
  // Reference markers R1..Rn, complete triples, numbered from 1 without holes.
  std::vector<std::array<int, 3>> rcol;
  std::map<int, std::array<int, 3>> found;
  for (size_t c = 0; c < t.header.size(); ++c) {
    const std::string& h = t.header[c];
    if (static_cast<int>(c) == timeCol) continue;
    bool isP = false;
    for (const auto& pc : pcol)
      for (int ci : pc) isP = isP || ci == static_cast<int>(c);
    if (isP) continue;
    const size_t us = h.find('_');
    if (h.size() >= 4 && h[0] == 'R' && us != std::string::npos && us + 2 == h.size() &&
        std::string_view("xyz").find(h.back()) != std::string_view::npos) {
      int n = 0;
      const auto r = std::from_chars(h.data() + 1, h.data() + us, n);
      if (r.ec == std::errc() && r.ptr == h.data() + us && n >= 1) {
        auto [it, fresh] = found.try_emplace(n, std::array<int, 3>{-1, -1, -1});
        it->second[h.back() - 'x'] = static_cast<int>(c);
        continue;
      }
    }
    throw InputError({where, 1, h}, "unknown column; expected t_s, P1_x … P4_z, R1_x … Rn_z");
  }
  int expect = 1;
  for (const auto& [n, cols] : found) {
    if (n != expect)
      throw InputError({where, 1, "R" + std::to_string(expect) + "_x"},
                       "reference markers must be numbered R1, R2, … without holes");
    for (int a = 0; a < 3; ++a)
      if (cols[a] < 0)
        throw InputError({where, 1, "R" + std::to_string(n) + "_" + axes[a]},
                         "missing column: each reference marker needs _x, _y and _z");
    rcol.push_back(cols);
    ++expect;
  }
  if (!rcol.empty() && rcol.size() < 3)
    throw InputError({where, 1, "R" + std::to_string(rcol.size()) + "_x"},
                     "fewer than 3 reference markers (" + std::to_string(rcol.size()) +
                         "): head motion needs at least 3 non-collinear markers rigid on the head");
  tr.rate_hz = checkRate(t, timeCol, where, o);
  tr.t0_s = t.columns[timeCol].front();
  tr.referenceMarkers = static_cast<int>(rcol.size());
  const size_t n = t.lines.size();
  tr.points.resize(n);
  if (!rcol.empty()) tr.markers.assign(n, std::vector<glm::dvec3>(rcol.size()));
  for (size_t k = 0; k < n; ++k) {
    for (int p = 0; p < 4; ++p) {
      glm::dvec3 v{t.columns[pcol[p][0]][k], t.columns[pcol[p][1]][k], t.columns[pcol[p][2]][k]};
      if (std::isnan(v.x) || std::isnan(v.y) || std::isnan(v.z)) v = glm::dvec3(kMissing);
      tr.points[k][p] = v;
    }
    for (size_t r = 0; r < rcol.size(); ++r) {
      glm::dvec3 v{t.columns[rcol[r][0]][k], t.columns[rcol[r][1]][k], t.columns[rcol[r][2]][k]};
      if (std::isnan(v.x) || std::isnan(v.y) || std::isnan(v.z)) v = glm::dvec3(kMissing);
      tr.markers[k][r] = v;
    }
  }
  return tr;
}

// OpenFace 2.x (Baltrušaitis et al. 2018) writes landmarks in the camera frame:
// x right in the image, y down, z away from the camera, in mm. Its head pose
// maps the face's own frame to the camera's: X_cam = R(pose_R) · X_face + pose_T.
Tracks readOpenFaceCsv(const Table& t, const std::filesystem::path& file, const TrackOptions& o) {
  const std::string where = file.string();
  Tracks tr;
  tr.file = file;
  tr.format = "openface";
  const int timeCol = columnIndex(t, "timestamp");
  std::vector<std::string> missing;
  if (timeCol < 0) missing.push_back("timestamp");
  std::array<std::array<int, 3>, 4> lcol{};
  for (int p = 0; p < 4; ++p)
    for (int a = 0; a < 3; ++a) {
      const std::string name = std::string(1, "XYZ"[a]) + "_" + std::to_string(kOpenFaceLandmark[p]);
      lcol[p][a] = columnIndex(t, name);
      if (lcol[p][a] < 0) missing.push_back(name);
    }
  std::array<int, 6> posecol{};
  const char* poseNames[6] = {"pose_Rx", "pose_Ry", "pose_Rz", "pose_Tx", "pose_Ty", "pose_Tz"};
  for (int i = 0; i < 6; ++i) {
    posecol[i] = columnIndex(t, poseNames[i]);
    if (posecol[i] < 0) missing.push_back(poseNames[i]);
  }
  if (!missing.empty()) {
    std::string list;
    for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
    throw InputError({where, 1, missing.front()},
                     "missing column(s) " + list +
                         " of an OpenFace 2.x landmark CSV (run FeatureExtraction with -3Dfp -pose)");
  }
  const int success = columnIndex(t, "success");
  tr.rate_hz = checkRate(t, timeCol, where, o);
  tr.t0_s = t.columns[timeCol].front();
  const size_t n = t.lines.size();
  tr.points.resize(n);
  tr.pose.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const bool ok = success < 0 || t.columns[success][k] == 1.0;
    for (int i = 0; i < 6; ++i) tr.pose[k][i] = ok ? t.columns[posecol[i]][k] : kMissing;
    for (int p = 0; p < 4; ++p) {
      glm::dvec3 v{t.columns[lcol[p][0]][k], t.columns[lcol[p][1]][k], t.columns[lcol[p][2]][k]};
      if (!ok || std::isnan(v.x) || std::isnan(v.y) || std::isnan(v.z)) v = glm::dvec3(kMissing);
      tr.points[k][p] = v;
    }
  }
  return tr;
}

}  // namespace

bool isOpenFaceHeader(std::string_view headerLine) {
  std::vector<std::string_view> cells;
  splitCsv(headerLine, cells);
  bool x0 = false, z67 = false;
  for (auto c : cells) {
    x0 = x0 || c == "X_0";
    z67 = z67 || c == "Z_67";
  }
  return x0 && z67;
}

Tracks readTracks(const std::filesystem::path& file, const TrackOptions& options) {
  const Table t = readCsv(file);
  bool openFace = false;
  for (const auto& h : t.header) openFace = openFace || h == "X_0";
  return openFace ? readOpenFaceCsv(t, file, options) : readFalaCsv(t, file, options);
}

}  // namespace fala::derive
