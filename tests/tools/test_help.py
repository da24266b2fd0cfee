"""Every figure tool and the sweep driver answers --help (exit 0, its usage line naming the
tool) on Debian's Python: catches an import or syntax error in a tool no other test runs."""
import os
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
TOOLS = ["fig2_trajectories.py", "fig3_forces.py", "fig4_hertz_fit.py", "fig5_phase.py",
         "fig6b_impulse.py", "figB_size_collapse.py", "lbfs_sweep.py", "fig7_maps.py",
         "lbfs_voronoi.py", "lbfs_scaling_model.py", "study_figures.py"]


def main():
    for t in TOOLS:
        out = subprocess.run([sys.executable, os.path.join(here, "..", "..", "tools", t), "--help"],
                             capture_output=True, text=True)
        assert out.returncode == 0 and out.stdout.startswith(f"usage: {t}"), (t, out.stdout[:200], out.stderr)
        print(f"{t}: --help ok ({len(out.stdout.splitlines())} lines)")
    print("test_help: OK")


if __name__ == "__main__":
    main()
