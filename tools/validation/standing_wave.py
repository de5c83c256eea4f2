"""The viscous standing wave: its case file, its analysis against the linear theory (decay rate and
period of the first sloshing mode, in 2D and in 3D), and its checks."""
import math
import os

import matplotlib
import matplotlib.pyplot as plt
import numpy as np

from validation.common import REPO, read_meta, RunData, COST_HEADER, cost, fmt, savefig, R


SW = "cases/validation/standing_wave.toml"


def meta_amplitude(rd):
    return float(rd.case["initial"]["amplitude"])


def post_standing_wave(folders, figdir, quick=False):
    meta = read_meta(os.path.join(REPO, SW))
    res = dict(tables=[], checks=[], figures=[], text=[])
    rows, curves = [], []
    fits = []
    for rid, folder in folders:
        if folder is None:
            rows.append([rid] + ["not run yet"] + [""] * 15)
            continue
        rd = RunData(folder)
        ts = rd.ts
        L = rd.case["tank"]["length"]
        H = rd.case["fill"]["height"]
        g = rd.case["scheme"]["gravity"]
        nu = rd.case["fluid"]["nu"]
        k = meta.get("mode", 1) * math.pi / L
        omega = math.sqrt(g * k * math.tanh(k * H))
        no_slip = rd.case.get("walls", {}).get("type", "free_slip") == "no_slip"
        # Free-slip walls: the potential flow's own dissipation, 4 nu k^2. No-slip walls add their
        # laminar Stokes layers (thickness sqrt(2 nu / omega)): a tangential slip velocity of
        # amplitude U dissipates rho U^2 sqrt(nu omega / 2) / 2 per unit area on average; the
        # mode's slip is A k sin(kx) on the bottom and A k sinh(kz) on each end wall,
        # A k = a omega / sinh(kH), against its energy rho g a^2 L / 4 (2D, per unit width).
        theory_walls = 0.0
        if no_slip:
            Ak2 = (meta_amplitude(rd) * omega / math.sinh(k * H)) ** 2
            s = math.sqrt(nu * omega / 2)
            bottom = 0.5 * s * Ak2 * L / 2
            ends = 2 * 0.5 * s * Ak2 * (math.sinh(2 * k * H) / (4 * k) - H / 2)
            theory_walls = (bottom + ends) / (g * meta_amplitude(rd) ** 2 * L / 4)
        theory = 4 * nu * k * k + theory_walls
        t = ts["time"]
        # Mechanical energy: E_total - (E_total(0) - E_K(0)): the initial state is the flat rest
        # state plus the kinetic energy of the wave.
        E = ts["E_total"] - (ts["E_total"][0] - ts["E_K"][0])
        E0 = E[0]
        ok = E > 0
        rate_budget = -np.polyfit(t[ok], np.log(E[ok] / E0), 1)[0]
        # The measure: E_K at its peaks, t = m T / 2, where the elevation is zero and all the wave's
        # energy is kinetic (the peak of a parabola through the three samples around the largest).
        Tp = 2 * math.pi / omega
        peaks_t, peaks_e, peaks_m = [], [], []
        for m in range(0, int(t[-1] / (Tp / 2)) + 1):
            sel = np.nonzero(np.abs(t - m * Tp / 2) < Tp / 8)[0]
            if len(sel) < 5 or sel[-1] == len(t) - 1:
                continue
            i = sel[np.argmax(ts["E_K"][sel])]
            if 0 < i < len(t) - 1:
                y0, y1, y2 = np.log(ts["E_K"][i - 1:i + 2])
                d = (y0 - y2) / (2 * (y0 - 2 * y1 + y2)) if y0 - 2 * y1 + y2 < 0 else 0.0
                peaks_t.append(t[i] + d * (t[i + 1] - t[i]))
                peaks_e.append(math.exp(y1 - 0.25 * (y0 - y2) * d))
            else:
                peaks_t.append(t[i])
                peaks_e.append(ts["E_K"][i])
            peaks_m.append(m)
        rate = -np.polyfit(peaks_t, np.log(np.array(peaks_e) / peaks_e[0]), 1)[0] if len(peaks_t) > 1 else float("nan")
        # The period: E_K peaks twice a period, so the least-squares slope of the peak times
        # against their number is T / 2. The decay moves every peak after t = 0 earlier by the
        # same r / (2 omega^2), the one at t = 0 (the start) not: it is left out. Linear theory:
        # omega^2 = g k tanh(k H); the viscous shift (1 - (2 nu k^2 / omega)^2)^(1/2) is below 0.1%.
        later = [(m, tp) for m, tp in zip(peaks_m, peaks_t) if m >= 1]
        if len(later) > 2:
            half = np.polyfit([m for m, _ in later], [tp for _, tp in later], 1)[0]
            period = 2 * half
        else:
            period = float("nan")
        period_err = period / Tp - 1
        dim = int(rd.case.get("dim", 2))
        walls = "no-slip" if no_slip else "free-slip"
        kr = float(rd.case.get("scheme", {}).get("kernel_radius", 0))
        l_dr = kr if kr > 0 else (2.7 if dim == 3 else 4.0)  # the solver's defaults
        # The rest state's E_P + E_C drifts (the lattice settles): the budget's E mixes it in.
        drift = (ts["E_P"] + ts["E_C"] - ts["E_P"][0] - ts["E_C"][0])[np.searchsorted(t, peaks_t[-1])] / E0
        # The resolved viscous dissipation against the physical one of the measured wave, up to the
        # last peak: E_D_V(t_p) / (4 nu k^2 integral E0 exp(-rate t) dt): the viscous operator alone.
        ip = min(np.searchsorted(t, peaks_t[-1]), len(t) - 1)
        physical = theory * peaks_e[0] * (1 - math.exp(-rate * t[ip])) / rate
        visc_ratio = ts["E_D_V"][ip] / physical
        ED = ts["E_D"][-1]
        parts = {c: ts[c][-1] / ED for c in ("E_D_V", "E_D_turb", "E_D_delta", "E_D_shift")}
        numerical = parts["E_D_delta"] + parts["E_D_shift"]
        lost = E0 - E[-1]
        c = cost(rd)
        err = rate / theory - 1
        fits.append(dict(N=rd.N, dim=dim, l_dr=l_dr, no_slip=no_slip, rate=rate, err=err, numerical=numerical, parts=parts, theory=theory,
                         visc=visc_ratio, period=period, period_err=period_err, Tp=Tp))
        rows.append([rid, f"{dim}D, {walls}, l = {l_dr:g} dr", f"{rd.N} ({rd.n})", f"{period:.4f}", f"{Tp:.4f}", f"{100 * period_err:+.2f}%",
                     fmt(rate), fmt(theory), f"{100 * err:+.1f}%", f"{visc_ratio:.3f}",
                     fmt(rate_budget), f"{100 * drift:+.1f}%",
                     f"{100 * parts['E_D_V']:.1f}%", f"{100 * parts['E_D_turb']:.1f}%", f"{100 * parts['E_D_delta']:.1f}%",
                     f"{100 * parts['E_D_shift']:.1f}%", f"{100 * ts['closure'][-1] / E0:.2g}%",
                     f"{fmt(c['wall'], '.0f')} s / {fmt(c['rate'], '.3g')}"])
        if dim == 2 and not no_slip and l_dr == 4.0:
            curves.append((rd.N, t / Tp, ts["E_K"] / E0, theory * Tp, np.array(peaks_t) / Tp, np.array(peaks_e) / E0))
        res.setdefault("energy", []).append((rid, lost, ED, E0))
    res["tables"].append(dict(
        header=["run", "walls, kernel", "N (particles)", "period [s] (E_K peaks)", "theory 2 pi / omega", "error",
                "decay rate [1/s] (E_K peaks)", "theory: 4 nu k^2 (+ Stokes layers if no-slip)", "error",
                "SPH viscous dissipation / physical", "rate from E_total - E_rest(0)",
                "drift of E_P + E_C at the last peak / E0", "E_D: viscous", "sub-grid", "density diffusion", "shifting", "closure / E0",
                COST_HEADER],
        rows=rows))
    tol = meta.get("tolerance", 0.10)
    # The checks are on the free-slip runs: the finest 2D one (N...), and in 3D the finest with the
    # default kernel (l = 2.7 dr) and the one with l = 4 dr, as in 2D (3D_..._l4).
    finest_2d = [f for f in folders if f[0].startswith(("N", "quick"))][-1:]
    finest_2d_l3 = [f for f in folders if f[0].startswith("l3_")][-1:]
    finest_3d = [f for f in folders if f[0].startswith("3D") and "_l" not in f[0]][-1:]
    finest_3d_l3 = [f for f in folders if f[0].startswith("3D") and f[0].endswith("_l3")][-1:]
    finest_3d_l4 = [f for f in folders if f[0].startswith("3D") and f[0].endswith("_l4")][-1:]
    not_run_2d = bool(finest_2d) and finest_2d[0][1] is None
    if not_run_2d:
        res["checks"].append(dict(name=f"decay rate at the finest resolution ({finest_2d[0][0]})", measured="not run yet",
                                  reference="4 nu k^2", error="—", tolerance=f"{100 * tol:.0f}%", passed=False))
    # The decay check and the figure are on the default 2D kernel (l = 4 dr); the runs at l = 2.7 and
    # 3 dr (l27_*, l3_*) measure the period's dependence on the kernel's ratio.
    fits2 = [f for f in fits if f["dim"] == 2 and not f["no_slip"] and f["l_dr"] == 4.0]
    for dim, l_dr, last in ((2, 4.0, finest_2d), (2, 3.0, finest_2d_l3), (3, 2.7, finest_3d), (3, 3.0, finest_3d_l3),
                            (3, 4.0, finest_3d_l4)):
        of_dim = [f for f in fits if f["dim"] == dim and f["l_dr"] == l_dr and not f["no_slip"]]
        if last and last[0][1] is None:
            res["checks"].append(dict(name=f"period of the first mode, {dim}D ({last[0][0]})", measured="not run yet",
                                      reference="2 pi / omega", error="—", tolerance="1%", passed=False))
        elif of_dim and not quick:  # the short (ctest) run at N = 20 reports it only
            fin = max(of_dim, key=lambda f: f["N"])
            res["checks"].append(dict(name=f"period of the first mode, {dim}D, l = {l_dr:g} dr, finest resolution "
                                           f"(N = {fin['N']})",
                                      measured=f"{fin['period']:.4f} s", reference=f"{fin['Tp']:.4f} s",
                                      error=f"{100 * fin['period_err']:+.2f}%", tolerance="1%",
                                      passed=bool(abs(fin["period_err"]) <= 0.01)))
    if fits2 and not not_run_2d:
        finest = max(fits2, key=lambda f: f["N"])
        res["checks"].append(dict(name=f"decay rate at the finest resolution (N = {finest['N']})",
                                  measured=fmt(finest["rate"]) + " 1/s", reference=fmt(finest["theory"]) + " 1/s",
                                  error=f"{100 * finest['err']:+.1f}%", tolerance=f"{100 * tol:.0f}%",
                                  passed=bool(abs(finest["err"]) <= tol)))
    if curves:
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
        for N, tt, e, th, pt, pe in curves:
            line, = a1.semilogy(tt, e, lw=0.7, label=f"E_K, N = {N}")
            a1.semilogy(pt, pe, "o", color=line.get_color())
        tt = np.linspace(0, max(c[1][-1] for c in curves), 50)
        a1.semilogy(tt, np.exp(-curves[0][3] * tt), "k--", label="exp(-4 nu k^2 t)")
        a1.set_xlabel("t / T")
        a1.set_ylim(1e-2, 1.5)
        a1.set_ylabel("E_K / E_K(0) (peaks: wave energy)")
        a1.legend(fontsize=8)
        Ns = [f["N"] for f in fits2]
        for key, name in (("E_D_V", "resolved viscous"), ("E_D_turb", "sub-grid"), ("E_D_delta", "density diffusion"),
                          ("E_D_shift", "shifting")):
            a2.plot(Ns, [100 * f["parts"][key] for f in fits2], "o-", label=name)
        a2.plot(Ns, [100 * abs(f["err"]) for f in fits2], "ks--", label="|decay rate error| (%)")
        a2.plot(Ns, [100 * f["visc"] for f in fits2], "k^:", label="SPH viscous dissipation / physical (%)")
        a2.set_xscale("log")
        a2.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        a2.set_xticks(Ns)
        a2.set_xticklabels([str(n) for n in Ns])
        a2.set_xlabel("N = H / dr")
        a2.set_ylabel("share of E_D(t_f) (%)")
        a2.axhline(0, color="0.7", lw=0.5)
        a2.legend(fontsize=8)
        res["figures"].append(savefig(fig, figdir, "standing_wave.png"))
    return res


# The suite's entry: the case at three resolutions, in 3D (a slab 0.3 m wide, the mode along x,
# free-slip side walls) at two, and with no-slip walls at three; the 2D case with the paper's 3D
# kernel ratio (l = 2.7 dr) and with l = 3 dr at three, the 3D one at l = 3 dr at two; the ctest
# version at the coarsest.
SUITE = {"standing_wave": dict(
    title="Viscous standing wave (2D and 3D, free-slip, linear amplitude)",
    runs=[R(f"N{n}", SW, [f"resolution.N={n}"]) for n in (20, 32, 50)]
    + [R(f"3D_N{n}", SW, ["dim=3", "tank.width=0.3", f"resolution.N={n}"]) for n in (20, 32)]
    + [R("3D_N32_l4", SW, ["dim=3", "tank.width=0.3", "resolution.N=32", "scheme.kernel_radius=4"])]
    + [R(f"l{tag}_N{n}", SW, [f"resolution.N={n}", f"scheme.kernel_radius={kr}"])
       for tag, kr in (("27", 2.7), ("3", 3)) for n in (20, 32, 50)]
    + [R(f"3D_N{n}_l3", SW, ["dim=3", "tank.width=0.3", f"resolution.N={n}", "scheme.kernel_radius=3"]) for n in (20, 32)]
    + [R(f"noslip_N{n}", SW, ['walls.type="no_slip"', f"resolution.N={n}"]) for n in (20, 32, 50)],
    quick=[R("quick_N20", SW, ["resolution.N=20"])],
    post=post_standing_wave)}
