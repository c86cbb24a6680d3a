"""Figure of docs/contact.md: the compressed part of the friction annulus.

Local compression x = a - b*y (y = r sin(theta), paper Eq. 5); the stress acts where x > 0, so the
chord y = a/b cuts the annulus R_i <= r <= R_o. Panels (a)-(c): the chord position
eta = a/(|b| R_o) in the three regimes, shaded by x/(|b| R_o) where compressed. Panel (d): the cap of
one disk beyond the chord at distance c, with the half-chord w, the half-angle beta and a polar ray
from r = c/sin(theta) to R, the quantities of the closed forms.

Run from the repository root:  python3 docs/figures/contact_region.py
(writes docs/figures/contact_region.png; needs numpy and matplotlib)
"""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

R_I, R_O = 5.5, 9.5  # default single_wheel annulus, in
HERE = os.path.dirname(os.path.abspath(__file__))


def annulus_panel(ax, eta, title):
    n = 600
    g = np.linspace(-R_O * 1.05, R_O * 1.05, n)
    yy, zz = np.meshgrid(g, g, indexing="ij")  # y vertical (sin theta direction), z horizontal
    r = np.hypot(yy, zz)
    inside = (r >= R_I) & (r <= R_O)
    x = eta - yy / R_O  # x/(|b| R_o) for b > 0
    comp = np.where(inside & (x > 0), x, np.nan)
    tens = np.where(inside & (x <= 0), 1.0, np.nan)
    mesh = ax.pcolormesh(zz, yy, comp, cmap="viridis", vmin=0, vmax=2.2, shading="auto")
    ax.pcolormesh(zz, yy, tens, cmap="Greys", vmin=0, vmax=4, shading="auto")
    t = np.linspace(0, 2 * np.pi, 400)
    for rad in (R_I, R_O):
        ax.plot(rad * np.cos(t), rad * np.sin(t), "k", lw=0.8)
    h = eta * R_O
    if abs(h) < R_O * 1.05:
        ax.axhline(h, color="C3", ls="--", lw=1.2)
        ax.text(R_O * 1.05, h + 0.35, "y = a/b", color="C3", va="bottom", fontsize=8)
    frac = compressed_fraction(eta)
    ax.set_title(f"{title}\n$\\eta$ = a/(|b|R$_o$) = {eta:g}, contact fraction {frac:.2f}", fontsize=9)
    ax.set_aspect("equal")
    ax.set_xlim(-R_O * 1.1, R_O * 1.45)
    ax.set_ylim(-R_O * 1.1, R_O * 1.1)
    ax.set_xlabel("r cos$\\theta$ (in)", fontsize=8)
    ax.set_ylabel("y = r sin$\\theta$ (in)", fontsize=8)
    ax.tick_params(labelsize=7)
    return mesh


def compressed_fraction(eta):
    """Area fraction of the annulus below the chord (closed form: disk caps)."""
    h = eta * R_O

    def below(rad):
        if h >= rad:
            return np.pi * rad * rad
        if h <= -rad:
            return 0.0
        w = np.sqrt(rad * rad - h * h)
        return rad * rad * (np.pi / 2 + np.arcsin(h / rad)) + h * w

    return (below(R_O) - below(R_I)) / (np.pi * (R_O**2 - R_I**2))


def cap_panel(ax):
    R, c = 1.0, 0.55
    w = np.sqrt(R * R - c * c)
    beta = np.arctan2(w, c)
    t = np.linspace(0, 2 * np.pi, 400)
    ax.plot(R * np.cos(t), R * np.sin(t), "k", lw=0.8)
    tc = np.linspace(np.pi / 2 - beta, np.pi / 2 + beta, 200)
    ax.fill(np.r_[R * np.cos(tc), w, -w], np.r_[R * np.sin(tc), c, c], color="C1", alpha=0.35, lw=0)
    ax.plot([-w, w], [c, c], "C3--", lw=1.2)
    ax.plot([0, 0], [0, c], "k:", lw=0.8)
    ax.text(-0.09, c / 2, "c", fontsize=9)
    ax.plot([0, w], [c + 0.004, c + 0.004], "C0", lw=2)
    ax.text(w / 2, c - 0.14, "w = $\\sqrt{R^2-c^2}$", fontsize=8, ha="center")
    ax.plot([0, w], [0, c], "k", lw=0.6)
    ang = np.linspace(np.pi / 2 - beta, np.pi / 2, 50)
    ax.plot(0.25 * np.cos(ang), 0.25 * np.sin(ang), "k", lw=0.6)
    ax.text(0.08, 0.30, "$\\beta$", fontsize=9)
    th = np.pi / 2 - 0.35 * beta  # a polar ray through the cap
    r0 = c / np.sin(th)
    ax.plot([0, r0 * np.cos(th)], [0, r0 * np.sin(th)], color="0.5", lw=0.6)
    ax.plot([r0 * np.cos(th), R * np.cos(th)], [r0 * np.sin(th), R * np.sin(th)], "C2", lw=2.2)
    ax.text(R * np.cos(th) + 0.03, R * np.sin(th) + 0.02, "c/sin$\\theta$ < r < R", fontsize=8, color="C2")
    ax.text(-0.25, 0.78, "cap y > c", fontsize=9, color="C1")
    ax.set_title("(d) cap of one disk beyond the chord:\nthe quantities of the closed forms", fontsize=9)
    ax.set_aspect("equal")
    ax.set_xlim(-1.15, 1.45)
    ax.set_ylim(-1.15, 1.15)
    ax.set_xticks([])
    ax.set_yticks([])


def main():
    fig, axs = plt.subplots(2, 2, figsize=(9.5, 9))
    mesh = annulus_panel(axs[0, 0], 1.2, "(a) full contact: |b|R$_o$ < a")
    annulus_panel(axs[0, 1], 0.75, "(b) partial: the chord cuts the outer ring")
    annulus_panel(axs[1, 0], -0.3, "(c) partial: the chord cuts both circles")
    cap_panel(axs[1, 1])
    fig.suptitle(
        "Compression-only contact: stress where x = a − b·r sin$\\theta$ > 0 (colour: x/(|b|R$_o$)); "
        "grey: x ≤ 0, no stress",
        fontsize=10,
    )
    fig.tight_layout(rect=(0, 0, 0.92, 1))
    cax = fig.add_axes((0.93, 0.55, 0.015, 0.35))
    cb = fig.colorbar(mesh, cax=cax)
    cb.set_label("x / (|b| R$_o$)", fontsize=8)
    cb.ax.tick_params(labelsize=7)
    out = os.path.join(HERE, "contact_region.png")
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
