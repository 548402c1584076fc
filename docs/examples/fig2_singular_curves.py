"""Fig. 2 of Zein, Wenger and Chablat (2006) from Python: the singular curves of the slice
L1 = 14.98 of their manipulator in the joint space (L2, L3), with its six certified cusps.

    PYTHONPATH=build/python python3 docs/examples/fig2_singular_curves.py fig2.png
"""
import sys

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt

import cuspidal

out = sys.argv[1] if len(sys.argv) > 1 else "fig2.png"
curves = cuspidal.curves("zein2006", "14.98", grid=150)
cusps = cuspidal.cusps("zein2006", "14.98")

fig, ax = plt.subplots(figsize=(6, 6))
for branch in curves["branches"]:
    v = branch["vertices"]  # columns theta1, alpha, L2, L3
    ax.plot(v[:, 2], v[:, 3], color="tab:blue", linewidth=0.8)
ax.plot([c["L2"] for c in cusps["cusps"]], [c["L3"] for c in cusps["cusps"]], "o", color="tab:red",
        label=f"{cusps['count']} cusps (certified: {cusps['certified']})")
ax.set_xlabel("L2")
ax.set_ylabel("L3")
ax.set_title("zein2006, L1 = 14.98")
ax.legend(loc="upper left")
fig.savefig(out, dpi=100)
print(out)
