"""tools/lbfs_scaling_model.py against a hand count.

8 ranks, 8 x 64^3 cells: each rank holds a 64^3 cube; its face cells in the three-phase scheme
are 2*64*64 + 2*66*64 + 2*66*66 = 25352, times 234 B = 5.932 MB per step. At 16 M updates/s
the compute is 262144 / 16e6 = 16.384 ms; halo 9 * 6 * 1.5 us + 5932368 B / 2e9 B/s
= 0.081 + 2.966 ms; 2 allreduces of 3 us x log2(8) = 0.018 ms; efficiency 16.384 / 19.449
= 84.2 %. One rank: no messages, 100 %. Bad input is refused naming the option."""
import os
import subprocess
import sys

tool = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "lbfs_scaling_model.py")


def run(*args):
    return subprocess.run([sys.executable, tool, *args], capture_output=True, text=True)


def main():
    out = run("--cells", str(8 * 64 ** 3), "--ranks", "1,8")
    assert out.returncode == 0, out.stderr
    rows = [l.split() for l in out.stdout.splitlines()[1:]]
    one, eight = rows
    assert one[-2:] == ["100.0", "%"], one
    assert eight[3] == "5.93" and eight[4] == "16.4", eight
    assert abs(float(eight[5]) - 3.05) < 0.01 and eight[6] == "0.018", eight
    assert eight[-2:] == ["84.2", "%"], eight
    bad = run("--bandwidth", "0")
    assert bad.returncode != 0 and "--bandwidth must be > 0" in bad.stderr, bad.stderr
    print("test_scaling_model: 64^3 per rank on 8 ranks: 5.93 MB/step, 84.2 % as by hand: OK")


if __name__ == "__main__":
    main()
