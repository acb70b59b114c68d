// LabelSlots and sums_by_label: dense indices of a labelling's labels, and the per-label sums.
#include <catch2/catch.hpp>

#include <map>

#include "meshseq/segmentation/label_slots.h"

using namespace meshseq;

TEST_CASE("LabelSlots index the labels in ascending order, small ids or far apart", "[label_slots]") {
  for (const std::vector<int>& labels : {std::vector<int>{7, 3, 3, -1, 7, 12}, std::vector<int>{5, 2000000000, -2000000000, 5}}) {
    const LabelSlots s(labels);
    std::vector<int> ids(labels);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    CHECK(s.ids == ids);
    for (std::size_t v = 0; v < labels.size(); ++v) CHECK(s.ids[s.slot[v]] == labels[v]);
    for (std::size_t j = 0; j < ids.size(); ++j) CHECK(s.of(ids[j]) == static_cast<int>(j));
    CHECK(s.of(4) == -1);
  }
  CHECK(LabelSlots(std::vector<int>{}).ids.empty());
}

TEST_CASE("sums_by_label gives a map's sums, to the last bit", "[label_slots]") {
  std::vector<int> labels;
  std::vector<Eigen::Vector3d> X, Y;
  for (int v = 0; v < 200; ++v) {
    labels.push_back((v * 37) % 5 * 10);
    X.emplace_back(std::sin(v * 0.7), std::cos(v * 1.3), 0.01 * v);
    Y.emplace_back(X.back() * 1.1 + Eigen::Vector3d(0.3, -0.2, std::sin(v * 0.1)));
  }
  std::map<int, FitSums> want;
  for (std::size_t v = 0; v < labels.size(); ++v) want[labels[v]].add(X[v], Y[v]);
  const LabelSlots s(labels);
  const auto got = sums_by_label(s, [&](std::size_t v) { return X[v]; }, [&](std::size_t v) { return Y[v]; });
  REQUIRE(got.size() == want.size());
  for (std::size_t j = 0; j < got.size(); ++j) {
    const FitSums& w = want.at(s.ids[j]);
    CHECK(got[j].n == w.n);
    CHECK(got[j].sx == w.sx);
    CHECK(got[j].sy == w.sy);
    CHECK(got[j].sxx == w.sxx);
    CHECK(got[j].syx == w.syx);
    CHECK(got[j].syy == w.syy);
  }
}
