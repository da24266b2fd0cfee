/* LBFS - lattice Boltzmann free surface plugin for LAMMPS. GPL-2.0-or-later. */
#include "plugin_command.h"

#include "lbfs_registry.h"

#include "error.h"
#include "input.h"
#include "lammps.h"
#include "lammpsplugin.h"
#include "utils.h"

#include <cstring>
#include <dlfcn.h>
#include <string>
#include <vector>

using namespace LAMMPS_NS;

namespace {

struct LoadedStyle {
  LAMMPS *lmp;
  std::string file, kind, name, info;
};
std::vector<LoadedStyle> loaded;    // all instances of this process; filtered by lmp
const char *loading_file = nullptr;

// The callback handed to lammpsplugin_init(): validate, register, remember.
void register_style(lammpsplugin_t *p, void *ptr)
{
  auto lmp = static_cast<LAMMPS *>(ptr);
  if (!p || !p->style || !p->name)
    lmp->error->all(FLERR, "plugin load: {} passed an incomplete style description", loading_file);
  if (p->version && std::strcmp(p->version, lmp->version) != 0)
    lmp->error->all(FLERR,
                    "plugin load: {} style {} {} was compiled for LAMMPS version '{}' but this is "
                    "LAMMPS version '{}'; rebuild the plugin against this version's headers",
                    loading_file, p->style, p->name, p->version, lmp->version);
  if (!lbfs::register_plugin_style(p, lmp))
    lmp->error->all(FLERR,
                    "plugin load: {} provides style kind '{}' ({}); lmp_lbfs supports pair, fix, "
                    "compute and command",
                    loading_file, p->style, p->name);
  loaded.push_back({lmp, loading_file, p->style, p->name, p->info ? p->info : ""});
}

}    // namespace

void LBFSPluginCommand::command(int narg, char **arg)
{
  if (narg < 1) error->all(FLERR, "Illegal plugin command: expected 'load <file>' or 'list'");
  const std::string what = arg[0];
  if (what == "load") {
    if (narg != 2) error->all(FLERR, "Illegal plugin load command: expected 'plugin load <file>'");
    load(arg[1]);
  } else if (what == "list") {
    if (narg != 1) error->all(FLERR, "Illegal plugin list command: it takes no arguments");
    list();
  } else {
    error->all(FLERR, "Illegal plugin command: unknown keyword '{}'; allowed are load and list",
               what);
  }
}

void LBFSPluginCommand::load(const char *file)
{
  dlerror();
  void *handle = dlopen(file, RTLD_NOW | RTLD_GLOBAL);
  if (!handle) error->all(FLERR, "plugin load: cannot load '{}': {}", file, dlerror());
  auto init = reinterpret_cast<lammpsplugin_initfunc>(dlsym(handle, "lammpsplugin_init"));
  if (!init) {
    const std::string why = dlerror();
    dlclose(handle);
    error->all(FLERR, "plugin load: '{}' is not a LAMMPS plugin (no lammpsplugin_init: {})", file,
               why);
  }
  const auto before = loaded.size();
  utils::logmesg(lmp, "Loading plugin {}\n", file);
  loading_file = file;
  init(lmp, handle, reinterpret_cast<void *>(&register_style));
  loading_file = nullptr;
  for (auto i = before; i < loaded.size(); ++i)
    utils::logmesg(lmp, "  registered {} style {}\n", loaded[i].kind, loaded[i].name);
  if (loaded.size() == before)
    error->warning(FLERR, "plugin load: '{}' registered no style", file);
}

void LBFSPluginCommand::list()
{
  std::string out = "Currently loaded plugin styles:\n";
  int n = 0;
  for (const auto &s : loaded)
    if (s.lmp == lmp) out += fmt::format("  {:3d}: {} style {} from {}\n", ++n, s.kind, s.name, s.file);
  if (n == 0) out += "  (none)\n";
  utils::logmesg(lmp, out);
}

namespace {
Command *plugin_command_creator(LAMMPS *lmp)
{
  return new LBFSPluginCommand(lmp);
}
}    // namespace

void lbfs::install_plugin_command(LAMMPS *lmp)
{
  (*lmp->input->command_map)["plugin"] = &plugin_command_creator;
}
