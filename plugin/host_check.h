/* LBFS - lattice Boltzmann free surface plugin for LAMMPS. GPL-2.0-or-later. */
// Compatibility check between the LAMMPS a plugin was compiled for and the one that loads it.
// Header-only and LAMMPS-free so that it can be unit-tested; the plugin fills HostInfo
// from LAMMPS's C library API, which keeps a stable ABI across versions, and compares it to
// built_for(), which is evaluated from the macros of the plugin's own compilation.
#pragma once

#include <cstdio>
#include <cstring>
#include <string>

namespace lbfs {

struct HostInfo {
  int version = 0;         // LAMMPS numeric version, YYYYMMDD (as lammps_version())
  int has_exceptions = 0;  // 1 when built with LAMMPS_EXCEPTIONS
  int bigint = 0;          // sizeof(bigint), sizeof(tagint), sizeof(imageint)
  int tagint = 0;
  int imageint = 0;
};

// "29 Sep 2021" -> 20210929; 0 when the string is not a LAMMPS version date.
inline int version_date_to_number(const char *date)
{
  static const char *months[] = {"Jan", "Feb", "Mar", "Apr", "May", "Jun",
                                 "Jul", "Aug", "Sep", "Oct", "Nov", "Dec"};
  int day = 0, year = 0;
  char mon[4] = {0};
  if (!date || std::sscanf(date, "%d %3s %d", &day, mon, &year) != 3) return 0;
  for (int m = 0; m < 12; ++m)
    if (std::strcmp(mon, months[m]) == 0) {
      if (day < 1 || day > 31 || year < 1990) return 0;
      return year * 10000 + (m + 1) * 100 + day;
    }
  return 0;
}

// Empty when the host can run this plugin, otherwise a sentence saying why not.
inline std::string host_mismatch(const HostInfo &host, const HostInfo &built)
{
  std::string why;
  auto add = [&why](const std::string &s) { why += (why.empty() ? "" : "; ") + s; };
  if (host.version != built.version)
    add("compiled for LAMMPS version " + std::to_string(built.version) +
        " but loaded into LAMMPS version " + std::to_string(host.version));
  if (host.has_exceptions != built.has_exceptions)
    add(std::string("compiled ") + (built.has_exceptions ? "with" : "without") +
        " -DLAMMPS_EXCEPTIONS but the host LAMMPS was built " +
        (host.has_exceptions ? "with" : "without") + " it (class Error layouts differ)");
  if (host.bigint != built.bigint || host.tagint != built.tagint ||
      host.imageint != built.imageint)
    add("integer sizes differ (bigint/tagint/imageint: plugin " + std::to_string(built.bigint) +
        "/" + std::to_string(built.tagint) + "/" + std::to_string(built.imageint) + ", host " +
        std::to_string(host.bigint) + "/" + std::to_string(host.tagint) + "/" +
        std::to_string(host.imageint) + "; rebuild with the host's -DLAMMPS_SMALLBIG/BIGBIG)");
  return why;
}

}  // namespace lbfs
