"""DEM-only cost per particle-step of both backends on the same bed, same law (smoke:
kn 1e4, gamma_n 0.057, kt 0.8 kn, mu 0.4, dt 1e-6 s, theta 26 deg), no fluid, 1 thread /
1 rank, measured back to back in one session:

    containers/run python3 bench/backends_cost.py BED.parquet [NSTEPS] [REPLICATE]

REPLICATE k (default 1) tiles the bed k x k times in x and y (the same packing, k^2 the
grains), for a size where per-step overheads do not dominate. Prints one JSON line."""
import json
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
from immersed import bedio, liggghtsinput

bed_path, n = sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 5000
k = int(sys.argv[3]) if len(sys.argv) > 3 else 1
bed, meta = bedio.read_bed(bed_path)
tmp = Path(tempfile.mkdtemp())
if k > 1:
    tiles = []
    for i in range(k):
        for j in range(k):
            t = bed.copy()
            t["x"] += i * meta["L_x"]
            t["y"] += j * meta["L_y"]
            tiles.append(t)
    bed = pd.concat(tiles, ignore_index=True)
    bed = pd.concat([bed[bed.fixed], bed[~bed.fixed]], ignore_index=True)
    bed["id"] = range(len(bed))
    meta = dict(meta, L_x=k * meta["L_x"], L_y=k * meta["L_y"], N_mobile=int((~bed.fixed).sum()),
                N_fixed=int(bed.fixed.sum()))
    bedio.write_bed(tmp, "bed_tiled", bed, meta)
    bed_path = str(tmp / "bed_tiled.parquet")
env = dict(os.environ, OMP_NUM_THREADS="1")

y = subprocess.run(["yade", "-j", "1", "-n", "-x", str(ROOT / "bench" / "yade_dem_cost.py"), bed_path, str(n)],
                   capture_output=True, text=True, env=env)
ry = json.loads([l for l in y.stdout.splitlines() if l.startswith("RESULT ")][-1][7:])

d = meta["d_mean"]
(tmp / "bed.data").write_text(liggghtsinput.data_file(bed, meta, 2600.0, meta["z_base"] + meta["H_s"] + 30 * d, "bench"))
LAW = {"kn": 1e4, "kt_over_kn": 0.8, "gamma_n": 0.057, "gamma_t": 0.0, "mu_s": 0.4}   # the smoke law
(tmp / "in.bench").write_text(f"""{liggghtsinput.SETUP}{liggghtsinput.READ_BED}{liggghtsinput.groups_and_neighbour(d)}{liggghtsinput.contact_law(LAW)}timestep 1e-6
fix integr mobile nve/sphere
fix grav all gravity 9.81 vector 0.4383711467890774 0 -0.898794046299167
thermo 100000
run 100
run {n}
""")
g = subprocess.run([str(ROOT / "build" / "bin" / "liggghts-lbm"), "-in", "in.bench", "-log", "none"], cwd=tmp,
                   capture_output=True, text=True, env=env)
loop = float(re.findall(r"^Loop time of (\S+)", g.stdout, re.M)[-1])
rl = {"wall": loop, "particles": len(bed), "steps": n, "us_per_particle_step": 1e6 * loop / (n * len(bed))}
print(json.dumps({"bed": sys.argv[1], "replicate": k, "yade": ry, "liggghts": rl,
                  "ratio_yade_over_liggghts": ry["us_per_particle_step"] / rl["us_per_particle_step"]}))
