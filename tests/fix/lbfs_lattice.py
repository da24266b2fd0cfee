"""Cell values of a fix lb/freesurface lattice side file, for comparisons between runs.

Only liquid and interface cells hold PDFs: the others' PDF slots are whatever the shifted grid
(lbm_core/block.h, Block::pdf) left there, and depend on the decomposition. So the 19 PDFs of
every other cell are compared as 0.
"""

KQ = 19
NVAL = KQ + 1 + 1 + 1 + 4 + 4   # PDFs, flags, fill, mass, macro, excess (plugin/lbfs_fluid_restart.h)
FLUID_TYPES = (1, 2)            # kLiquid, kInterface (lbm_core/types.h)


def fluid_cells_only(values, nval=NVAL):
    out = list(values)
    for c in range(0, len(out), nval):
        if int(out[c + KQ]) & 0xFF not in FLUID_TYPES:
            out[c:c + KQ] = [0.0] * KQ
    return out
