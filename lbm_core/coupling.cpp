#include "coupling.h"

#include <omp.h>

#include <sstream>

namespace lbfs {

void run_sweeps(const std::vector<Sweep> &sweeps, HaloExchange &halo, double *seconds)
{
  for (std::size_t k = 0; k < sweeps.size(); ++k) {
    const Sweep &s = sweeps[k];
    const double t0 = seconds ? omp_get_wtime() : 0.0;
    s.run();
    for (Field f : s.exchange_after) halo.exchange(f);
    if (seconds) seconds[k] += omp_get_wtime() - t0;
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
