/* LBFS: H0 persistence by union-find over the links sorted by value (see persistence_h0.h). */

#include "persistence_h0.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>

namespace lbfs::persistence {

std::vector<Link> canonical_links(std::vector<Link> links)
{
  std::vector<Link> out;
  out.reserve(links.size());
  for (Link l : links) {
    if (!std::isfinite(l.value) || l.value < 0.0)
      throw std::invalid_argument("link " + std::to_string(l.a) + "-" + std::to_string(l.b) +
                                  " has value " + std::to_string(l.value) +
                                  " (finite and >= 0 required)");
    if (l.a == l.b) continue;
    if (l.a > l.b) std::swap(l.a, l.b);
    out.push_back(l);
  }
  // by vertex pair, smallest value first; keep the first of each pair
  std::sort(out.begin(), out.end(), [](const Link &p, const Link &q) {
    return std::tie(p.a, p.b, p.value) < std::tie(q.a, q.b, q.value);
  });
  out.erase(std::unique(out.begin(), out.end(),
                        [](const Link &p, const Link &q) { return p.a == q.a && p.b == q.b; }),
            out.end());
  std::sort(out.begin(), out.end(), [](const Link &p, const Link &q) {
    return std::tie(p.value, p.a, p.b) < std::tie(q.value, q.a, q.b);
  });
  return out;
}

namespace {

// union-find over dense indices; each root carries the birth of its component
struct Components {
  std::vector<std::size_t> parent;
  std::vector<double> birth;
  explicit Components(std::size_t n) : parent(n), birth(n, -1.0)
  {
    std::iota(parent.begin(), parent.end(), std::size_t{0});
  }
  std::size_t find(std::size_t v)
  {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];    // path halving
    return v;
  }
};

}    // namespace

Diagram h0_diagram(const std::vector<Link> &input)
{
  const std::vector<Link> links = canonical_links(input);

  // dense vertex indices, in id order (deterministic)
  std::vector<std::int64_t> ids;
  ids.reserve(2 * links.size());
  for (const Link &l : links) {
    ids.push_back(l.a);
    ids.push_back(l.b);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  auto index = [&](std::int64_t id) {
    return static_cast<std::size_t>(std::lower_bound(ids.begin(), ids.end(), id) - ids.begin());
  };

  Components comp(ids.size());
  Diagram d;
  for (const Link &l : links) {
    const std::size_t u = index(l.a), v = index(l.b);
    // a vertex seen for the first time is born now (its smallest incident link, as links
    // come in increasing order)
    if (comp.birth[u] < 0.0) comp.birth[u] = l.value;
    if (comp.birth[v] < 0.0) comp.birth[v] = l.value;
    std::size_t ru = comp.find(u), rv = comp.find(v);
    if (ru == rv) continue;    // closes a loop: no H0 event
    if (comp.birth[ru] > comp.birth[rv]) std::swap(ru, rv);    // ru: the elder
    const double born = comp.birth[rv];
    if (l.value > born) d.pairs.push_back({born, l.value});    // the younger dies
    comp.parent[rv] = ru;
  }
  for (std::size_t v = 0; v < ids.size(); ++v)
    if (comp.find(v) == v) d.pairs.push_back({comp.birth[v], -1.0});

  std::sort(d.pairs.begin(), d.pairs.end(), [](const Pair &p, const Pair &q) {
    return std::make_tuple(p.infinite(), p.birth, p.death) <
        std::make_tuple(q.infinite(), q.birth, q.death);
  });
  for (const Pair &p : d.pairs) {
    if (p.infinite()) {
      ++d.infinite;
      continue;
    }
    ++d.finite;
    d.total += p.death - p.birth;
    d.largest = std::max(d.largest, p.death - p.birth);
  }
  return d;
}

}    // namespace lbfs::persistence
