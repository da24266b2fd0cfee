#include "coupling.h"

#include <sstream>

namespace lbfs {

void run_sweeps(const std::vector<Sweep> &sweeps, HaloExchange &halo)
{
  for (const Sweep &s : sweeps) {
    s.run();
    for (Field f : s.exchange_after) halo.exchange(f);
  }
}

std::string describe_sweeps(const std::vector<Sweep> &sweeps)
{
  static const char *const names[] = {"pdf",  "flags",    "fill",      "mass",     "macro",
                                      "excess", "node_force", "solid_velocity", "solid_force"};
  std::ostringstream os;
  int k = 0;
  for (const Sweep &s : sweeps) {
    os << "  " << ++k << ". " << s.name << " | reads " << s.reads << " | writes " << s.writes;
    if (!s.exchange_after.empty()) {
      os << " | then exchange";
      for (Field f : s.exchange_after) {
        const auto i = static_cast<std::size_t>(f);
        os << ' ' << (i < sizeof(names) / sizeof(names[0]) ? names[i] : "?");
      }
    }
    os << '\n';
  }
  return os.str();
}

}    // namespace lbfs
