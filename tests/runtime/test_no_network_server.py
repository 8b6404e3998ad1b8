"""No process the project starts can be reached over the network.

YADE's main program opens a Python console (port 9000 and up, 6-letter cookie) and an
XML-RPC server (port 21000 and up) on every interface before it runs any script. The
project's runtime turns them off (containers/pystartup/sitecustomize.py imports
immersed/yade_noremote.py) and runs every command in a network namespace with only a
loopback device (containers/run). These tests look at the sockets a real `yade -n -x`
process holds, the way every project script (prepare, runs, repose, workflow jobs) starts."""
import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
STARTUP = str(REPO / "containers" / "pystartup")

# Inside YADE: the TCP/UDP sockets of this process in state LISTEN (tcp) or bound (udp),
# from /proc/self/net/* matched against the socket inodes of /proc/self/fd.
LISTENING = textwrap.dedent(r'''
    import json, os, sys
    inodes = set()
    for fd in os.listdir("/proc/self/fd"):
        try:
            link = os.readlink(f"/proc/self/fd/{fd}")
        except OSError:
            continue
        if link.startswith("socket:["):
            inodes.add(link[8:-1])
    found = []
    for proto in ("tcp", "tcp6", "udp", "udp6"):
        try:
            lines = open(f"/proc/self/net/{proto}").read().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            f = line.split()
            local, state, inode = f[1], f[3], f[9]
            if inode in inodes and (state == "0A" or proto.startswith("udp")):
                found.append({"proto": proto, "port": int(local.split(":")[1], 16)})
    print("LISTENING " + json.dumps(found))
''')


def listening(tmp_path, env_extra=None, strip_startup=False, yade_args=()):
    script = tmp_path / "listening.py"
    script.write_text(LISTENING)
    env = dict(os.environ, **(env_extra or {}))
    if strip_startup:
        env["PYTHONPATH"] = os.pathsep.join(p for p in env.get("PYTHONPATH", "").split(os.pathsep)
                                            if p.rstrip("/") != STARTUP.rstrip("/") and "pystartup" not in p)
    p = subprocess.run(["yade", *yade_args, "-n", "-x", str(script)], capture_output=True, text=True,
                       errors="replace", timeout=300, env=env, cwd=tmp_path)
    assert p.returncode == 0, p.stderr[-2000:]
    line = [l for l in p.stdout.splitlines() if l.startswith("LISTENING ")]
    assert line, p.stdout[-2000:]
    return json.loads(line[-1][len("LISTENING "):]), p.stdout


def test_yade_listens_on_nothing(tmp_path):
    """A yade process of the project holds no listening socket and prints no cookie."""
    found, out = listening(tmp_path)
    assert found == [], found
    assert "auth cookie" not in out and "XMLRPC" not in out


def test_yade_without_the_hook_would_listen(tmp_path):
    """The control that shows the test above can fail: the same yade without the startup
    module opens its console (port >= 9000) and its info server (port >= 21000)."""
    found, out = listening(tmp_path, strip_startup=True)
    ports = sorted(f["port"] for f in found if f["proto"].startswith("tcp"))
    assert any(9000 <= p < 21000 for p in ports) and any(p >= 21000 for p in ports), (ports, out[-500:])


def test_yade_L_option_turns_the_servers_off(tmp_path):
    """Outside the runtime (a YADE of your own): `yade -L immersed.yade_noremote` does the same."""
    found, _ = listening(tmp_path, strip_startup=True, yade_args=("-L", "immersed.yade_noremote"))
    assert found == [], found


@pytest.mark.skipif(os.environ.get("IMMERSED_RUNTIME") != "1" or os.environ.get("IMMERSED_NETWORK") == "1",
                    reason="the network namespace is the project runtime's (containers/run)")
def test_runtime_has_only_loopback():
    """containers/run: the command's network namespace has a loopback device and nothing else."""
    devices = [l.split(":")[0].strip() for l in Path("/proc/net/dev").read_text().splitlines()[2:]]
    assert devices == ["lo"], devices


@pytest.mark.skipif(os.environ.get("IMMERSED_RUNTIME") != "1", reason="the umask is set by containers/run")
def test_outputs_are_not_world_readable(tmp_path):
    """containers/run's umask 027: what a run writes (logs included) has no permissions for others."""
    f = tmp_path / "x.log"
    subprocess.run([sys.executable, "-c", f"open({str(f)!r}, 'w').write('x')"], check=True)
    assert f.stat().st_mode & 0o007 == 0, oct(f.stat().st_mode)
