#!/usr/bin/python3
"""Reference-free checks of the short impact run (tests/regression/run_impact.sh)."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../tools"))
from lbfs_timeseries import read_ave_time  # noqa: E402

d = read_ave_time(sys.argv[1])
ok = True
# 1. Fluid mass (liquid + interface + excess pool) is invariant while the impactor covers and
#    uncovers cells: round-off of a sum of ~6e5 cells (1e-12 relative is ~1e4 ulps).
m = d["f_lb[25]"]
drift = (m.max() - m.min()) / m[0]
print(f"fluid mass drift {drift:.2e} (limit 1e-12)")
ok &= drift < 1e-12
# 2. The impactor is released at -4.26 u* just above the surface; the liquid and the grains
#    brake it: by the end (t = 0.21 tau) it is slower by more than 10 % ...
uz = d["v_uz"]
print(f"impactor u_z: start {uz[0]:.4f}, end {uz[-1]:.4f} (u*; must be > {0.9 * uz[0]:.4f})")
ok &= uz[-1] > 0.9 * uz[0]
# ... and it still moves down (no spurious rebound this early) ...
ok &= uz[-1] < 0
# ... and the force on it points up once it is in the liquid (z_I < a_I = 2.25).
wet = d["v_zI"] < 2.25 - 0.2
print(f"min upward force while immersed {d['v_Ftot'][wet].min():.3f} F0 (must be > 0)")
ok &= bool(wet.any()) and d["v_Ftot"][wet].min() > 0
print("check_impact_physics: " + ("ok" if ok else "FAILED"))
sys.exit(0 if ok else 1)
