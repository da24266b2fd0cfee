// Reads weighted graphs from stdin and prints their H0 diagrams (plugin/persistence_h0.h), for
// the cross-check against GUDHI (check_persistence_gudhi.py).
//   in:  "graph <name>" then lines "<a> <b> <value>", then "end"; repeated
//   out: "graph <name>", lines "pair <birth> <death>", "summary <TP0> <finite> <infinite> <largest>"

#include "persistence_h0.h"

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

int main()
{
  using namespace lbfs::persistence;
  std::string word, name;
  std::vector<Link> links;
  while (std::cin >> word) {
    if (word == "graph") {
      std::cin >> name;
      links.clear();
    } else if (word == "end") {
      const Diagram d = h0_diagram(links);
      std::printf("graph %s\n", name.c_str());
      for (const Pair &p : d.pairs) std::printf("pair %.17g %.17g\n", p.birth, p.death);
      std::printf("summary %.17g %ld %ld %.17g\n", d.total, d.finite, d.infinite, d.largest);
    } else {
      Link l;
      l.a = std::stoll(word);
      std::cin >> l.b >> l.value;
      links.push_back(l);
    }
  }
  return std::cin.bad() ? 1 : 0;
}
