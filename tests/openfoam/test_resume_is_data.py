"""cases/openfoam/avalanche.py --resume: what the earlier process left in the case is data.
OpenFOAM compiles and runs #codeStream / coded boundary conditions and loads `libs`; a
directive planted in a time folder must be refused (one line, exit 65) before OpenFOAM runs."""
from of_helpers import D, avalanche, error_lines, needs_openfoam, write_bed


def test_planted_code_directive_refused(tmp_path):
    needs_openfoam()
    L, r = 4 * D, D / 2
    rows = [(0.5 * D, 0.5 * D, r, r, 1), (2 * D, 2 * D, 2 * D, r, 0)]
    bed = write_bed(tmp_path, "bed_one", rows, L, z_base=D, H_s=2.5 * D)
    out = tmp_path / "run"
    args = ("--bed", bed, "--profile", "smoke", "--theta", 0, "--out", out, "--set", "sample_grains=5e-5",
            "--set", "sample_fluid=5e-5")
    p = avalanche(*args, "--set", "t_end=5e-5")
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    case = out / "case"
    times = sorted((d for d in case.iterdir() if d.is_dir() and d.name.replace(".", "").replace("e-", "").isdigit()),
                   key=lambda d: float(d.name))
    field = next(f for f in times[-1].iterdir() if f.is_file())
    marker = tmp_path / "PWNED"
    field.write_text(field.read_text() + f'\nplanted #codeStream {{ code #{{ system("touch {marker}"); #}}; }};\n')
    p = avalanche(*args, "--set", "t_end=1e-4", "--resume")
    lines = error_lines(p)
    assert p.returncode == 65 and len(lines) == 1 and "#codeStream" in lines[0] and "cannot be resumed" in lines[0], \
        p.stderr[-2000:]
    assert not marker.exists()
