#include "fala/analysis/confusions.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "fala/analysis/logatomes.h"

namespace fala::analysis {

InformationTransfer transmittedInformation(const std::vector<std::vector<double>>& m) {
  // Miller & Nicely (1955), eq. 1: T(x;y) = −Σ p_ij log2 (p_i p_j / p_ij), relative to H(x).
  InformationTransfer it;
  double total = 0.0;
  std::vector<double> row(m.size(), 0.0), col(m.empty() ? 0 : m[0].size(), 0.0);
  for (size_t i = 0; i < m.size(); ++i)
    for (size_t j = 0; j < m[i].size(); ++j) row[i] += m[i][j], col[j] += m[i][j], total += m[i][j];
  if (total <= 0) return it;
  for (size_t i = 0; i < m.size(); ++i) {
    if (row[i] > 0) it.input_bits -= row[i] / total * std::log2(row[i] / total);
    for (size_t j = 0; j < m[i].size(); ++j)
      if (m[i][j] > 0)
        it.transmitted_bits += m[i][j] / total * std::log2(m[i][j] * total / (row[i] * col[j]));
  }
  it.relative = it.input_bits > 0 ? it.transmitted_bits / it.input_bits : 0.0;
  return it;
}

namespace {

std::vector<std::string> responseLabels(const Design& d) {
  std::vector<std::string> labels = d.items;
  std::vector<std::string> extra;
  for (const auto& r : d.response)
    if (r != kNoneResponse && !std::binary_search(d.items.begin(), d.items.end(), r)) extra.push_back(r);
  std::sort(extra.begin(), extra.end());
  extra.erase(std::unique(extra.begin(), extra.end()), extra.end());
  labels.insert(labels.end(), extra.begin(), extra.end());
  labels.push_back(kNoneResponse);
  return labels;
}

// Collapses a cell's trials to feature values and computes T.
InformationTransfer featureTransfer(const std::vector<std::pair<std::string, std::string>>& pairs,
                                    const std::string& feature) {
  std::map<std::string, size_t> xs, ys;
  for (const auto& [s, r] : pairs)
    xs.emplace(featureValue(s, feature), 0), ys.emplace(featureValue(r, feature), 0);
  size_t k = 0;
  for (auto& [_, v] : xs) v = k++;
  k = 0;
  for (auto& [_, v] : ys) v = k++;
  std::vector<std::vector<double>> m(xs.size(), std::vector<double>(ys.size(), 0.0));
  for (const auto& [s, r] : pairs) m[xs[featureValue(s, feature)]][ys[featureValue(r, feature)]] += 1;
  InformationTransfer it = transmittedInformation(m);
  it.feature = feature;
  return it;
}

}  // namespace

ConfusionAnalysis analyseConfusions(const Design& d, const std::map<std::string, std::string>& phones) {
  ConfusionAnalysis out;
  auto ipa = [&](const std::string& name) -> const std::string& {
    const auto it = phones.find(name);
    return it == phones.end() ? name : it->second;
  };
  const std::vector<std::string> labels = responseLabels(d);
  std::map<std::string, size_t> column;
  for (size_t j = 0; j < labels.size(); ++j) column[labels[j]] = j;
  std::vector<std::vector<std::pair<std::string, std::string>>> cellPairs(static_cast<size_t>(d.cells()));
  for (size_t t = 0; t < d.trials(); ++t)
    cellPairs[static_cast<size_t>(d.cellIndex(d.condition[t], d.snr[t]))].emplace_back(
        d.items[static_cast<size_t>(d.item[t])],
        d.response[t].empty() ? std::string(kNoneResponse) : d.response[t]);
  // Features are read from the phones; matrices and accuracy keep the names.
  std::vector<std::vector<std::pair<std::string, std::string>>> cellPhones(cellPairs.size());
  for (size_t k = 0; k < cellPairs.size(); ++k)
    for (const auto& [st, r] : cellPairs[k]) cellPhones[k].emplace_back(ipa(st), ipa(r));
  for (size_t c = 0; c < d.conditions.size(); ++c)
    for (size_t s = 0; s < d.snrs_db.size(); ++s) {
      const auto& pairs = cellPairs[c * d.snrs_db.size() + s];
      const auto& phonePairs = cellPhones[c * d.snrs_db.size() + s];
      if (pairs.empty()) continue;
      ConfusionMatrix m{d.conditions[c], d.snrs_db[s], d.items, labels,
                        std::vector<std::vector<int>>(d.items.size(), std::vector<int>(labels.size(), 0))};
      ConfusionAnalysis::Accuracy acc{d.conditions[c], d.snrs_db[s], static_cast<int>(pairs.size())};
      for (size_t k = 0; k < pairs.size(); ++k) {
        const auto& [st, r] = pairs[k];
        const auto& [sp, rp] = phonePairs[k];
        const size_t row =
            static_cast<size_t>(std::lower_bound(d.items.begin(), d.items.end(), st) - d.items.begin());
        m.counts[row][column[r]] += 1;
        acc.item += st == r;
        acc.viseme += featureValue(sp, "viseme") == featureValue(rp, "viseme") &&
                      featureValue(sp, "vowel") == featureValue(rp, "vowel");
        acc.consonant += featureValue(sp, "consonant") == featureValue(rp, "consonant");
        acc.vowel += featureValue(sp, "vowel") == featureValue(rp, "vowel");
        acc.none += r == kNoneResponse;
      }
      for (double* v : {&acc.item, &acc.viseme, &acc.consonant, &acc.vowel, &acc.none}) *v /= acc.n;
      out.accuracy.push_back(acc);
      out.matrices.push_back(std::move(m));
      for (const char* f : kFeatures) {
        InformationTransfer it = featureTransfer(phonePairs, f);
        it.condition = d.conditions[c];
        it.snr_db = d.snrs_db[s];
        out.transfer.push_back(it);
      }
    }
  return out;
}

}  // namespace fala::analysis
