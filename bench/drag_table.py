#!/usr/bin/env python3
"""Drag error table: fixed sphere in a periodic cubic box (simple cubic array) vs the
Sangani-Acrivos series, K = F_SA/(6 pi eta a U_s) (definitions in immersed/lbmcases.py
and plugins/lbm/README.md). Usage:
  containers/run python3 bench/drag_table.py
"""
from immersed.lbmcases import fixed_sphere_drag

cases = [(4, 14), (4, 20), (6, 21), (6, 30), (8, 28), (8, 40)]
print("| a/dx | L/dx | c | K_SA | K (BFL) | err BFL | K (bounce-back) | err BB | steps |")
print("|---|---|---|---|---|---|---|---|---|")
for a, L in cases:
    rb = fixed_sphere_drag(a, L, True)
    rs = fixed_sphere_drag(a, L, False)
    print(f"| {a} | {L} | {rb['c']:.4f} | {rb['K_SA']:.4f} | {rb['K']:.4f} | {100 * rb['err']:+.2f} % | "
          f"{rs['K']:.4f} | {100 * rs['err']:+.2f} % | {rb['steps']} |", flush=True)
