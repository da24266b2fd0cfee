/* LBFS - lattice Boltzmann free surface plugin for LAMMPS. GPL-2.0-or-later. */
// Plugin entry points. lammpsplugin_init() is what `plugin load` calls (PLUGIN package or
// lmp_lbfs); lbfs_register_styles() is the same registration for a LAMMPS without any plugin
// command (Debian's /usr/bin/lmp through its PYTHON package, see docs/plugin.md).
// Both first refuse a host LAMMPS that this binary was not built for.

#include "lbfs_plugin.h"

#include "host_check.h"
#include "lbfs_registry.h"

#include "error.h"
#include "lammps.h"
#include "lammpsplugin.h"
#include "library.h"
#include "lmptype.h"
#include "version.h"

#ifndef LBFS_NO_STYLES
#include "lbfs_style.h"    // generated: class declarations of every style in plugin/
#endif

// Test builds pretend to be built for another LAMMPS to exercise the refusal path.
#ifdef LBFS_TEST_FAKE_LAMMPS_VERSION
#define LBFS_BUILT_FOR_VERSION LBFS_TEST_FAKE_LAMMPS_VERSION
#else
#define LBFS_BUILT_FOR_VERSION LAMMPS_VERSION
#endif

using namespace LAMMPS_NS;

namespace {

lbfs::HostInfo built_for()
{
  lbfs::HostInfo b;
  b.version = lbfs::version_date_to_number(LBFS_BUILT_FOR_VERSION);
#ifdef LAMMPS_EXCEPTIONS
  b.has_exceptions = 1;
#endif
  b.bigint = sizeof(bigint);
  b.tagint = sizeof(tagint);
  b.imageint = sizeof(imageint);
  return b;
}

// Only C library API calls here: their ABI does not depend on the host's build flags.
lbfs::HostInfo host_of(void *lmp)
{
  lbfs::HostInfo h;
  h.version = lammps_version(lmp);
  h.has_exceptions = lammps_config_has_exceptions();
  h.bigint = lammps_extract_setting(lmp, "bigint");
  h.tagint = lammps_extract_setting(lmp, "tagint");
  h.imageint = lammps_extract_setting(lmp, "imageint");
  return h;
}

template <class T> void *pair_creator(void *lmp)
{
  return new T(static_cast<LAMMPS *>(lmp));
}
template <class T> void *command_creator(void *lmp)
{
  return new T(static_cast<LAMMPS *>(lmp));
}
template <class T> void *styled_creator(void *lmp, int narg, char **arg)
{
  return new T(static_cast<LAMMPS *>(lmp), narg, arg);
}

}  // namespace

std::vector<lammpsplugin_t> lbfs::plugin_styles(void *handle)
{
  std::vector<lammpsplugin_t> styles;
  auto add = [&](const char *kind, const char *name, lammpsplugin_factory1 *v1,
                 lammpsplugin_factory2 *v2) {
    lammpsplugin_t p{};
    p.version = LBFS_BUILT_FOR_VERSION;
    p.style = kind;
    p.name = name;
    p.info = "LBFS " LBFS_VERSION_STRING " style";
    p.author = "LBFS developers";
    if (v1)
      p.creator.v1 = v1;
    else
      p.creator.v2 = v2;
    p.handle = handle;
    styles.push_back(p);
  };
  (void) add;
#ifndef LBFS_NO_STYLES
#define PAIR_CLASS
#define FIX_CLASS
#define COMPUTE_CLASS
#define COMMAND_CLASS
#define PairStyle(key, Class) add("pair", #key, &pair_creator<Class>, nullptr);
#define FixStyle(key, Class) add("fix", #key, nullptr, &styled_creator<Class>);
#define ComputeStyle(key, Class) add("compute", #key, nullptr, &styled_creator<Class>);
#define CommandStyle(key, Class) add("command", #key, &command_creator<Class>, nullptr);
#include "lbfs_style.h"
#undef PairStyle
#undef FixStyle
#undef ComputeStyle
#undef CommandStyle
#endif
  return styles;
}

namespace {

void refuse_incompatible_host(void *lmpptr)
{
  const std::string why = lbfs::host_mismatch(host_of(lmpptr), built_for());
  if (!why.empty())
    static_cast<LAMMPS *>(lmpptr)->error->all(FLERR, "LBFS plugin refused: " + why);
}

}  // namespace

extern "C" {

void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  refuse_incompatible_host(lmp);
  auto reg = (lammpsplugin_regfunc) regfunc;
  for (auto &p : lbfs::plugin_styles(handle)) reg(&p, lmp);
}

// Returns the number of styles registered.
int lbfs_register_styles(void *lmp)
{
  refuse_incompatible_host(lmp);
  int n = 0;
  for (auto &p : lbfs::plugin_styles(nullptr))
    if (lbfs::register_plugin_style(&p, static_cast<LAMMPS *>(lmp))) ++n;
  return n;
}

}
