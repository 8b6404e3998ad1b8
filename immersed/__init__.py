"""immersed: what every backend of the immersed-avalanches study shares.

Modules (no DEM code is imported at package import; YADE and lbmcore only where used):

- bedio       the common bed format (read, write, checks), exact sphere-slab volumes
- runparams   run parameters: profiles (profiles/run, prepare, openfoam) + --set, ranges
- runsetup    a run's bed loaded and checked, DEM time step check, run geometry
- runident    the run contract: identity of a checkpoint, folder lock, raw file list
- provenance  the code version every output records
- yadescene   the YADE scene: periodic cell, contact law, relaxation (needs YADE)
- foamio      OpenFOAM field and cloud files (the OpenFOAM backend)
- packing     random periodic sphere packings (permeability check)
- lbmcases    the LBM core's validation cases and their analytic references
- rawschema   the raw output files and columns every backend writes
- runjson     run.json's key set
- wfutil      names, grid, figure lists and parameters of the Snakemake workflow
- run_backend the workflow's restartable run of one case
- records_tree  the workflow over committed records (make paper-figures)
"""
