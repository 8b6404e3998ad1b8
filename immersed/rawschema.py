"""The raw outputs every backend writes into its run folder (docs/schema.md): the files and
the columns of each table, with their kinds ('f' float64, 'i' int64, 'b' bool). The drivers
write these columns; postproc.schema reads and checks them."""

RAW_FILES = ("run.json", "grains.parquet", "contacts.parquet", "fluid_profiles.parquet")   # run.json last

GRAINS = {"t": "f", "id": "i", "x": "f", "y": "f", "z": "f", "vx": "f", "vy": "f",
          "vz": "f", "wx": "f", "wy": "f", "wz": "f", "r": "f", "fixed": "b"}
CONTACTS = {"t": "f", "id1": "i", "id2": "i", "nx": "f", "ny": "f", "nz": "f",
            "fn": "f", "ftx": "f", "fty": "f", "ftz": "f", "lx": "f", "ly": "f",
            "lz": "f"}
FLUID = {"t": "f", "z": "f", "p_f": "f", "ux": "f", "uy": "f", "uz": "f",
         "solid_fraction": "f"}
