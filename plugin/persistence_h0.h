/* LBFS: H0 persistent homology of a weighted graph (the contact-force network of paper
   Sec. III.F / App. C). Pure C++, no LAMMPS: compute contact/persistence is plumbing around it.

   Filtration by increasing threshold theta: a link exists once its value <= theta. A vertex
   (particle, wall) is born with its first link, i.e. at the smallest incident link value; a
   link joining two components kills the younger one (larger birth) at the link's value (elder
   rule). Components alive at the end have death -1 (infinite persistence). Pairs with
   death == birth carry no persistence and depend only on how ties are ordered, so they are
   left out (as GUDHI does): the diagram is then independent of the order of equal values. */

#pragma once

#include <cstdint>
#include <vector>

namespace lbfs::persistence {

struct Link {
  std::int64_t a = 0, b = 0;    // vertex ids (any integers)
  double value = 0.0;           // filtration value, finite and >= 0
};

struct Pair {
  double birth = 0.0;
  double death = -1.0;    // -1: never dies
  bool infinite() const { return death < 0.0; }
};

struct Diagram {
  std::vector<Pair> pairs;    // finite pairs by (birth, death), then infinite ones by birth
  double total = 0.0;         // TP0 = sum of death - birth over the finite pairs
  long finite = 0, infinite = 0;
  double largest = 0.0;       // largest finite death - birth (0 when there is none)
};

// Canonical link list: a < b in each link, self-links (a == b) dropped, a link given several
// times (e.g. seen by two MPI ranks or through two periodic images) kept once with its smallest
// value, which is all H0 can see of it; sorted by (value, a, b). Throws std::invalid_argument
// for a negative or non-finite value.
std::vector<Link> canonical_links(std::vector<Link> links);

// H0 diagram of the graph of `links` (canonicalised first, so any order and duplicates are fine).
Diagram h0_diagram(const std::vector<Link> &links);

}    // namespace lbfs::persistence
