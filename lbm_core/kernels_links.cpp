// Compiled once per SIMD level (lbm_core/simd.h): everything below the includes is this
// copy's, in namespace lbfs::LBFS_SIMD_NS; kernels_dispatch.cpp calls the copy of the level
// chosen at run time. This unit: the links of box-wall ghosts (listed once, then
// prefilled row by row) and the general cell, link by link (interface mass exchange, gas
// reconstruction, walls, moving and static solids).
#include "kernels_copy.h"

LBFS_SIMD_TARGET_BEGIN
namespace lbfs {
namespace LBFS_SIMD_NS {

namespace {

// Class of an interface cell for Thuerey's modified mass exchange.
inline int fs_class(std::uint16_t fl)
{
  const bool no_liq = fl & state::kNoLiquidNb, no_gas = fl & state::kNoGasNb;
  if (no_liq && !no_gas) return 1;    // should empty
  if (no_gas && !no_liq) return 2;    // should fill
  return 0;
}

// Mass flowing into x across one interface-interface link (Thuerey 2007, table 4.1).
inline double exchange_ii(int cx, int cs, double in, double out)
{
  if (cx == cs) return in - out;
  if (cx == 0) return cs == 1 ? in : -out;
  if (cx == 1) return -out;
  return in;    // cx == 2
}

inline int dir_of(int cx, int cy, int cz)
{
  for (int i = 0; i < kQ; ++i)
    if (kCx[i] == cx && kCy[i] == cy && kCz[i] == cz) return i;
  return -1;
}

struct DirTable {
  int flip[8][kQ];    // flip[mask][i]: direction i with the components in mask (bit d) negated
  DirTable()
  {
    for (int m = 0; m < 8; ++m)
      for (int i = 0; i < kQ; ++i)
        flip[m][i] = dir_of((m & 1) ? -kCx[i] : kCx[i], (m & 2) ? -kCy[i] : kCy[i],
                            (m & 4) ? -kCz[i] : kCz[i]);
  }
};
const DirTable kDirs;

// Momentum to a box wall: each component goes to the face of its axis if the source lies
// beyond that face, else to the first face the source lies beyond (edges are split by axis).
// Returns the face-force slot (3 * face + component) of component d.
inline int face_slot(int mask_out, const int gs[3], int d)
{
  int first = -1;
  for (int k = 0; k < 3; ++k)
    if (mask_out & (1 << k)) {
      first = k;
      break;
    }
  const int ax = (mask_out & (1 << d)) ? d : first;
  return 3 * (2 * ax + (gs[ax] < 0 ? 0 : 1)) + d;
}
inline void add_face(double *face_force, int mask_out, const int gs[3], const double mom[3])
{
  for (int d = 0; d < 3; ++d) face_force[face_slot(mask_out, gs, d)] += mom[d];
}

// Free slip: the population entering through a link in direction i from a wall ghost beyond
// the faces in `outside` comes, by specular reflection over the free-slip axes, from the cell
// at offset m of the receiver, in direction *im.
inline void free_slip_mirror(const DomainSpec &dom, int outside, const int gs[3], int i, int *im, int m[3])
{
  int mask = 0;
  for (int d = 0; d < 3; ++d)
    if ((outside & (1 << d)) && dom.faces[2 * d + (gs[d] < 0 ? 0 : 1)] == FaceType::kFreeSlip) mask |= 1 << d;
  *im = kDirs.flip[mask][i];
  m[0] = (mask & 1) ? 0 : -kCx[i];
  m[1] = (mask & 2) ? 0 : -kCy[i];
  m[2] = (mask & 4) ? 0 : -kCz[i];
}

// A link into fluid cell c (local lx, ly, lz) in direction i from a static box-wall cell of type
// ts beyond the faces in `outside` (global coordinates gs): the population that enters c.
// general_cell uses it; prefill_row_walls finds the same from the link list of
// build_wall_links (and counts the link's momentum), so a cell gets the same value either way.
struct WallLink {
  double f = 0.0;
  bool mirrored = false;    // free slip: f came from fluid cell `mirror` through the mirror
  std::size_t mirror = 0;
};
template <class S>
inline WallLink box_wall_link(const Block &b, const S *a, std::size_t c, int lx, int ly, int lz, int i,
                              std::uint8_t ts, int outside, const int gs[3])
{
  const std::size_t n = b.ncells();
  WallLink w;
  if (ts == kFreeSlipWall) {
    // Specular reflection: mirror the free-slip axes back onto our own plane.
    int im, m[3];
    free_slip_mirror(b.domain(), outside, gs, i, &im, m);
    const std::size_t sm = b.index(lx + m[0], ly + m[1], lz + m[2]);
    if (is_fluid(b.type(sm))) {
      w.f = load_pdf(a, n, im, sm);
      w.mirrored = true;
      w.mirror = sm;
      return w;
    }
    // Mirror source not fluid (corner with a no-slip face): fall back to bounce-back.
  }
  w.f = load_pdf(a, n, opposite(i), c);    // what left c towards the wall comes back
  return w;
}

}    // namespace

// Lists every link from a box-wall ghost cell s into the block (receiver c = s + c_i), grouped
// by the receiver's row, in the order x, then direction: Block::wall_links (see block.h).
void build_wall_links(Block &b)
{
  const Int3 e = b.extent(), off = b.offset();
  const DomainSpec &dom = b.domain();
  // Directions whose source lies beyond the block for a cell on the given sides (k = sx + 3 sy
  // + 9 sz; side 0 inside, 1 at the low end, 2 at the high end), in ascending order.
  int cn[27], cdir[27][kQ];
  for (int k = 0; k < 27; ++k) {
    cn[k] = 0;
    const int side[3] = {k % 3, (k / 3) % 3, k / 9};
    for (int i = 1; i < kQ; ++i) {
      const int c[3] = {kCx[i], kCy[i], kCz[i]};
      bool out = false;
      for (int d = 0; d < 3; ++d) out = out || (side[d] == 1 && c[d] == 1) || (side[d] == 2 && c[d] == -1);
      if (out) cdir[k][cn[k]++] = i;
    }
  }
  const bool thin = e.x < 2 || e.y < 2 || e.z < 2;    // a cell at both ends of an axis
  auto side = [](int v, int ext) { return v == 0 ? 1 : (v == ext - 1 ? 2 : 0); };
  b.wall_links.clear();
  b.wall_link_rows.assign(static_cast<std::size_t>(e.y) * e.z + 1, 0);
  auto visit = [&](int x, int y, int z) {
    const int k = side(x, e.x) + 3 * side(y, e.y) + 9 * side(z, e.z);
    const int nd = thin ? kQ - 1 : cn[k];
    for (int m = 0; m < nd; ++m) {
      const int i = thin ? m + 1 : cdir[k][m];
      const int sx = x - kCx[i], sy = y - kCy[i], sz = z - kCz[i];
      if (b.is_interior(sx, sy, sz)) continue;
      const std::size_t s = b.index(sx, sy, sz);
      const std::uint8_t ts = b.type(s);
      if (!is_box_wall_type(ts)) continue;
      const int gs[3] = {off.x + sx, off.y + sy, off.z + sz};
      const int outside = outside_axes(dom, gs);
      if (!outside) continue;
      Block::WallLinkRec r{};
      r.s = s;
      r.c = b.index(x, y, z);
      r.sm = r.c;
      r.i = static_cast<std::uint8_t>(i);
      r.io = static_cast<std::uint8_t>(opposite(i));
      r.im = r.i;
      r.ts = ts;
      if (ts == kFreeSlipWall) {    // as box_wall_link
        int im, mo[3];
        free_slip_mirror(dom, outside, gs, i, &im, mo);
        r.im = static_cast<std::uint8_t>(im);
        r.sm = b.index(x + mo[0], y + mo[1], z + mo[2]);
      }
      for (int d = 0; d < 3; ++d) r.face[d] = static_cast<std::uint8_t>(face_slot(outside, gs, d));
      b.wall_links.push_back(r);
    }
  };
  for (int z = 0; z < e.z; ++z)
    for (int y = 0; y < e.y; ++y) {
      if (y == 0 || z == 0 || y == e.y - 1 || z == e.z - 1) {
        for (int x = 0; x < e.x; ++x) visit(x, y, z);
      } else {
        visit(0, y, z);
        if (e.x > 1) visit(e.x - 1, y, z);
      }
      b.wall_link_rows[static_cast<std::size_t>(y) + static_cast<std::size_t>(e.y) * z + 1] =
          static_cast<std::uint32_t>(b.wall_links.size());
    }
}

// For the fluid cells of row ri next to a box wall: writes into each box-wall ghost slot (i, s)
// they pull from the population they receive (bounce-back or free-slip mirror, as
// box_wall_link) and adds the link's momentum to ff (this row's face forces). A wall slot is
// read only by s + c_i, so after this the fast SIMD path treats liquid next to a wall like bulk
// liquid; doing it row by row inside the kernel's loop is race-free and finds the row's PDFs
// in cache. Reads: pdf of the row's cells and of mirror cells, flags. Writes: wall-ghost slots.
// Returns whether any link was found.
template <class S> bool prefill_row_walls(Block &b, S *a, std::size_t ri, const KernelParams &p, double ff[18])
{
  const std::size_t n = b.ncells();
  const std::uint32_t lo = b.wall_link_rows[ri], hi = b.wall_link_rows[ri + 1];
  bool any = false;
  // The row's PDFs are not in cache yet (the kernel reads them after this), and each link waits
  // on its load: ask for the populations of the links kAhead records on (measured: the loads
  // were 40 % of this function's samples in the N = 2000 job). The order of the sums is kept.
  constexpr std::uint32_t kAhead = 24;
  for (std::uint32_t k = lo; k < hi; ++k) {
    if (k + kAhead < hi) {
      const Block::WallLinkRec &ra = b.wall_links[k + kAhead];
      __builtin_prefetch(a + ra.io * n + ra.c);
      __builtin_prefetch(a + ra.i * n + ra.s, 1);
    }
    const Block::WallLinkRec &r = b.wall_links[k];
    if (b.type(r.s) != r.ts || !is_fluid(b.type(r.c))) continue;
    const int i = r.i;
    const double cin[3] = {double(kCx[i]), double(kCy[i]), double(kCz[i])};
    double f, mom[3];
    if (r.ts == kFreeSlipWall && is_fluid(b.type(r.sm))) {
      // Free slip: f arrives from the mirror cell in direction im; the wall takes the gauge
      // momentum g (c_im - c_i), ambient removed.
      f = load_pdf(a, n, r.im, r.sm);
      const double g = f - kW[i] * p.rho_gas;
      mom[0] = g * (kCx[r.im] - cin[0]);
      mom[1] = g * (kCy[r.im] - cin[1]);
      mom[2] = g * (kCz[r.im] - cin[2]);
    } else {
      const double out_pop = load_pdf(a, n, r.io, r.c);
      f = out_pop;
      const double g = bounce_back_gauge(i, out_pop, f, p.rho_gas);
      for (int d = 0; d < 3; ++d) mom[d] = g * cin[d];
    }
    store_pdf(a, n, i, r.s, f);
    for (int d = 0; d < 3; ++d) ff[r.face[d]] += mom[d];
    any = true;
  }
  return any;
}

// General cell: any mix of neighbour kinds.
template <class S>
void general_cell(Block &b, const S *a, S *out, std::size_t c, int lx, int ly, int lz, const KernelParams &p,
                  KernelStats &st)
{
  const std::size_t n = b.ncells();
  const std::uint16_t fl = b.flags[c];
  const std::uint8_t t = static_cast<std::uint8_t>(fl & 0xFF);
  const bool iface = t == kInterface;
  const DomainSpec &dom = b.domain();
  const Int3 off = b.offset();
  // Previous (post-collision) state of the cell, computed only if a link needs it.
  bool have_old = false;
  double rho_old = 0.0, uo[3] = {0, 0, 0};
  auto old_state = [&]() {
    if (have_old) return;
    double r = 0.0, j[3] = {0, 0, 0};
    for (int i = 0; i < kQ; ++i) {
      const double v = load_pdf(a, n, i, c);
      r += v;
      j[0] += kCx[i] * v;
      j[1] += kCy[i] * v;
      j[2] += kCz[i] * v;
    }
    rho_old = r;
    for (int d = 0; d < 3; ++d) uo[d] = r > 0.0 ? j[d] / r : 0.0;
    have_old = true;
  };
  const int cls = iface ? fs_class(fl) : 0;
  const double phi = b.fill[c];
  double f[kQ];
  double dm = 0.0;
  f[0] = load_pdf(a, n, 0, c);
  for (int i = 1; i < kQ; ++i) {
    const int io = opposite(i);
    const std::size_t s = c - b.neighbour_offset(i);
    const std::uint16_t fs = b.flags[s];
    const std::uint8_t ts = static_cast<std::uint8_t>(fs & 0xFF);
    const double out_pop = load_pdf(a, n, io, c);    // leaves x towards s
    if (ts == kLiquid || ts == kInterface) {
      f[i] = load_pdf(a, n, i, s);
      if (iface) {
        if (ts == kLiquid)
          dm += f[i] - out_pop;
        else {
          const double alpha = 0.5 * (phi + b.fill[s]);
          dm += alpha * (p.thurey_exchange ? exchange_ii(cls, fs_class(fs), f[i], out_pop)
                                           : f[i] - out_pop);
        }
      }
      continue;
    }
    if (ts == kGas) {
      // Koerner: the gas side is in equilibrium at the atmosphere density and our velocity.
      old_state();
      f[i] = feq(i, p.rho_gas, uo[0], uo[1], uo[2]) + feq(io, p.rho_gas, uo[0], uo[1], uo[2]) -
             out_pop;
      continue;
    }
    // Solid neighbour: global coordinates of the source tell box walls from inner solids.
    const int gs[3] = {off.x + lx - kCx[i], off.y + ly - kCy[i], off.z + lz - kCz[i]};
    const int outside = outside_axes(dom, gs);
    const double cin[3] = {double(kCx[i]), double(kCy[i]), double(kCz[i])};
    if (outside && is_box_wall_type(ts)) {
      // The link's face force is counted by prefill_row_walls (same value).
      const WallLink w = box_wall_link(b, a, c, lx, ly, lz, i, ts, outside, gs);
      f[i] = w.f;
      // Through the mirror this is a fluid link between c and the mirror cell: track its mass
      // like one (that cell does the same with the roles swapped, so the pair stays antisymmetric).
      if (iface && w.mirrored) {
        const std::uint16_t fm = b.flags[w.mirror];
        if ((fm & 0xFF) == kLiquid)
          dm += f[i] - out_pop;
        else {
          const double alpha = 0.5 * (phi + b.fill[w.mirror]);
          dm += alpha * (p.thurey_exchange ? exchange_ii(cls, fs_class(fm), f[i], out_pop) : f[i] - out_pop);
        }
      }
      continue;
    }
    // Static or moving solid: bounce-back, plus Ladd's term where the solid moves (a kMovingSolid
    // cell without solid velocities is a static one).
    const bool moving = is_moving_solid(ts) && b.solid_velocity.enabled();
    f[i] = out_pop;
    if (moving) {
      old_state();
      const double uw_dot = cin[0] * b.solid_velocity.get(0, s) + cin[1] * b.solid_velocity.get(1, s) +
                            cin[2] * b.solid_velocity.get(2, s);
      f[i] += ladd_term(i, rho_old, uw_dot);
    }
    const double g = bounce_back_gauge(i, out_pop, f[i], p.rho_gas);
    const double mom[3] = {g * cin[0], g * cin[1], g * cin[2]};
    if (outside) {
      add_face(st.face_force.data(), outside, gs, mom);
    } else if (!moving) {
      for (int d = 0; d < 3; ++d) st.obstacle_force[d] += mom[d];
    } else if (!b.solid_force.empty()) {
      // Only when recorded (Fluid::record_solid_force, tests): the bodies' loads come from
      // MovingSpheres, computed before the stream.
      for (int d = 0; d < 3; ++d) {
#pragma omp atomic
        b.solid_force[d * n + s] += mom[d];
      }
    }
  }
  double rho = 0.0, j[3] = {0, 0, 0};
  for (int i = 0; i < kQ; ++i) {
    rho += f[i];
    j[0] += kCx[i] * f[i];
    j[1] += kCy[i] * f[i];
    j[2] += kCz[i] * f[i];
  }
  const double wf = iface && p.fill_weighted_gravity ? std::clamp(phi, 0.0, 1.0) : 1.0;
  double F[3] = {p.force[0] * wf, p.force[1] * wf, p.force[2] * wf};
  if (!b.node_force.empty())
    for (int d = 0; d < 3; ++d) F[d] += b.node_force[d * n + c];
  if (const double *q = b.df_node(c)) {
    double mom[4];
    direct_forcing(rho, j[0], j[1], j[2], F[0], F[1], F[2], q[0], q[1], q[2], q[3], mom);
    for (int k = 0; k < 4; ++k) const_cast<double *>(q)[k] = mom[k];    // over A and B
  }
  const double inv = 1.0 / rho;
  const double ux = (j[0] + 0.5 * F[0]) * inv, uy = (j[1] + 0.5 * F[1]) * inv,
               uz = (j[2] + 0.5 * F[2]) * inv;
  collide(f, rho, ux, uy, uz, F[0], F[1], F[2], p.omega_plus, p.omega_minus);
  store_cell(out, n, c, f, rho);
  const double u2 = ux * ux + uy * uy + uz * uz;
  st.umax2 = std::max(st.umax2, u2);
  if (!std::isfinite(rho) || !std::isfinite(u2) || !(rho > 0.0)) st.non_finite = true;
  if (iface) {
    b.mass[c] += dm;
    double *mc = b.macro.ref_cell(c);
    const std::size_t ms = b.macro.row_len();
    mc[0] = rho;
    mc[ms] = ux;
    mc[2 * ms] = uy;
    mc[3 * ms] = uz;
    st.interface_mass += b.mass[c];
    ++st.n_interface;
  } else {
    st.liquid_mass += rho;
  }
}

template bool prefill_row_walls<double>(Block &, double *, std::size_t, const KernelParams &, double[18]);
template bool prefill_row_walls<float>(Block &, float *, std::size_t, const KernelParams &, double[18]);
template void general_cell<double>(Block &, const double *, double *, std::size_t, int, int, int,
                                   const KernelParams &, KernelStats &);
template void general_cell<float>(Block &, const float *, float *, std::size_t, int, int, int,
                                  const KernelParams &, KernelStats &);

}    // namespace LBFS_SIMD_NS
}    // namespace lbfs
LBFS_SIMD_TARGET_END
