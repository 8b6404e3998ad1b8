"""The three runtime recipes (Containerfile, Apptainer definition, build-root) must not
drift apart: each must hand the same files to the same provisioning script, and the
package list must be the only place packages are named."""
import re
from pathlib import Path

C = Path(__file__).resolve().parents[2] / "containers"
RECIPE_FILES = ["packages.txt", "requirements.txt", "requirements-nodeps.txt", "sources.sha256", "provision.sh"]


def containerfile_instructions():
    lines, cur = [], ""
    for raw in (C / "Containerfile").read_text().splitlines():
        s = raw.strip()
        if not s or s.startswith("#"):
            continue
        cur += s[:-1] + " " if s.endswith("\\") else s
        if not s.endswith("\\"):
            lines.append(cur)
            cur = ""
    assert cur == "", "Containerfile ends inside a continued line"
    return lines


def test_containerfile_syntax_and_files():
    ins = containerfile_instructions()
    known = {"ARG", "FROM", "COPY", "RUN", "ENV", "WORKDIR", "CMD", "LABEL", "USER", "ENTRYPOINT"}
    for line in ins:
        assert line.split()[0] in known, f"unknown Containerfile instruction: {line}"
    froms = [l for l in ins if l.startswith("FROM")]
    assert len(froms) == 1
    args = {l.split()[1].split("=")[0]: l.split("=", 1)[1] for l in ins if l.startswith("ARG ")}
    base = froms[0].split()[1]
    base = args.get(base.strip("${}"), base)
    assert base.startswith("debian:trixie"), base
    copies = [l for l in ins if l.startswith("COPY")]
    assert len(copies) == 1
    parts = copies[0].split()[1:]
    assert sorted(parts[:-1]) == sorted(RECIPE_FILES) and parts[-1] == "/opt/provision/"
    assert any(re.match(r"RUN bash /opt/provision/provision\.sh$", l) for l in ins)


def parse_apptainer():
    header, sections, cur = {}, {}, None
    for raw in (C / "apptainer.def").read_text().splitlines():
        if raw.strip().startswith("#") or not raw.strip():
            continue
        if raw.startswith("%"):
            cur = raw.split()[0][1:]
            assert cur not in sections, f"section %{cur} twice"
            sections[cur] = []
        elif cur is None:
            k, v = raw.split(":", 1)
            header[k.strip()] = v.strip()
        else:
            sections[cur].append(raw.strip())
    return header, sections


def test_apptainer_def_syntax_and_files():
    header, sections = parse_apptainer()
    assert header["Bootstrap"] == "debootstrap"
    assert header["OSVersion"] == "trixie"
    assert "MirrorURL" in header
    known = {"files", "post", "environment", "runscript", "labels", "help", "test", "setup", "arguments"}
    assert set(sections) <= known, set(sections) - known
    files = {l.split()[0]: l.split()[1] for l in sections["files"]}
    assert sorted(files) == sorted(RECIPE_FILES)
    assert all(dst == f"/opt/provision/{src}" for src, dst in files.items())
    assert any("bash /opt/provision/provision.sh" in l for l in sections["post"])


def test_build_root_uses_same_recipe():
    br = (C / "build-root").read_text()
    for f in RECIPE_FILES:
        assert f'"$here/{f}"' in br, f"build-root does not copy/hash {f}"
    assert "/opt/provision/provision.sh" in br


def test_packages_named_only_in_package_list():
    """provision.sh installs what packages.txt lists and names no package itself."""
    prov = (C / "provision.sh").read_text()
    assert '"$here/packages.txt"' in prov and '"$here/requirements.txt"' in prov
    assert "apt-get install -y -q --no-install-recommends $pkgs" in prov
    assert len(re.findall(r"^\s*apt-get install", prov, re.M)) == 1
    pkgs = [l.split("#")[0].strip() for l in (C / "packages.txt").read_text().splitlines()]
    pkgs = [p for p in pkgs if p]
    for needed in ["yade", "liggghts", "libliggghts-dev", "openfoam", "python3-venv", "cmake", "g++"]:
        assert needed in pkgs
    assert '"$here/requirements-nodeps.txt"' in prov
    reqs = [l.split("#")[0].strip() for f in ("requirements.txt", "requirements-nodeps.txt")
            for l in (C / f).read_text().splitlines()]
    reqs = [r for r in reqs if r]
    assert all(re.fullmatch(r"[A-Za-z0-9_.\-]+==[0-9][A-Za-z0-9.]*", r) for r in reqs), "unpinned requirement"
    names = {r.split("==")[0].lower() for r in reqs}
    assert {"snakemake", "snakemake-executor-plugin-slurm", "pandas", "pyarrow", "matplotlib", "pytest",
            "jsonschema"} <= names
