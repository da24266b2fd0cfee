/* LBFS pair style granular/suspension (plumbing only; physics in suspension_kernels.h). */

#include "pair_granular_suspension.h"

#include "suspension_block.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix.h"
#include "fix_dummy.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "tokenizer.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

using namespace LAMMPS_NS;
namespace sus = lbfs::suspension;

static_assert(std::is_trivially_copyable<sus::PairModel>::value,
              "PairModel is written to restart files as raw bytes");

#if defined(__GNUC__)
#define LBFS_NOINLINE __attribute__((noinline))
#else
#define LBFS_NOINLINE
#endif

namespace {

constexpr int RESTART_VERSION = 1;
constexpr double BIG_MASS = 1e300;

// Newton's third law on atom j of a pair: minus the force on i, plus j's own torque.
inline void add_to_j(double *f, double *torque, int j, const sus::PairOutput &o)
{
  f[3 * j] -= o.f1.x;
  f[3 * j + 1] -= o.f1.y;
  f[3 * j + 2] -= o.f1.z;
  torque[3 * j] += o.t2.x;
  torque[3 * j + 1] += o.t2.y;
  torque[3 * j + 2] += o.t2.z;
}

// allowed names of one slot keyword, from the registration table
std::string allowed_names(const char *keyword)
{
  std::string out;
  for (const auto &s : sus::kSubModels)
    if (std::strcmp(s.keyword, keyword) == 0) {
      if (!out.empty()) out += ", ";
      out += std::string(s.name) + (s.ncoeff ? " " + std::string(s.coeffs) : "");
    }
  return out;
}

bool is_slot_keyword(const char *w)
{
  for (const auto &s : sus::kSubModels)
    if (std::strcmp(s.keyword, w) == 0) return true;
  return false;
}

const char *option_keywords[] = {"lubrication/form", "lubrication/regularization",
                                 "lubrication/contact", "lubrication/prefactor"};

bool is_option_keyword(const char *w)
{
  for (const char *k : option_keywords)
    if (std::strcmp(k, w) == 0) return true;
  return false;
}

// An open pair: clear its touch flag and zero its history. Only a pair flagged as touching
// can have a non-zero history: FixNeighHistory::post_neighbor() gives every pair it flags 0
// zero values, and this style zeroes the history whenever it clears the flag. So the
// stores (the bottleneck of the blocked loop, ~10 000 open pairs per step against ~500
// touching) are done only for a flagged pair, with the same result as doing them always.
inline void reset_if_touching(const sus::PairConstants &c, int &touch, double *hist)
{
  if (touch) {
    touch = 0;
    sus::reset_history(c, hist);
  }
}

double mix_geom(double a, double b) { return std::sqrt(a * b); }
double mix_arith(double a, double b) { return 0.5 * (a + b); }

}    // namespace

/* ---------------------------------------------------------------------- */

PairLBFSGranularSuspension::PairLBFSGranularSuspension(LAMMPS *lmp) : Pair(lmp)
{
  single_enable = 1;
  no_virial_fdotr_compute = 1;
  centroidstressflag = CENTROID_NOTAVAIL;
  finitecutflag = 1;
  restartinfo = 1;
  size_history = 3;
  history_fix_size = 0;
  ntp1 = 0;
  any_rolling = 0;
  beyond_contact = 0;
  nondefault_history_transfer = 0;
  neighprev = 0;
  dt = 0.0;
  mu_f = 0.0;
  viscosity_set = 0;
  viscosity_keyword = 0.0;

  // svector: fn_contact, gap, |F_t|, F_t (3), total F on i (3), lubrication force along n
  single_extra = 10;
  svector = new double[single_extra];

  // placeholder for the history fix, so that its place in the fix list follows the input
  // a fixed ID, so that a restart file finds the history again (whatever the number of pair
  // styles created before); hence at most one instance of this style (no hybrid twice)
  history_id = "NEIGH_HISTORY_LBFS_SUSP";
  fix_history = nullptr;
  fix_dummy = (FixDummy *) modify->add_fix(history_id + "_DUMMY all DUMMY");
}

PairLBFSGranularSuspension::~PairLBFSGranularSuspension()
{
  delete[] svector;
  if (!fix_history)
    modify->delete_fix(history_id + "_DUMMY");
  else
    modify->delete_fix(history_id);
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
}

/* ---------------------------------------------------------------------- */

void PairLBFSGranularSuspension::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  ntp1 = n + 1;
  models.assign(ntp1 * ntp1, sus::PairModel());
  consts.assign(ntp1 * ntp1, sus::PairConstants());
  geom.assign(ntp1 * ntp1, sus::PairGeometry());
  maxrad.assign(n + 1, 0.0);
}

/* ----------------------------------------------------------------------
   pair_style granular/suspension [viscosity mu_f]
------------------------------------------------------------------------- */

void PairLBFSGranularSuspension::settings(int narg, char **arg)
{
  viscosity_set = 0;
  int iarg = 0;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "viscosity") == 0) {
      if (iarg + 2 > narg)
        error->all(FLERR, "Illegal pair_style granular/suspension command: viscosity needs a value");
      viscosity_keyword = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (viscosity_keyword <= 0.0)
        error->all(FLERR,
                   "Illegal pair_style granular/suspension command: viscosity must be > 0, got {}",
                   arg[iarg + 1]);
      viscosity_set = 1;
      iarg += 2;
    } else
      error->all(FLERR,
                 "Illegal pair_style granular/suspension command: unknown keyword '{}' "
                 "(allowed: viscosity <mu_f>)",
                 arg[iarg]);
  }
}

/* ----------------------------------------------------------------------
   model keywords, shared with fix wall/suspension
------------------------------------------------------------------------- */

int PairLBFSGranularSuspension::parse_model(LAMMPS *lmp, const std::string &command, int narg,
                                            char **arg, int iarg, sus::PairModel &m)
{
  Error *error = lmp->error;
  auto num = [&](int k) { return utils::numeric(FLERR, arg[k], false, lmp); };
  while (iarg < narg) {
    const char *kw = arg[iarg];
    if (is_slot_keyword(kw)) {
      if (iarg + 2 > narg)
        error->all(FLERR, "Illegal {} command: '{}' needs a model name (allowed: {})", command,
                   kw, allowed_names(kw));
      const int idx = sus::find_submodel(kw, arg[iarg + 1]);
      if (idx < 0)
        error->all(FLERR, "Illegal {} command: unknown {} model '{}' (allowed: {})", command, kw,
                   arg[iarg + 1], allowed_names(kw));
      const sus::SubModelInfo &info = sus::kSubModels[idx];
      if (iarg + 2 + info.ncoeff > narg)
        error->all(FLERR, "Illegal {} command: '{} {}' needs {} values: {}", command, kw,
                   info.name, info.ncoeff, info.coeffs);
      const int c = iarg + 2;
      const std::string name = info.name;
      switch (info.slot) {
        case sus::Slot::Normal:
          m.normal.model = (name == "hertz") ? sus::NormalModel::Hertz : sus::NormalModel::Hooke;
          m.normal.kn = num(c);
          break;
        case sus::Slot::Damping:
          if (name == "none") {
            m.normal.damping = sus::DampingModel::None;
            m.normal.damp = 0.0;
          } else {
            m.normal.damping =
                (name == "gamma") ? sus::DampingModel::Gamma : sus::DampingModel::Restitution;
            m.normal.damp = num(c);
          }
          break;
        case sus::Slot::Tangential:
          m.tangential = sus::TangentialParams();
          if (name != "none") {
            m.tangential.enabled = true;
            m.tangential.kt = num(c);
            m.tangential.gammat = num(c + 1);
            m.tangential.mu = num(c + 2);
          }
          break;
        case sus::Slot::Rolling:
          m.rolling = sus::RollingParams();
          if (name != "none") {
            m.rolling.enabled = true;
            m.rolling.kr = num(c);
            m.rolling.gammar = num(c + 1);
            m.rolling.mur = num(c + 2);
          }
          break;
        case sus::Slot::Lubrication:
          m.lubrication.enabled = (name != "none");
          if (m.lubrication.enabled) {
            m.lubrication.delta = num(c);
            m.lubrication.cut_n = num(c + 1);
            m.lubrication.cut_t = num(c + 2);
            m.lubrication.cut_r = num(c + 3);
          }
          break;
        case sus::Slot::Repulsion:
          m.repulsion = sus::RepulsionParams();
          if (name != "none") {
            m.repulsion.enabled = true;
            m.repulsion.fr = num(c);
            m.repulsion.lambda = num(c + 1);
            m.repulsion.cut = num(c + 2);
          }
          break;
      }
      iarg += 2 + info.ncoeff;
    } else if (is_option_keyword(kw)) {
      if (iarg + 2 > narg) error->all(FLERR, "Illegal {} command: '{}' needs a value", command, kw);
      const std::string v = arg[iarg + 1];
      if (strcmp(kw, "lubrication/form") == 0) {
        if (v == "subtracted")
          m.lubrication.form = sus::LubForm::Subtracted;
        else if (v == "full")
          m.lubrication.form = sus::LubForm::Full;
        else
          error->all(FLERR,
                     "Illegal {} command: lubrication/form must be subtracted or full, got '{}'",
                     command, v);
      } else if (strcmp(kw, "lubrication/regularization") == 0) {
        if (v == "max")
          m.lubrication.reg = sus::LubRegularisation::Max;
        else if (v == "shift")
          m.lubrication.reg = sus::LubRegularisation::Shift;
        else
          error->all(FLERR,
                     "Illegal {} command: lubrication/regularization must be max or shift, got '{}'",
                     command, v);
      } else if (strcmp(kw, "lubrication/contact") == 0) {
        if (v == "on" || v == "yes")
          m.lubrication.in_contact = true;
        else if (v == "off" || v == "no")
          m.lubrication.in_contact = false;
        else
          error->all(FLERR, "Illegal {} command: lubrication/contact must be on or off, got '{}'",
                     command, v);
      } else {
        m.lubrication.prefactor = num(iarg + 1);
      }
      iarg += 2;
    } else
      return iarg;
  }
  return iarg;
}

void PairLBFSGranularSuspension::validate_model(LAMMPS *lmp, const std::string &command,
                                                const sus::PairModel &m)
{
  Error *error = lmp->error;
  if (!(m.normal.kn > 0.0))
    error->all(FLERR,
               "Illegal {} command: normal: k_n must be > 0 (give 'normal hooke|hertz <k_n>')",
               command);
  if (m.normal.damping == sus::DampingModel::Gamma && m.normal.damp < 0.0)
    error->all(FLERR, "Illegal {} command: damping gamma: gamma_n must be >= 0, got {}", command,
               m.normal.damp);
  if (m.normal.damping == sus::DampingModel::Restitution) {
    if (!(m.normal.damp > 0.0 && m.normal.damp <= 1.0))
      error->all(FLERR, "Illegal {} command: damping restitution: e must be in (0, 1], got {}",
                 command, m.normal.damp);
    if (m.normal.model != sus::NormalModel::Hooke)
      error->all(FLERR,
                 "Illegal {} command: damping restitution is exact only for normal hooke; use "
                 "damping gamma with normal hertz",
                 command);
  }
  if (m.tangential.enabled &&
      (m.tangential.kt < 0.0 || m.tangential.gammat < 0.0 || m.tangential.mu < 0.0))
    error->all(FLERR,
               "Illegal {} command: tangential linear_history: k_t, gamma_t and mu must be >= 0",
               command);
  if (m.tangential.enabled && m.tangential.kt == 0.0 && m.tangential.gammat == 0.0)
    error->all(FLERR,
               "Illegal {} command: tangential linear_history: k_t and gamma_t are both 0 "
               "(use 'tangential none')",
               command);
  if (m.rolling.enabled &&
      (!(m.rolling.kr > 0.0) || m.rolling.gammar < 0.0 || m.rolling.mur < 0.0))
    error->all(FLERR,
               "Illegal {} command: rolling sds: k_r must be > 0, gamma_r and mu_r >= 0", command);
  const auto &l = m.lubrication;
  if (l.enabled) {
    if (!(l.delta > 0.0))
      error->all(FLERR, "Illegal {} command: lubrication jeffrey_onishi: delta must be > 0, got {}",
                 command, l.delta);
    if (!(l.cut_n > l.delta && l.cut_t > l.delta && l.cut_r > l.delta))
      error->all(FLERR,
                 "Illegal {} command: lubrication jeffrey_onishi: cut_n, cut_t and cut_r must "
                 "exceed delta = {}",
                 command, l.delta);
    if (l.prefactor < 0.0)
      error->all(FLERR, "Illegal {} command: lubrication/prefactor must be >= 0, got {}", command,
                 l.prefactor);
  }
  if (m.repulsion.enabled &&
      (m.repulsion.fr < 0.0 || !(m.repulsion.lambda > 0.0) || !(m.repulsion.cut > 0.0)))
    error->all(FLERR,
               "Illegal {} command: repulsion screened: F_R must be >= 0, lambda and cut > 0",
               command);
}

/* ----------------------------------------------------------------------
   potentials file: first line carries DATE:, UNITS:, CONTRIBUTOR:, CITATION:; then lines
   "<entry> <keyword> <values...>", lines of one entry are joined, '#' starts a comment
------------------------------------------------------------------------- */

void PairLBFSGranularSuspension::read_model_file(LAMMPS *lmp, const std::string &command,
                                                 const std::string &file,
                                                 const std::string &name, sus::PairModel &m)
{
  std::string words;
  int found = 0;
  if (lmp->comm->me == 0) {
    FILE *fp = utils::open_potential(file, lmp, nullptr);
    if (!fp)
      lmp->error->one(FLERR, "Illegal {} command: cannot open potentials file '{}'", command,
                      file);
    char line[1024];
    while (fgets(line, sizeof(line), fp)) {
      std::string text = utils::trim_comment(line);
      Tokenizer tok(text);
      if (!tok.has_next()) continue;
      if (tok.next() != name) continue;
      found = 1;
      while (tok.has_next()) words += tok.next() + " ";
    }
    fclose(fp);
  }
  MPI_Bcast(&found, 1, MPI_INT, 0, lmp->world);
  if (!found)
    lmp->error->all(FLERR, "Illegal {} command: no entry '{}' in potentials file '{}'", command,
                    name, file);
  int len = words.size();
  MPI_Bcast(&len, 1, MPI_INT, 0, lmp->world);
  words.resize(len);
  MPI_Bcast(&words[0], len, MPI_CHAR, 0, lmp->world);

  std::vector<std::string> toks = Tokenizer(words).as_vector();
  std::vector<char *> argv;
  for (auto &t : toks) argv.push_back(&t[0]);
  const int narg = argv.size();
  const int stop = parse_model(lmp, command, narg, argv.data(), 0, m);
  if (stop < narg)
    lmp->error->all(FLERR, "Illegal {} command: unknown keyword '{}' in entry '{}' of file '{}'",
                    command, argv[stop], name, file);
}

/* ----------------------------------------------------------------------
   pair_coeff I J [file <file> <entry>] <model keywords>
------------------------------------------------------------------------- */

void PairLBFSGranularSuspension::coeff(int narg, char **arg)
{
  if (narg < 3)
    error->all(FLERR,
               "Illegal pair_coeff command: expected 'pair_coeff I J [file <file> <entry>] "
               "normal hooke|hertz <k_n> ...'");
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  sus::PairModel m;
  m.normal.kn = 0.0;
  int iarg = 2;
  if (strcmp(arg[iarg], "file") == 0) {
    if (iarg + 3 > narg)
      error->all(FLERR, "Illegal pair_coeff command: file needs a file name and an entry name");
    read_model_file(lmp, "pair_coeff", arg[iarg + 1], arg[iarg + 2], m);
    iarg += 3;
  }
  iarg = parse_model(lmp, "pair_coeff", narg, arg, iarg, m);
  if (iarg < narg)
    error->all(FLERR,
               "Illegal pair_coeff command: unknown keyword '{}' (allowed: file, normal, damping, "
               "tangential, rolling, lubrication, repulsion, lubrication/form, "
               "lubrication/regularization, lubrication/contact, lubrication/prefactor)",
               arg[iarg]);
  validate_model(lmp, "pair_coeff", m);

  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      model(i, j) = m;
      model(j, i) = m;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

/* ---------------------------------------------------------------------- */

bool PairLBFSGranularSuspension::viscosity_from_fluid_fix(LAMMPS *lmp, double &value)
{
  const int ifix = lmp->modify->find_fix_by_style("^lb/freesurface");
  if (ifix < 0) return false;
  int dim = 0;
  auto *p = (double *) lmp->modify->fix[ifix]->extract("viscosity", dim);
  if (!p || dim != 0)
    lmp->error->all(FLERR,
                    "pair granular/suspension: fix {} (lb/freesurface) gives no scalar "
                    "'viscosity'",
                    lmp->modify->fix[ifix]->id);
  value = *p;
  return true;
}

/* ----------------------------------------------------------------------
   explicit-integration stability (suspension_kernels.h, stability_numbers): S < 1 is stable
   for an isolated pair; many-body contacts need margin, and a lattice fluid coupled by direct
   forcing already takes most of a density-matched grain's budget (measured limit S ~ 0.2,
   tests/stability), hence the lower thresholds with a fix lb/freesurface
------------------------------------------------------------------------- */

namespace {
constexpr double kStabilityHopeless = 1.0;         // isolated dry pair provably unstable
constexpr double kStabilityHopelessFluid = 0.3;    // measured unstable from S ~ 0.25 (direct forcing)
constexpr double kStabilityWarn = 0.5;
constexpr double kStabilityWarnFluid = 0.1;

// largest x in [0, hi] with f(x) <= target, f increasing (bisection; 0 if f(0) > target)
template <class F> double largest_below(F f, double hi, double target)
{
  if (f(0.0) > target) return 0.0;
  double lo = 0.0;
  for (int k = 0; k < 60; k++) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) <= target ? lo : hi) = mid;
  }
  return lo;
}
}    // namespace

double PairLBFSGranularSuspension::check_stability(LAMMPS *lmp, const std::string &command,
                                                   const std::string &what,
                                                   const sus::PairConstants &c,
                                                   const sus::PairGeometry &geo, double meff,
                                                   double dt, bool fatal)
{
  const sus::StabilityNumbers st = sus::stability_numbers(c, geo, meff, dt);
  const bool fluid = lmp->modify->find_fix_by_style("^lb/freesurface") >= 0;
  const double warn = fluid ? kStabilityWarnFluid : kStabilityWarn;
  const double hopeless = fluid ? kStabilityHopelessFluid : kStabilityHopeless;
  if (st.s <= warn) return st.s;

  // remedies, each alone, that bring S down to the warning threshold
  const double dt_ok = largest_below(
      [&](double x) { return sus::stability_numbers(c, geo, meff, x).s; }, dt, warn);
  std::string remedy = fmt::format("a time step <= {:.3g}", dt_ok);
  if (c.lubrication.enabled && st.c_lub > 0.0) {
    auto with_lub = [&](double scale) {
      sus::PairGeometry g = geo;
      g.xa *= scale;
      return sus::stability_numbers(c, g, meff, dt).s;
    };
    const double f = largest_below(with_lub, 1.0, warn);
    const double prefactor = f * c.lubrication.prefactor;
    if (f > 0.0) {
      // the squeeze term saturates at h~ = delta: the smallest delta that is safe
      const double dmin = c.lubrication.delta;
      auto with_delta = [&](double x) {    // x in [0, 1] maps delta .. cut_n
        sus::PairConstants cc = c;
        cc.lubrication.delta = dmin + (1.0 - x) * (c.lubrication.cut_n - dmin);
        return sus::stability_numbers(cc, geo, meff, dt).s;
      };
      const double x = largest_below(with_delta, 1.0, warn);
      const double delta_ok = dmin + (1.0 - x) * (c.lubrication.cut_n - dmin);
      remedy += fmt::format(", or lubrication delta >= {:.3g} (now {:.3g}), or "
                            "lubrication/prefactor <= {:.3g} (now {:.3g})",
                            delta_ok, dmin, prefactor, c.lubrication.prefactor);
    } else
      remedy += " (the contact/repulsion terms alone exceed it: lubrication cannot fix it)";
  }
  const std::string msg = fmt::format(
      "{}: {} is {} for explicit integration at time step {:.4g}: stability number S = {:.3g} "
      "(S = (omega dt)^2/4 + (c dt/m_eff)/2 < 1 for an isolated pair; safe below {:.3g}{}). "
      "m_eff = {:.4g}; saturated lubrication squeeze X_A(h~ = delta) dt/m_eff = {:.3g}, "
      "contact dashpot gamma dt/m_eff = {:.3g}, contact omega dt = {:.3g}, tangential omega "
      "dt = {:.3g}, repulsion omega dt = {:.3g}. Remedy: {} "
      "(docs/pair_granular_suspension.md, Stability)",
      command, what, st.s >= hopeless ? "unstable" : "close to the limit", dt, st.s, warn,
      fluid ? " with a fix lb/freesurface coupling grains by direct forcing" : "", meff,
      st.c_lub, st.c_contact, st.w_contact, st.w_tangential, st.w_repulsion, remedy);
  if (fatal && st.s >= hopeless) lmp->error->all(FLERR, msg);
  if (lmp->comm->me == 0) lmp->error->warning(FLERR, msg);
  return st.s;
}

/* ----------------------------------------------------------------------
   setup: the stability numbers of every type pair with atoms, worst case per type (largest
   radius, smallest mass), at the time step of this run
------------------------------------------------------------------------- */

void PairLBFSGranularSuspension::setup()
{
  if (update->whichflag != 1) return;    // minimisation: no time step
  const int n = atom->ntypes;
  std::vector<double> mloc(n + 1, BIG_MASS), mmin(n + 1, BIG_MASS);
  const double *rmass = atom->rmass;
  const int *type = atom->type;
  for (int i = 0; i < atom->nlocal; i++) mloc[type[i]] = MIN(mloc[type[i]], rmass[i]);
  MPI_Allreduce(&mloc[1], &mmin[1], n, MPI_DOUBLE, MPI_MIN, world);
  const bool fatal = update->nsteps > 0;
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) {
      if (mmin[i] >= BIG_MASS || mmin[j] >= BIG_MASS || maxrad[i] <= 0.0 || maxrad[j] <= 0.0)
        continue;
      const sus::PairConstants &c = consts[i * ntp1 + j];
      const double meff = mmin[i] * mmin[j] / (mmin[i] + mmin[j]);
      check_stability(lmp, "Pair granular/suspension",
                      fmt::format("type pair {} {} (radii {:.4g} {:.4g})", i, j, maxrad[i],
                                  maxrad[j]),
                      c, sus::pair_geometry(c.lubrication, maxrad[i], maxrad[j]), meff,
                      update->dt, fatal);
    }
}

void PairLBFSGranularSuspension::init_style()
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR,
               "Pair granular/suspension requires atom attributes radius, rmass, omega, torque "
               "(atom_style sphere)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "Pair granular/suspension requires ghost atoms store velocity "
                      "(comm_modify vel yes)");

  const int n = atom->ntypes;
  int need_viscosity = 0;
  any_rolling = 0;
  beyond_contact = 0;
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) {
      // mixed pairs are checked in init_one; their flags follow the i-i and j-j models
      const sus::PairModel &a = setflag[i][j] ? model(i, j) : model(i, i);
      if (a.lubrication.enabled) need_viscosity = 1;
      if (a.rolling.enabled) any_rolling = 1;
      if (a.beyond_contact()) beyond_contact = 1;
    }

  // viscosity: from the fluid when there is one, else from the keyword; never both differing
  double fluid = 0.0;
  const bool have_fluid = viscosity_from_fluid_fix(lmp, fluid);
  if (have_fluid && viscosity_set && std::fabs(fluid - viscosity_keyword) > 1e-12 * fluid)
    error->all(FLERR,
               "Pair granular/suspension: viscosity {} on the pair_style line differs from the "
               "fluid's {} (fix lb/freesurface); give one of them only",
               viscosity_keyword, fluid);
  mu_f = have_fluid ? fluid : (viscosity_set ? viscosity_keyword : 0.0);
  if (need_viscosity && !(mu_f > 0.0))
    error->all(FLERR,
               "Pair granular/suspension: lubrication needs the fluid viscosity: give "
               "'pair_style granular/suspension viscosity <mu_f>' or define a fix lb/freesurface");

  // history: tangential spring (3), rolling spring (3 more); the rolling spring keeps its sign
  // when the pair is seen from the other atom
  size_history = any_rolling ? 6 : 3;
  nondefault_history_transfer = any_rolling;

  // cutoff-based list when anything acts at positive gaps, else the size-based one
  int irequest = neighbor->request(this, instance_me);
  neighbor->requests[irequest]->size = beyond_contact ? 0 : 1;
  neighbor->requests[irequest]->history = 1;

  dt = update->dt;

  if (fix_history == nullptr) {
    auto cmd = fmt::format("{} all NEIGH_HISTORY {}", history_id, size_history);
    fix_history = (FixNeighHistory *) modify->replace_fix(history_id + "_DUMMY", cmd, 1);
    fix_history->pair = this;
  } else {
    const int ifix = modify->find_fix(history_id);
    if (ifix < 0) error->all(FLERR, "Could not find pair fix neigh history ID");
    fix_history = (FixNeighHistory *) modify->fix[ifix];
  }
  if (size_history > history_fix_size && history_fix_size > 0)
    error->all(FLERR,
               "Pair granular/suspension: rolling was switched on after the first run; "
               "define it before the first run (the history fix keeps its size)");
  if (history_fix_size == 0) history_fix_size = size_history;
  size_history = history_fix_size;

  // largest radius per type, for the per-type cutoffs
  std::vector<double> onerad(n + 1, 0.0);
  double *radius = atom->radius;
  int *type = atom->type;
  for (int i = 0; i < atom->nlocal; i++) onerad[type[i]] = MAX(onerad[type[i]], radius[i]);
  MPI_Allreduce(&onerad[1], &maxrad[1], n, MPI_DOUBLE, MPI_MAX, world);
}

/* ---------------------------------------------------------------------- */

double PairLBFSGranularSuspension::init_one(int i, int j)
{
  if (setflag[i][j] == 0) {
    if (!setflag[i][i] || !setflag[j][j])
      error->all(FLERR, "All pair coeffs are not set (pair granular/suspension {} {})", i, j);
    const sus::PairModel &a = model(i, i), &b = model(j, j);
    const bool same_choices = a.normal.model == b.normal.model &&
        a.normal.damping == b.normal.damping && a.tangential.enabled == b.tangential.enabled &&
        a.rolling.enabled == b.rolling.enabled && a.lubrication.enabled == b.lubrication.enabled &&
        a.lubrication.form == b.lubrication.form && a.lubrication.reg == b.lubrication.reg &&
        a.lubrication.in_contact == b.lubrication.in_contact &&
        a.repulsion.enabled == b.repulsion.enabled;
    if (!same_choices)
      error->all(FLERR,
                 "Pair granular/suspension: types {} and {} use different sub-models, so their "
                 "coefficients cannot be mixed; set pair_coeff {} {} explicitly",
                 i, j, i, j);
    // mixing: geometric mean for stiffnesses, dashpots, friction, forces; arithmetic for lengths
    sus::PairModel m = a;
    m.normal.kn = mix_geom(a.normal.kn, b.normal.kn);
    m.normal.damp = mix_geom(a.normal.damp, b.normal.damp);
    m.tangential.kt = mix_geom(a.tangential.kt, b.tangential.kt);
    m.tangential.gammat = mix_geom(a.tangential.gammat, b.tangential.gammat);
    m.tangential.mu = mix_geom(a.tangential.mu, b.tangential.mu);
    m.rolling.kr = mix_geom(a.rolling.kr, b.rolling.kr);
    m.rolling.gammar = mix_geom(a.rolling.gammar, b.rolling.gammar);
    m.rolling.mur = mix_geom(a.rolling.mur, b.rolling.mur);
    m.lubrication.delta = mix_arith(a.lubrication.delta, b.lubrication.delta);
    m.lubrication.cut_n = mix_arith(a.lubrication.cut_n, b.lubrication.cut_n);
    m.lubrication.cut_t = mix_arith(a.lubrication.cut_t, b.lubrication.cut_t);
    m.lubrication.cut_r = mix_arith(a.lubrication.cut_r, b.lubrication.cut_r);
    m.lubrication.prefactor = mix_geom(a.lubrication.prefactor, b.lubrication.prefactor);
    m.repulsion.fr = mix_geom(a.repulsion.fr, b.repulsion.fr);
    m.repulsion.lambda = mix_arith(a.repulsion.lambda, b.repulsion.lambda);
    m.repulsion.cut = mix_arith(a.repulsion.cut, b.repulsion.cut);
    model(i, j) = m;
  }
  model(j, i) = model(i, j);
  consts[i * ntp1 + j] = consts[j * ntp1 + i] = sus::pair_constants(model(i, j), mu_f);
  block_class_valid = 0;
  geom[i * ntp1 + j] = geom[j * ntp1 + i] = sus::PairGeometry();    // radii -1: not cached

  double radi = maxrad[i], radj = maxrad[j];
  if (radi == 0.0 || radj == 0.0) {
    // no atom of this type yet: use the largest radius of any type
    double big = 0.0;
    for (int k = 1; k <= atom->ntypes; k++) big = MAX(big, maxrad[k]);
    if (radi == 0.0) radi = big;
    if (radj == 0.0) radj = big;
  }
  return radi + radj + model(i, j).reach();
}

/* ---------------------------------------------------------------------- */

void PairLBFSGranularSuspension::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (list->inum == 0) return;
  // the loop instantiated for [newton_pair][evflag]
  using Loop = void (PairLBFSGranularSuspension::*)();
  static constexpr Loop blocked[2][2] = {{&PairLBFSGranularSuspension::eval_blocked<0, 0>,
                                          &PairLBFSGranularSuspension::eval_blocked<0, 1>},
                                         {&PairLBFSGranularSuspension::eval_blocked<1, 0>,
                                          &PairLBFSGranularSuspension::eval_blocked<1, 1>}};
  static constexpr Loop scalar[2][2] = {{&PairLBFSGranularSuspension::eval<0, 0>,
                                         &PairLBFSGranularSuspension::eval<0, 1>},
                                        {&PairLBFSGranularSuspension::eval<1, 0>,
                                         &PairLBFSGranularSuspension::eval<1, 1>}};
  const int newton = force->newton_pair ? 1 : 0, ev = evflag ? 1 : 0;
  if (beyond_contact) {
    if (!block_class_valid) build_block_classes();
    (this->*blocked[newton][ev])();
  } else {
    (this->*scalar[newton][ev])();
  }
}

/* ----------------------------------------------------------------------
   the pair loop: per-type-pair constants from init_one, the radius-dependent lubrication
   factors cached per type pair (recomputed, by the same function, whenever the radii differ
   from the cached ones, so the result never depends on the cache), flat copies of the
   per-atom arrays, forces on i accumulated locally
------------------------------------------------------------------------- */

template <int NEWTON_PAIR, int EVFLAG> void PairLBFSGranularSuspension::eval()
{
  const bool update_history = !update->setupflag;

  const double *const x = atom->x[0];
  const double *const v = atom->v[0];
  const double *const omega = atom->omega[0];
  double *const f = atom->f[0];
  double *const torque = atom->torque[0];
  const double *const radius = atom->radius;
  const double *const rmass = atom->rmass;
  const int *const type = atom->type;
  const int nlocal = atom->nlocal;
  const int nh = size_history;

  const int inum = list->inum;
  const int *const ilist = list->ilist;
  const int *const numneigh = list->numneigh;
  int **const firstneigh = list->firstneigh;
  int **const firsttouch = fix_history->firstflag;
  double **const firsthistory = fix_history->firstvalue;

  sus::PairInput in;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    int *const touch = firsttouch[i];
    double *const allhistory = firsthistory[i];
    const int *const jlist = firstneigh[i];
    const int jnum = numneigh[i];
    const sus::PairConstants *const crow = &consts[itype * ntp1];
    sus::PairGeometry *const grow = &geom[itype * ntp1];
    const double xi = x[3 * i], yi = x[3 * i + 1], zi = x[3 * i + 2];
    const double radi = radius[i];
    in.a1 = radi;
    in.v1 = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
    in.w1 = {omega[3 * i], omega[3 * i + 1], omega[3 * i + 2]};
    sus::Vec3 fi, ti;

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      double *const hist = &allhistory[nh * jj];
      const double delx = xi - x[3 * j];
      const double dely = yi - x[3 * j + 1];
      const double delz = zi - x[3 * j + 2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      const sus::PairConstants &c = crow[jtype];
      const double radj = radius[j];
      const double reach = radi + radj + c.reach;
      if (rsq >= reach * reach) {
        touch[jj] = 0;
        sus::reset_history(c, hist);
        continue;
      }
      sus::PairGeometry &g = grow[jtype];
      if (g.a1 != radi || g.a2 != radj) g = sus::pair_geometry(c.lubrication, radi, radj);
      in.a2 = radj;
      in.d = {delx, dely, delz};
      in.v2 = {v[3 * j], v[3 * j + 1], v[3 * j + 2]};
      in.w2 = {omega[3 * j], omega[3 * j + 1], omega[3 * j + 2]};
      // the effective mass enters only the restitution dashpot
      in.meff = (c.normal.damping == sus::DampingModel::Restitution)
          ? rmass[i] * rmass[j] / (rmass[i] + rmass[j])
          : 0.0;
      const sus::PairOutput o = sus::evaluate_pair(c, g, in, hist, dt, update_history);
      touch[jj] = o.touching ? 1 : 0;

      fi = fi + o.f1;
      ti = ti + o.t1;
      if (NEWTON_PAIR || j < nlocal) add_to_j(f, torque, j, o);
      if (EVFLAG)
        ev_tally_xyz(i, j, nlocal, NEWTON_PAIR, o.energy, 0.0, o.f1.x, o.f1.y, o.f1.z, delx, dely,
                     delz);
    }
    f[3 * i] += fi.x;
    f[3 * i + 1] += fi.y;
    f[3 * i + 2] += fi.z;
    torque[3 * i] += ti.x;
    torque[3 * i + 1] += ti.y;
    torque[3 * i + 2] += ti.z;
  }
}

/* ----------------------------------------------------------------------
   type pairs whose constants evaluate_block reads are equal share a class (the lowest index
   among them), so that their pairs can share a block
------------------------------------------------------------------------- */

void PairLBFSGranularSuspension::build_block_classes()
{
  const int n = ntp1 * ntp1;
  block_class.assign(n, 0);
  for (int k = 0; k < n; k++) {
    block_class[k] = k;
    for (int l = 0; l < k; l++)
      if (sus::same_block_constants(consts[k], consts[l])) {
        block_class[k] = block_class[l];
        break;
      }
  }
  block_class_valid = 1;
  flat.ncalls = -1;    // the segments carry the classes
}

/* ----------------------------------------------------------------------
   eval_blocked()'s segments: the neighbour list in list order, cut where the block class
   changes and every PairBlock::kSize pairs, without the dormant pairs (gap > reach + margin
   now; their history is reset if they were touching). A dormant pair gets exactly zero force
   from the kernel, so leaving it out changes no bit of the result, as long as it stays out
   of reach: flat_pairs_valid() checks that every step.
------------------------------------------------------------------------- */

void PairLBFSGranularSuspension::build_flat_pairs()
{
  const int inum = list->inum;
  const int *const ilist = list->ilist;
  const int *const numneigh = list->numneigh;
  int **const firstneigh = list->firstneigh;
  int **const firsttouch = fix_history->firstflag;
  double **const firsthistory = fix_history->firstvalue;
  const int *const type = atom->type;
  const double *const x = atom->x[0];
  const double *const radius = atom->radius;
  const int nall = atom->nlocal + atom->nghost;
  bigint total = 0;
  for (int ii = 0; ii < inum; ii++) total += numneigh[ilist[ii]];
  if (total > MAXSMALLINT)
    error->one(FLERR, "Pair granular/suspension: more than {} neighbour pairs on one rank",
               MAXSMALLINT);
  // a quarter of the skin: the list itself stays valid until some atom moves skin/2, this
  // until one moves margin/2 = skin/8 (then rebuilt, one pass over the list)
  flat.margin = 0.25 * neighbor->skin;
  flat.i.resize(total);
  flat.j.resize(total);
  flat.jj.resize(total);
  flat.seg_begin.clear();
  flat.seg_class.clear();
  constexpr int B = sus::PairBlock::kSize;
  constexpr double slack = 1.0 + 1e-9;    // far beyond the round-off of the distance
  int k = 0, seg_n = 0, cls_of_seg = -1;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const int *const clsrow = &block_class[itype * ntp1];
    const sus::PairConstants *const crow = &consts[itype * ntp1];
    const int *const jlist = firstneigh[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = x[3 * i] - x[3 * j], dy = x[3 * i + 1] - x[3 * j + 1],
                   dz = x[3 * i + 2] - x[3 * j + 2];
      const sus::PairConstants &c = crow[type[j]];
      const double far = (radius[i] + radius[j] + c.reach + flat.margin) * slack;
      if (dx * dx + dy * dy + dz * dz > far * far) {
        int &touch = firsttouch[i][jj];
        if (touch) reset_if_touching(c, touch, &firsthistory[i][size_history * jj]);
        continue;
      }
      const int cls = clsrow[type[j]];
      if (cls != cls_of_seg || seg_n == B) {
        flat.seg_begin.push_back(k);
        flat.seg_class.push_back(cls);
        cls_of_seg = cls;
        seg_n = 0;
      }
      flat.i[k] = i;
      flat.j[k] = j;
      flat.jj[k] = jj;
      seg_n++;
      k++;
    }
  }
  flat.seg_begin.push_back(k);
  flat.x0.assign(x, x + 3 * nall);
  flat.r0.assign(radius, radius + nall);
  flat.ncalls = neighbor->ncalls;
  flat.list = list;
  flat.inum = inum;
  flat.nall = nall;
}

/* ----------------------------------------------------------------------
   may the flat pairs be used this step? The same list, the same atoms, no radius changed and
   no atom (local or ghost) more than margin/2 from its position at the build: then a pair's
   gap shrank by less than the margin, so a dormant pair is still beyond reach.
------------------------------------------------------------------------- */

bool PairLBFSGranularSuspension::flat_pairs_valid() const
{
  if (flat.ncalls != neighbor->ncalls || flat.list != list || flat.inum != list->inum ||
      flat.nall != atom->nlocal + atom->nghost)
    return false;
  const double *const x = atom->x[0];
  const double *const radius = atom->radius;
  const double *const x0 = flat.x0.data();
  const double *const r0 = flat.r0.data();
  const int nall = flat.nall;
  double dmax = 0.0;
  int radius_changed = 0;
  for (int a = 0; a < nall; a++) {
    const double dx = x[3 * a] - x0[3 * a], dy = x[3 * a + 1] - x0[3 * a + 1],
                 dz = x[3 * a + 2] - x0[3 * a + 2];
    dmax = MAX(dmax, dx * dx + dy * dy + dz * dz);
    radius_changed |= (radius[a] != r0[a]);
  }
  const double half = 0.5 * flat.margin;
  return !radius_changed && dmax < half * half;
}

/* ----------------------------------------------------------------------
   the pair loop when a model acts beyond contact (lubrication, repulsion): most listed pairs
   then interact, and the per-pair chain distance -> log -> resistances -> forces is latency
   bound in a scalar loop. So the listed pairs (less the dormant ones, build_flat_pairs) are
   taken in blocks (structure of arrays, across atoms i), the beyond-contact forces of a whole
   block are computed by the vectorised sus::evaluate_block, and a scalar pass adds the
   contact part of the touching pairs (sus::contact_forces, as in evaluate_pair), resets the
   history of the others and scatters the forces in list order (the same order of additions
   as eval()).
------------------------------------------------------------------------- */

template <int NEWTON_PAIR, int EVFLAG> void PairLBFSGranularSuspension::eval_blocked()
{
  const bool update_history = !update->setupflag;

  const double *const x = atom->x[0];
  double *const f = atom->f[0];
  double *const torque = atom->torque[0];
  const double *const radius = atom->radius;
  const double *const rmass = atom->rmass;
  const int *const type = atom->type;
  const int nlocal = atom->nlocal;
  const int nh = size_history;
  sus::AtomArrays at;
  at.x = x;
  at.v = atom->v[0];
  at.omega = atom->omega[0];
  at.radius = radius;

  int **const firsttouch = fix_history->firstflag;
  double **const firsthistory = fix_history->firstvalue;
  const sus::PairConstants *const cst = consts.data();
  const int ntp = ntp1;

  // the block kernel of the SIMD level chosen at run time (suspension_block.h)
  const sus::BlockKernels &kernel = sus::block_kernels();
  if (!block) block.reset(new sus::PairBlock);
  sus::PairBlock &b = *block;
  constexpr int B = sus::PairBlock::kSize;
  int bjj[B];    // position in i's neighbour list (touch flag, history)

  // running sums on the current atom i, carried from block to block (flushed when i changes,
  // as eval() does at list end)
  int carry_i = -1;
  sus::Vec3 carry_fi, carry_ti;

  // The kernel and pass 3 on the n pairs of b, all of block class cls. Everything the pair
  // loop updates is a local here: captured by reference (through the closure) the running
  // sums and the array pointers were stored and reloaded on every pair, since the stores into
  // f and torque might alias them. Not inlined: inlined, the vector kernel's register pressure
  // made the loop around it keep its invariants on the stack (measured with the former
  // distance pass there).
  auto flush = [&](const int n, const int cls) LBFS_NOINLINE {
    kernel.evaluate(cst[cls], at, b, n);    // stages d = x_i - x_j, u, spins; then the block
    double *const fl = f, *const tq = torque;
    int cur_i = carry_i;
    sus::Vec3 fi = carry_fi, ti = carry_ti;
    int *touch_i = (cur_i >= 0) ? firsttouch[cur_i] : nullptr;
    double *hist_i = (cur_i >= 0) ? firsthistory[cur_i] : nullptr;
    const sus::PairConstants *crow_i = (cur_i >= 0) ? &cst[type[cur_i] * ntp] : nullptr;
    for (int p = 0; p < n; p++) {
      const int i = b.i[p], j = b.j[p], jj = bjj[p];
      if (i != cur_i) {
        if (cur_i >= 0) {
          fl[3 * cur_i] += fi.x;
          fl[3 * cur_i + 1] += fi.y;
          fl[3 * cur_i + 2] += fi.z;
          tq[3 * cur_i] += ti.x;
          tq[3 * cur_i + 1] += ti.y;
          tq[3 * cur_i + 2] += ti.z;
        }
        cur_i = i;
        fi = sus::Vec3{};
        ti = sus::Vec3{};
        touch_i = firsttouch[i];
        hist_i = firsthistory[i];
        crow_i = &cst[type[i] * ntp];
      }
      int &touch = touch_i[jj];
      sus::PairOutput o;
      if (b.h[p] >= 0.0) {
        // open: what complete_block_pair does, but the history is only zeroed when the pair
        // was touching (see reset_if_touching)
        o.f1 = {b.fx[p], b.fy[p], b.fz[p]};
        o.t1 = {b.t1x[p], b.t1y[p], b.t1z[p]};
        o.t2 = {b.t2x[p], b.t2y[p], b.t2z[p]};
        o.energy = b.energy[p];
        if (touch) reset_if_touching(crow_i[type[j]], touch, &hist_i[nh * jj]);
      } else {
        const sus::PairConstants &c = crow_i[type[j]];
        double *const hist = &hist_i[nh * jj];
        // the effective mass only enters the restitution dashpot
        const double meff = (c.normal.damping == sus::DampingModel::Restitution)
            ? rmass[i] * rmass[j] / (rmass[i] + rmass[j])
            : 0.0;
        o = sus::complete_block_pair(c, at, b, p, meff, hist, dt, update_history);
        touch = 1;
      }
      fi = fi + o.f1;
      ti = ti + o.t1;
      if (NEWTON_PAIR || j < nlocal) add_to_j(fl, tq, j, o);
      if (EVFLAG)
        ev_tally_xyz(i, j, nlocal, NEWTON_PAIR, o.energy, 0.0, o.f1.x, o.f1.y, o.f1.z,
                     b.dx[p], b.dy[p], b.dz[p]);
    }
    carry_i = cur_i;
    carry_fi = fi;
    carry_ti = ti;
  };

  // The blocks are the neighbour list in list order without its dormant pairs
  // (build_flat_pairs), so no pass over the list precedes the kernel: d = x_i - x_j is staged
  // with the velocities, and a pair that is beyond reach but not dormant gets exact zeros
  // from the kernel's selects (it is completed as any open pair, its history reset if it was
  // touching).
  if (!flat_pairs_valid()) build_flat_pairs();
  const int nseg = static_cast<int>(flat.seg_class.size());
  for (int s = 0; s < nseg; s++) {
    const int begin = flat.seg_begin[s], n = flat.seg_begin[s + 1] - begin;
    std::memcpy(b.i, &flat.i[begin], n * sizeof(int));
    std::memcpy(b.j, &flat.j[begin], n * sizeof(int));
    std::memcpy(bjj, &flat.jj[begin], n * sizeof(int));
    flush(n, flat.seg_class[s]);
  }
  if (carry_i >= 0) {
    f[3 * carry_i] += carry_fi.x;
    f[3 * carry_i + 1] += carry_fi.y;
    f[3 * carry_i + 2] += carry_fi.z;
    torque[3 * carry_i] += carry_ti.x;
    torque[3 * carry_i + 1] += carry_ti.y;
    torque[3 * carry_i + 2] += carry_ti.z;
  }
}

/* ----------------------------------------------------------------------
   the rolling spring keeps its sign from the other atom's view, the tangential one flips
------------------------------------------------------------------------- */

void PairLBFSGranularSuspension::transfer_history(double *source, double *target)
{
  for (int k = 0; k < 3; k++) target[k] = -source[k];
  for (int k = 3; k < size_history; k++) target[k] = source[k];
}

/* ---------------------------------------------------------------------- */

double PairLBFSGranularSuspension::single(int i, int j, int itype, int jtype, double rsq,
                                          double /*factor_coul*/, double /*factor_lj*/,
                                          double &fforce)
{
  for (int k = 0; k < single_extra; k++) svector[k] = 0.0;
  fforce = 0.0;
  const sus::PairModel &m = model(itype, jtype);
  double *radius = atom->radius;
  const double reach = radius[i] + radius[j] + m.reach();
  if (rsq >= reach * reach) return 0.0;

  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  double *rmass = atom->rmass;
  sus::PairInput in;
  in.a1 = radius[i];
  in.a2 = radius[j];
  in.d = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
  in.v1 = {v[i][0], v[i][1], v[i][2]};
  in.v2 = {v[j][0], v[j][1], v[j][2]};
  in.w1 = {omega[i][0], omega[i][1], omega[i][2]};
  in.w2 = {omega[j][0], omega[j][1], omega[j][2]};
  in.meff = rmass[i] * rmass[j] / (rmass[i] + rmass[j]);

  // the stored history of this pair: search i's neighbours, starting after the last hit
  double hist[sus::PairModel::kHistory] = {};
  const int jnum = list->numneigh[i];
  int *jlist = list->firstneigh[i];
  double *allhistory = fix_history->firstvalue[i];
  for (int jj = 0; jj < jnum; jj++) {
    neighprev++;
    if (neighprev >= jnum) neighprev = 0;
    if ((jlist[neighprev] & NEIGHMASK) == j) {
      for (int k = 0; k < size_history; k++) hist[k] = allhistory[size_history * neighprev + k];
      break;
    }
  }
  const sus::PairConstants &c = consts[itype * ntp1 + jtype];
  const sus::PairOutput o =
      sus::evaluate_pair(c, sus::pair_geometry(c.lubrication, in.a1, in.a2), in, hist, dt, false);
  const double r = std::sqrt(rsq);
  const sus::Vec3 n = (1.0 / r) * in.d;
  fforce = sus::dot(o.f1, n) / r;
  svector[0] = o.fn_contact;
  svector[1] = o.gap;
  svector[2] = sus::norm(o.ft);
  svector[3] = o.ft.x;
  svector[4] = o.ft.y;
  svector[5] = o.ft.z;
  svector[6] = o.f1.x;
  svector[7] = o.f1.y;
  svector[8] = o.f1.z;
  svector[9] = sus::dot(o.f_lubrication, n);
  return o.energy;
}

/* ----------------------------------------------------------------------
   restart: settings, then per type pair setflag and the model as raw bytes
------------------------------------------------------------------------- */

void PairLBFSGranularSuspension::write_restart_settings(FILE *fp)
{
  fwrite(&RESTART_VERSION, sizeof(int), 1, fp);
  fwrite(&viscosity_set, sizeof(int), 1, fp);
  fwrite(&viscosity_keyword, sizeof(double), 1, fp);
}

void PairLBFSGranularSuspension::read_restart_settings(FILE *fp)
{
  int version = 0;
  if (comm->me == 0) {
    utils::sfread(FLERR, &version, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, &viscosity_set, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, &viscosity_keyword, sizeof(double), 1, fp, nullptr, error);
  }
  MPI_Bcast(&version, 1, MPI_INT, 0, world);
  if (version != RESTART_VERSION)
    error->all(FLERR, "Pair granular/suspension: restart file layout {} is not the supported {}",
               version, RESTART_VERSION);
  MPI_Bcast(&viscosity_set, 1, MPI_INT, 0, world);
  MPI_Bcast(&viscosity_keyword, 1, MPI_DOUBLE, 0, world);
}

void PairLBFSGranularSuspension::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) fwrite(&model(i, j), sizeof(sus::PairModel), 1, fp);
    }
}

void PairLBFSGranularSuspension::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        if (me == 0)
          utils::sfread(FLERR, &model(i, j), sizeof(sus::PairModel), 1, fp, nullptr, error);
        MPI_Bcast(&model(i, j), sizeof(sus::PairModel), MPI_BYTE, 0, world);
        model(j, i) = model(i, j);
      }
    }
}

/* ---------------------------------------------------------------------- */

void PairLBFSGranularSuspension::reset_dt()
{
  dt = update->dt;
}

double PairLBFSGranularSuspension::memory_usage()
{
  const double flat_bytes = sizeof(int) *
          (flat.i.capacity() + flat.j.capacity() + flat.jj.capacity() +
           flat.seg_begin.capacity() + flat.seg_class.capacity()) +
      sizeof(double) * (flat.x0.capacity() + flat.r0.capacity());
  return (double) models.size() *
      (sizeof(sus::PairModel) + sizeof(sus::PairConstants) + sizeof(sus::PairGeometry)) +
      flat_bytes + (block ? sizeof(sus::PairBlock) : 0);
}

double PairLBFSGranularSuspension::atom2cut(int i)
{
  double reach = 0.0;
  for (const auto &m : models) reach = MAX(reach, m.reach());
  return 2.0 * atom->radius[i] + reach;
}

double PairLBFSGranularSuspension::radii2cut(double r1, double r2)
{
  double reach = 0.0;
  for (const auto &m : models) reach = MAX(reach, m.reach());
  return r1 + r2 + reach;
}

void *PairLBFSGranularSuspension::extract(const char *str, int &dim)
{
  dim = 0;
  if (strcmp(str, "viscosity") == 0) return (void *) &mu_f;
  return nullptr;
}
