"""YADE without its network servers.

Every interactive or batch `yade` process starts two servers before it runs its script
(yade.remote.runServers, called unconditionally by YADE's main program): a Python console
on TCP port 9000 and up, guarded only by a 6-letter cookie that YADE prints on stdout, and
an XML-RPC info server on port 21000 and up, both bound to every interface. Anyone who can
reach the port and read (or guess) the cookie runs Python with the rights of the process.
The project never uses them.

Importing this module before YADE starts installs an import hook that replaces
``yade.remote.runServers`` by a function that opens nothing. Inside the project runtime it
is imported at every Python start (containers/pystartup/sitecustomize.py, on the runtime's
PYTHONPATH). With a YADE of your own, either put containers/pystartup on PYTHONPATH or
start YADE with ``yade -L immersed.yade_noremote ...`` (YADE's -L imports a module before
its own libraries).
"""
import importlib.abc
import importlib.machinery
import sys

TARGET = "yade.remote"


def no_servers():
    """yade.remote.runServers of this project: no console, no info server, no port."""
    return None


class _Loader(importlib.abc.Loader):
    def __init__(self, inner):
        self.inner = inner

    def create_module(self, spec):
        return self.inner.create_module(spec)

    def exec_module(self, module):
        self.inner.exec_module(module)
        module.runServers = no_servers


class _Finder(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name != TARGET:
            return None
        spec = importlib.machinery.PathFinder.find_spec(name, path, target)
        if spec is None or spec.loader is None:
            return spec
        spec.loader = _Loader(spec.loader)
        return spec


def install():
    """Install the hook (once); patch yade.remote at once if it is already imported."""
    if TARGET in sys.modules:
        sys.modules[TARGET].runServers = no_servers
    if not any(isinstance(f, _Finder) for f in sys.meta_path):
        sys.meta_path.insert(0, _Finder())


install()
