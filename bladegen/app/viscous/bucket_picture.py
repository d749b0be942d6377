"""bucket.png: profile loss, exit flow angle and transition points against incidence.

Only converged points are joined by the curve; stalled points (a separation that does not
reattach upstream of the trailing-edge region) are open triangles, points that did not converge
are crosses, and the incidences of both are shaded; a failed point is a grey band with no marker.
"""

from __future__ import annotations

from bladegen.blade_pictures import COLOURS
from bladegen.pyplot import plt

from bladegen.app.viscous.bucket import BucketPoint

STYLES = {"stalled": dict(marker="^", mfc="none", color="tab:orange", ls="none", ms=8),
          "not converged": dict(marker="x", color="tab:red", ls="none", ms=8, mew=2)}


def plot_bucket(points: list[BucketPoint], path, title: str) -> None:
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 9.5), sharex=True)
    step = min((b.incidence - a.incidence for a, b in zip(points, points[1:])), default=1.0) or 1.0
    series = (("profile_loss", "profile loss Y [-]"), ("exit_flow_angle_deg", "exit flow angle [deg]"))
    for ax, (key, label) in zip(axes, series):
        good = [p for p in points if p.status == "converged"]
        ax.plot([p.incidence for p in good], [getattr(p, key) for p in good], "o-", color="k", label="converged")
        for status, style in STYLES.items():
            chosen = [p for p in points if p.status == status]
            if chosen:
                ax.plot([p.incidence for p in chosen], [getattr(p, key) for p in chosen], label=status, **style)
        ax.set_ylabel(label)
    ax = axes[2]
    for side in ("suction", "pressure"):
        for status, style in (("converged", dict(marker="o", ls="-")),
                              ("stalled", dict(marker="^", mfc="none", ls="none", ms=8)),
                              ("not converged", dict(marker="x", ls="none", ms=8, mew=2))):
            chosen = [p for p in points if p.status == status and getattr(p, f"transition_x_{side}") is not None]
            if chosen:
                ax.plot([p.incidence for p in chosen], [getattr(p, f"transition_x_{side}") for p in chosen],
                        color=COLOURS[side], label=f"{side} transition ({status})", **style)
    ax.set_ylabel("transition x / b [-]")
    ax.set_xlabel("incidence i = alpha1 - alpha1_design [deg]")
    for ax in axes:
        for p in points:
            if p.status in ("stalled", "not converged"):
                ax.axvspan(p.incidence - step / 2, p.incidence + step / 2, color="tab:red", alpha=0.08, lw=0)
            elif p.status == "failed":
                ax.axvspan(p.incidence - step / 2, p.incidence + step / 2, color="0.6", alpha=0.3, lw=0)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    failed = sum(p.status == "failed" for p in points)
    note = "shaded red: the layers stall or do not converge" + (f"; grey: {failed} failed" if failed else "")
    axes[0].set_title(f"{title}\n{note}", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
