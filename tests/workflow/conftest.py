"""tests/workflow: skips the folder where snakemake is not installed (outside the runtime)."""
import pytest

collect_ignore = []
try:
    import snakemake  # noqa: F401
except ImportError:
    collect_ignore = ["test_dryrun.py", "test_pipeline.py", "test_restart.py"]
