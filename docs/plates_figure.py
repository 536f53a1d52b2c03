"""Draws docs/walking2-plates.png, the README's force-plate picture: OpenSim's walking2.c3d
(in the shared corpus), seen from above with each plate's outline and the path of its centre
of pressure, and both plates' vertical force through the walk. The values are
``C3dFile.force_plates()``'s, the same as ``c3dcut export --forces``.

    pip install ./crates/python matplotlib
    python docs/plates_figure.py "$C3D_CORPUS/opensim-walking2.c3d" docs/walking2-plates.png
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import c3dcut  # noqa: E402

COLOURS = ["#1f77b4", "#d62728"]


def main(path, out):
    f = c3dcut.open(path)
    plates = f.force_plates()
    t = np.arange(len(plates[0].force)) / f.analog_rate
    fig, (top, fz) = plt.subplots(
        1, 2, figsize=(10, 4.2), dpi=100, gridspec_kw={"width_ratios": [1.15, 1]}
    )
    for p, colour in zip(plates, COLOURS):
        outline = np.vstack([p.corners, p.corners[:1]])
        top.plot(outline[:, 0], outline[:, 1], color="#555555", lw=1)
        top.text(*p.centre[:2], f"plate {p.number}", ha="center", va="center", color="#555555")
        loaded = ~np.isnan(p.cop[:, 0])
        top.plot(p.cop[loaded, 0], p.cop[loaded, 1], ".", ms=1.5, color=colour,
                 label=f"COP, plate {p.number}")
        fz.plot(t, p.force[:, 2], color=colour, lw=1.2, label=f"plate {p.number}")
    top.set_aspect("equal")
    top.set_xlabel(f"lab x ({f.point_units})")
    top.set_ylabel(f"lab y ({f.point_units})")
    top.set_title("Centre of pressure over the plates (from above)")
    top.legend(loc="lower left", fontsize=8, markerscale=6)
    fz.set_xlabel("time (s)")
    fz.set_ylabel("Fz (N)")
    fz.set_title("Vertical force")
    fz.legend(fontsize=8)
    fz.grid(alpha=0.3)
    fig.suptitle("opensim-walking2.c3d: two type-2 plates, 2000 Hz", fontsize=11)
    fig.tight_layout()
    fig.savefig(out)


if __name__ == "__main__":
    main(*sys.argv[1:3])
