#!/usr/bin/python3
"""A yaw table ([motion_yaw] law = "table") that spins a tank up smoothly to a steady rate.

    /usr/bin/python3 tools/spin_up_table.py OUT.csv --rate OMEGA --ramp T_RAMP --end T_END [--dt 0.01]

The rate rises as Omega s(t / T_ramp), s(x) = 10 x^3 - 15 x^4 + 6 x^5 (zero rate, acceleration and
jerk at both ends of the ramp), then stays at Omega; the table is the yaw angle in degrees, its
integral, every dt to T_end.
"""
import argparse
import math


def yaw(t, omega, ramp):
    if t >= ramp:
        return omega * (ramp / 2 + (t - ramp))  # the ramp's integral is Omega T_ramp / 2
    x = t / ramp
    return omega * ramp * (2.5 * x ** 4 - 3 * x ** 5 + x ** 6)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--rate", type=float, required=True, help="rad/s")
    ap.add_argument("--ramp", type=float, required=True, help="s")
    ap.add_argument("--end", type=float, required=True, help="s")
    ap.add_argument("--dt", type=float, default=0.01)
    a = ap.parse_args(argv)
    n = int(round(a.end / a.dt))
    with open(a.out, "w") as f:
        f.write(f"# yaw angle (deg) of a tank spun up smoothly to Omega = {a.rate:g} rad/s over {a.ramp:g} s\n")
        f.write("time,yaw\n")
        for k in range(n + 1):
            t = k * a.dt
            f.write(f"{t:.2f},{math.degrees(yaw(t, a.rate, a.ramp)):.12g}\n")


if __name__ == "__main__":
    main()
