"""Restart of fix lbm/fluid: run N steps, write_restart (the fix writes the fluid checkpoint
named by `checkpoint`), read it back in a new process with `resume`, run N more: the grain
ends exactly where the uninterrupted 2N-step run puts it (same held forces, same velocity
sums, same fluid populations), and the fix refuses a checkpoint of another lattice."""
import re

from liggghts_box import one_grain_box

HEAD = one_grain_box(0.0011)
FIXES = """
fix integr all nve/sphere
fix grav all gravity 9.81 vector 0.3 0 -1
fix fl all lbm/fluid dx {dx} z_bottom 0 z_top 0.003 rho 1000 eta 0.025 substeps 7 interpolated yes checkpoint fluid.*.lbm {extra}
timestep 1e-5
"""
TAIL = """
variable x equal x[1]
variable vx equal vx[1]
variable vz equal vz[1]
variable wy equal omegay[1]
print "STATE ${x} ${vx} ${vz} ${wy}"
"""


def state(p):
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-2000:]
    return [float(v) for v in re.findall(r"^STATE (.*)$", p.stdout, re.M)[-1].split()]


def test_restart_continues_exactly(run_liggghts, tmp_path):
    full = state(run_liggghts(HEAD + FIXES.format(dx=1e-4, extra="") + "run 300\n" + TAIL, name="in.full"))
    first = run_liggghts(HEAD + FIXES.format(dx=1e-4, extra="") + "run 150\nwrite_restart r.150\n" + TAIL, name="in.a")
    state(first)
    assert (tmp_path / "fluid.150.lbm").exists()
    again = run_liggghts("atom_style granular\natom_modify map array sort 0 0.0\nnewton off\n"
                         "communicate single vel yes\nread_restart r.150\nneighbor 0.0001 bin\n"
                         + FIXES.format(dx=1e-4, extra="resume fluid.150.lbm") + "run 150\n" + TAIL, name="in.b")
    resumed = state(again)
    assert full[2] < 0 and full[1] > 0
    for u, v in zip(full, resumed):
        assert abs(u - v) <= 1e-12 * max(abs(u), 1e-300), (full, resumed)


def test_resume_of_another_lattice_is_refused(run_liggghts, tmp_path):
    state(run_liggghts(HEAD + FIXES.format(dx=1e-4, extra="") + "run 14\nwrite_restart r.14\n" + TAIL, name="in.a"))
    p = run_liggghts(HEAD + FIXES.format(dx=2e-4, extra="resume fluid.14.lbm") + "run 7\n", name="in.c")
    out = p.stdout + p.stderr
    assert "ERROR" in out and "keyword 'resume'" in out, out[-2000:]
