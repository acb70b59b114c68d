#include "meshseq/segmentation/cluster_merging.h"

#include <algorithm>
#include <functional>
#include <queue>
#include <tuple>

namespace meshseq {

namespace {

struct Node {
  std::vector<int> members;
  ClusterKind kind;
  FitSums sums;
  std::vector<int> nbrs;  // adjacent node indices
  int version = 0;
  bool alive = true;
};

// rule(a, b, union members, union sums) -> kind of the union, or false to refuse.
using Rule = std::function<bool(const Node&, const Node&, const std::vector<int>&, const FitSums&, ClusterKind&)>;
using Key = std::function<double(const FitSums&, const FitSums&)>;  // cost of merging two clusters

std::vector<Node> merge_nodes(const Adjacency& adj, std::vector<Node> nodes, const StepPoints& P, const Key& key,
                              const Rule& rule) {
  const std::size_t n = adj.size();
  std::vector<int> label(n, -1);
  for (std::size_t c = 0; c < nodes.size(); ++c) {
    for (int v : nodes[c].members) label[v] = static_cast<int>(c);
    nodes[c].sums = sums_of(nodes[c].members, P);
  }
  for (std::size_t c = 0; c < nodes.size(); ++c) {
    auto& nb = nodes[c].nbrs;
    for (int v : nodes[c].members)
      for (int u : adj.neighbours(v))
        if (label[u] >= 0 && label[u] != static_cast<int>(c)) nb.push_back(label[u]);
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
  }
  using Entry = std::tuple<double, int, int, int, int>;  // key, a, b, version a, version b
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
  auto push = [&](int a, int b) {
    if (a > b) std::swap(a, b);
    heap.emplace(key(nodes[a].sums, nodes[b].sums), a, b, nodes[a].version, nodes[b].version);
  };
  for (std::size_t c = 0; c < nodes.size(); ++c)
    for (int d : nodes[c].nbrs)
      if (d > static_cast<int>(c)) push(static_cast<int>(c), d);

  std::vector<int> merged;
  while (!heap.empty()) {
    auto [k, a, b, va, vb] = heap.top();
    heap.pop();
    if (!nodes[a].alive || !nodes[b].alive || nodes[a].version != va || nodes[b].version != vb) continue;
    const FitSums S = nodes[a].sums + nodes[b].sums;
    merged.assign(nodes[a].members.begin(), nodes[a].members.end());
    merged.insert(merged.end(), nodes[b].members.begin(), nodes[b].members.end());
    ClusterKind kind;
    if (!rule(nodes[a], nodes[b], merged, S, kind)) continue;
    if (nodes[a].members.size() < nodes[b].members.size()) std::swap(a, b);
    Node& A = nodes[a];
    Node& B = nodes[b];
    for (int v : B.members) label[v] = a;
    A.members.insert(A.members.end(), B.members.begin(), B.members.end());
    A.sums = S;
    A.kind = kind;
    ++A.version;
    B.alive = false;
    B.members.clear();
    B.members.shrink_to_fit();
    for (int c : B.nbrs) {
      if (c == a) continue;
      auto& cn = nodes[c].nbrs;
      std::replace(cn.begin(), cn.end(), b, a);
      std::sort(cn.begin(), cn.end());
      cn.erase(std::unique(cn.begin(), cn.end()), cn.end());
      A.nbrs.push_back(c);
    }
    A.nbrs.erase(std::remove(A.nbrs.begin(), A.nbrs.end(), b), A.nbrs.end());
    std::sort(A.nbrs.begin(), A.nbrs.end());
    A.nbrs.erase(std::unique(A.nbrs.begin(), A.nbrs.end()), A.nbrs.end());
    for (int c : A.nbrs) push(a, c);
  }
  std::vector<Node> out;
  for (auto& node : nodes)
    if (node.alive) out.push_back(std::move(node));
  return out;
}

// Ward's criterion: how much the union's best fit adds to the squared residuals of the two
// clusters' own fits. Unions that one motion already explains cost ~0 and go first,
// whatever their size (an RMS key would favour merging into large, exactly fitting
// clusters).
double ward(ClusterKind kind, const FitSums& a, const FitSums& b) {
  const FitSums u = a + b;
  return fit_motion(kind, u).sse(u) - fit_motion(kind, a).sse(a) - fit_motion(kind, b).sse(b);
}

}  // namespace

bool stretch_explains(const Motion& stretch, const Motion& rigid, const FitSums& S) {
  return stretch.sse(S) <= 0.25 * rigid.sse(S);
}

bool is_stretched(const std::vector<int>& members, const FitSums& S, const StepPoints& P, const Params& p,
                  ErrorType e) {
  if (S.n < 4) return false;
  const Motion st = fit_stretch(S), rg = fit_rigid(S);
  if (!stretch_explains(st, rg, S)) return false;
  if (residual_stats(st, members, P.X, P.Y).error(e) > p.t_transf) return false;
  return residual_stats(rg, members, P.X, P.Y).error(e) > p.t_transf;
}

std::vector<std::vector<int>> merge_adjacent_clusters(const Adjacency& adj, std::vector<std::vector<int>> clusters,
                                                      const StepPoints& P, const Params& p, ClusterKind kind) {
  std::vector<Node> nodes(clusters.size());
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    nodes[c].members = std::move(clusters[c]);
    nodes[c].kind = kind;
  }
  const Key key = [kind](const FitSums& a, const FitSums& b) { return ward(kind, a, b); };
  const Rule rule = [&](const Node&, const Node&, const std::vector<int>& u, const FitSums& S, ClusterKind& k) {
    k = kind;
    return residual_stats(fit_motion(kind, S), u, P.X, P.Y).max <= p.t_transf;
  };
  auto out = merge_nodes(adj, std::move(nodes), P, key, rule);
  std::vector<std::vector<int>> result;
  result.reserve(out.size());
  for (auto& node : out) result.push_back(std::move(node.members));
  return result;
}

std::vector<Piece> merge_into_stretched(const Adjacency& adj, std::vector<Piece> pieces, const StepPoints& P,
                                        const Params& p) {
  std::vector<Node> nodes;
  std::vector<Piece> fixed;  // static pieces take no part
  for (auto& pc : pieces) {
    if (pc.kind == ClusterKind::static_) {
      fixed.push_back(std::move(pc));
      continue;
    }
    Node node;
    node.members = std::move(pc.members);
    node.kind = pc.kind;
    nodes.push_back(std::move(node));
  }
  const Key key = [](const FitSums& a, const FitSums& b) { return ward(ClusterKind::stretched, a, b); };
  const Rule rule = [&](const Node&, const Node&, const std::vector<int>& u, const FitSums& S, ClusterKind& k) {
    k = ClusterKind::stretched;
    return is_stretched(u, S, P, p, ErrorType::max);
  };
  auto out = merge_nodes(adj, std::move(nodes), P, key, rule);
  for (auto& node : out) fixed.push_back(Piece{std::move(node.members), node.kind});
  return fixed;
}

}  // namespace meshseq
