"""Curving sweeps (vehicle_mbs.analysis.curving results) against speed or radius (draws only; the caller saves)."""

from __future__ import annotations

import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def plot_curving_sweep(results, over: str, title: str = ""):
    """A Figure of four panels over speed [km/h] (`over` = 'speed') or radius [m] ('radius'): the car
    body's lateral acceleration in the track plane (simulated and closed form), each wheelset's
    lateral shift [mm], angle of attack [mrad] and sum of lateral forces Y_L + Y_R [kN]."""
    x = np.array([r.speed * 3.6 if over == "speed" else r.radius for r in results])
    xlabel = "speed [km/h]" if over == "speed" else "curve radius [m]"
    fig, axes = plt.subplots(2, 2, figsize=(9, 6.5), sharex=True)
    ax = axes[0, 0]
    ax.plot(x, [r.carbody_lateral_acceleration for r in results], "o-", label="3-D model (mean in the curve)")
    ax.plot(x, [r.lateral_acceleration_closed_form for r in results], "k--", label="(V²/R) cos φ − g sin φ")
    ax.axhline(0.0, color="0.5", lw=0.5)
    ax.set_ylabel("car body lateral acceleration\nin the track plane [m/s²]")
    ax.legend(fontsize=7)
    names = results[0].wheelsets
    panels = ((axes[0, 1], lambda r, k: 1e3 * r.y[k], "wheelset lateral shift [mm]"),
              (axes[1, 0], lambda r, k: 1e3 * r.attack[k], "angle of attack [mrad]"),
              (axes[1, 1], lambda r, k: 1e-3 * (r.Y[k, 0] + r.Y[k, 1]), "ΣY = Y_L + Y_R per axle [kN]"))
    for ax, value, label in panels:
        for k, name in enumerate(names):
            ax.plot(x, [value(r, k) for r in results], "o-", ms=3, label=name)
        ax.axhline(0.0, color="0.5", lw=0.5)
        ax.set_ylabel(label)
        ax.legend(fontsize=7)
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel(xlabel)
    r0 = results[0]
    fixed = f"R = {r0.radius:g} m" if over == "speed" else f"V = {r0.speed * 3.6:g} km/h"
    fig.suptitle(textwrap.fill(title or f"quasi-static curving, {fixed}, cant {r0.cant * 1e3:g} mm "
                                         f"(positive shift and attack: towards the inside of a left curve)", 100), fontsize=9)
    fig.tight_layout()
    return fig
