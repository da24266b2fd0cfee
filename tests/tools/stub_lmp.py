#!/usr/bin/python3
"""A stand-in for lmp_lbfs in the sweep-driver test: takes the same command line
(-in in.pack|in.impact, -var k v ...), sleeps STUB_SLEEP s, and writes what LAMMPS would: the
packing file, or an in.impact time series <out>.dat with a planted outcome (rebound when
mu >= 0.5; maximum penetration 1 + phi a_min) and its force-split and persistence side files. Appends "start|finish <out> <pid>" lines to
STUB_LOG so the test can count what ran."""
import math
import os
import sys
import time

args = sys.argv[1:]
var = {args[k + 1]: args[k + 2] for k in range(len(args) - 2) if args[k] == "-var"}
script = os.path.basename(args[args.index("-in") + 1])
log = os.environ["STUB_LOG"]


def note(what):
    with open(log, "a") as fh:
        fh.write(f"{what} {var['out']} {os.getpid()}\n")


note("start")
time.sleep(float(os.environ.get("STUB_SLEEP", "0")))
if script == "in.pack":
    with open(var["out"], "w") as fh:
        fh.write("stub packing\n")
else:
    aI, u0, mu, phi = float(var["aI"]), float(var["u0"]), float(var["mu"]), float(var["phi"]) \
        if "phi" in var else float(var["pack"].split("_phi")[1].split("_")[0])
    hmax = 1 + phi
    T = math.pi * hmax / u0                # u = -u0 cos(pi t/T): h_max = u0 T/pi at t = T/2
    dt = 0.00707
    with open(var["out"] + ".dat", "w") as fh:
        fh.write("# stub\n# TimeStep v_t v_zI v_uz v_Ftot v_Fc v_Fh v_Fbot v_Fbotp f_lb[25]\n")
        for k in range(-5, 400):           # to 2.8 tau: past both planted extrema
            t = k * dt
            if t < 0:
                h, u = u0 * t, -u0
            elif mu >= 0.5:                 # rebound: up to +u0 at t = T
                h, u = u0 * T / math.pi * math.sin(math.pi * min(t, T) / T), -u0 * math.cos(math.pi * min(t, T) / T)
            else:                           # creeps to h_max, never up
                h, u = hmax * (1 - math.exp(-t * u0 / hmax)), -u0 * math.exp(-t * u0 / hmax)
            F = 100 * mu + 50
            fh.write(f"{5 * (k + 5)} {t} {aI - h} {u} {F} {F - 10} 10 {-3 * F} {-F} 1\n")
    # the side files of compute force/split and contact/persistence; TP0/N is 99 before the
    # impact (must be ignored) and 0.01 (1 + mu) after
    with open(var["out"] + "_split.dat", "w") as fh:
        fh.write("# stub\n# TimeStep v_t v_Fcs v_Flub v_Frep v_Fhs v_Fbc v_Fbl v_Fbr\n")
        for k in range(-5, 400):
            fh.write(f"{5 * (k + 5)} {k * dt} {F - 20} 7 3 10 {-F} -2 -1\n")
    with open(var["out"] + "_persistence.dat", "w") as fh:
        fh.write("# stub\n# TimeStep v_t c_pers[1] c_pers[2] c_pers[3] c_pers[4] c_pers[5] v_Fcs\n")
        for k in range(-5, 400):
            tp = 99 if k < 0 else 0.01 * (1 + mu) * (1 + math.sin(k / 30))
            fh.write(f"{5 * (k + 5)} {k * dt} {tp * 300} {tp} 1 1 1 {F - 20}\n")
note("finish")
