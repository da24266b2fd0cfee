"""Synthetic in.impact-style time series for the tool tests (columns as in.impact writes)."""
import numpy as np

COLS = ("v_t", "v_zI", "v_uz", "v_Ftot", "v_Fc", "v_Fh", "v_Fbot", "v_Fbotp", "f_lb[25]")


def write_series(path, t, zI, uz, **cols):
    """t/tau, z_I/a_min, u_z/u*; other columns default to zero (f_lb[25], the fluid mass, 1)."""
    n = len(t)
    data = {"v_t": t, "v_zI": zI, "v_uz": uz}
    for c in COLS[3:]:
        data[c] = np.asarray(cols.pop(c, np.ones(n) if c == "f_lb[25]" else np.zeros(n)), float)
    names = list(COLS) + list(cols)
    data.update(cols)
    with open(path, "w") as fh:
        fh.write("# Time-averaged data for fix series\n# TimeStep " + " ".join(names) + "\n")
        for k in range(n):
            fh.write(f"{5 * k} " + " ".join(f"{data[c][k]:.12g}" for c in names) + "\n")


def rk4(f, y0, dt, n):
    """Classical RK4, n steps of dt: an integrator independent of the tools' scipy one."""
    y = np.array(y0, float)
    out = [y.copy()]
    for _ in range(n):
        k1 = f(y)
        k2 = f(y + 0.5 * dt * k1)
        k3 = f(y + 0.5 * dt * k2)
        k4 = f(y + dt * k3)
        y = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        out.append(y.copy())
    return np.array(out)
