# Imported by every Python process of the project runtime (this folder is on its PYTHONPATH,
# containers/run, Containerfile, apptainer.def): YADE started here opens no network server
# (immersed/yade_noremote.py).
import immersed.yade_noremote  # noqa: F401
