"""sweep_results: read a sweep results database from Python.

    import sweep_results as sr
    db = sr.open("results/sweep.db")    # read-only; default $SWEEP_DB, else results/sweep.db
    db.table("hysteresis")             # a pandas DataFrame (numpy structured array without pandas)
    db.units("results")                # {"Vavg": "U", ...} from the database's units table
    db.final_state(run_id).r           # N x 2 positions [m], agents first, then walls

The blob format and the units: docs/database.md.
"""

from .analysis import disk_distance_density, radial_distribution, seed_statistics
from .blobs import (BlobError, Checkpoint, State, decode_checkpoint, decode_state, fnv1a,
                    is_sealed, unseal)
from .database import DEFAULT_DATABASE, Database, default_path, open, structured_array

__version__ = "0.1.0"

__all__ = [
    "BlobError", "Checkpoint", "DEFAULT_DATABASE", "Database", "State", "decode_checkpoint",
    "decode_state", "default_path", "disk_distance_density", "fnv1a", "is_sealed", "open",
    "radial_distribution", "seed_statistics", "structured_array", "unseal",
]
