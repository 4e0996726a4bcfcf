"""Decodes the blobs of a sweep database (docs/database.md, "Blobs"): final states, frames and
run checkpoints, as engine/src/state_io.cpp, run_protocol.cpp and slurry_run.cpp write them.

A stored blob may be sealed: "SWEEPSUM" (8 bytes), the payload's length (u64) and its 64-bit
FNV-1a hash (u64), then the payload. Final states and checkpoints are sealed, frames are not.
The payload of a particle state: "SWEEPCKP", the format version (u32; 1 or 2), then the
particle block. A particle block: n_agents (u64), step (i64), time [s] (f64), then the arrays
r [m], v [m/s], a [m/s^2], r_binned [m] and, from version 2 on, vc [m/s], each a count (u64)
and that many (x, y) pairs of f64. Agents come first, then the wall particles. All numbers
little-endian.
"""

import dataclasses
import struct

import numpy as np

SEAL_MAGIC = b"SWEEPSUM"
STATE_MAGIC = b"SWEEPCKP"
RUN_MAGIC = b"SWEEPRUN"
SLURRY_MAGIC = b"SWEEPSLR"
#: The particle-state format versions this reader knows (engine::kCheckpointVersion).
STATE_VERSIONS = (1, 2)
#: The run and slurry checkpoint versions this reader knows.
CHECKPOINT_VERSIONS = (1, 2)

_FNV_OFFSET = 0xCBF29CE484222325
_FNV_PRIME = 0x100000001B3
_MASK = (1 << 64) - 1


class BlobError(ValueError):
    """A blob that is damaged, truncated or of an unknown format."""


def fnv1a(data):
    """The 64-bit FNV-1a hash of `data` (bytes), as the seal holds it."""
    h = _FNV_OFFSET
    for byte in data:
        h = ((h ^ byte) * _FNV_PRIME) & _MASK
    return h


def is_sealed(blob):
    return len(blob) >= 24 and bytes(blob[:8]) == SEAL_MAGIC


def unseal(blob, verify=True):
    """The payload of a sealed blob (its length and checksum checked); an unsealed blob as it
    is."""
    blob = bytes(blob)
    if not is_sealed(blob):
        return blob
    length, checksum = struct.unpack_from("<QQ", blob, 8)
    payload = blob[24:]
    if length != len(payload):
        raise BlobError(f"stored blob is damaged: {len(payload)} bytes where its seal says "
                        f"{length}")
    if verify and fnv1a(payload) != checksum:
        raise BlobError("stored blob is damaged: its checksum does not match its bytes")
    return payload


@dataclasses.dataclass
class State:
    """A particle state: agents (or a slurry's grains) first, then the wall particles."""

    n_agents: int
    step: int
    time: float  #: simulated time [s]
    r: np.ndarray  #: positions, N x 2 [m], the arena's centre at the origin
    v: np.ndarray  #: velocities, N x 2 [m/s]
    a: np.ndarray  #: accelerations of the last force evaluation, N x 2 [m/s^2]
    r_binned: np.ndarray  #: positions at the last rebuild of the cell bins (may be empty)
    vc: np.ndarray  #: held crowd velocity per agent (empty unless crowd_interval > 1)
    format_version: int = 2

    @property
    def n(self):
        return len(self.r)

    @property
    def n_walls(self):
        return len(self.r) - self.n_agents

    def kinds(self, moving="agent"):
        """Per particle "agent" (or `moving`, e.g. "grain") or "wall"."""
        out = np.full(self.n, "wall", dtype=object)
        out[: self.n_agents] = moving
        return out


class _Reader:
    def __init__(self, data):
        self.data = data
        self.pos = 0

    def take(self, n):
        if len(self.data) - self.pos < n:
            raise BlobError("blob is truncated")
        out = self.data[self.pos : self.pos + n]
        self.pos += n
        return out

    def u32(self):
        return struct.unpack("<I", self.take(4))[0]

    def u64(self):
        return struct.unpack("<Q", self.take(8))[0]

    def i64(self):
        return struct.unpack("<q", self.take(8))[0]

    def f64(self):
        return struct.unpack("<d", self.take(8))[0]

    def text(self):
        return self.take(self.u64()).decode("utf-8")

    def f64s(self):
        n = self.u64()
        return np.frombuffer(self.take(8 * n), dtype="<f8").copy()

    def vec2s(self):
        n = self.u64()
        if (len(self.data) - self.pos) // 16 < n:
            raise BlobError("blob is truncated")
        return np.frombuffer(self.take(16 * n), dtype="<f8").reshape(n, 2).copy()

    def at_end(self):
        return self.pos == len(self.data)


def _particles(reader, with_crowd_velocity, version):
    n_agents = reader.u64()
    step = reader.i64()
    time = reader.f64()
    r, v, a, r_binned = reader.vec2s(), reader.vec2s(), reader.vec2s(), reader.vec2s()
    vc = reader.vec2s() if with_crowd_velocity else np.zeros((0, 2))
    n = len(r)
    if (len(v) != n or len(a) != n or (len(r_binned) and len(r_binned) != n)
            or (len(vc) and len(vc) != n_agents) or n_agents > n):
        raise BlobError("particle block is inconsistent (array sizes differ)")
    return State(n_agents, step, time, r, v, a, r_binned, vc, version)


def decode_state(blob, verify=True):
    """A final state's or a frame's blob (sealed or not) as a State."""
    reader = _Reader(unseal(blob, verify))
    if len(reader.data) < 12 or reader.take(8) != STATE_MAGIC:
        raise BlobError("not a sweep particle state (bad magic)")
    version = reader.u32()
    if version not in STATE_VERSIONS:
        raise BlobError(f"particle state format version {version} is not supported "
                        f"(this reader knows {STATE_VERSIONS})")
    state = _particles(reader, version >= 2, version)
    if not reader.at_end():
        raise BlobError("particle state has trailing bytes")
    return state


@dataclasses.dataclass
class Checkpoint:
    """The head of a run in flight's checkpoint: its kind, the particle state it stopped in
    and, for crowd runs, the series so far. `rest` holds the remaining bytes (the
    accumulators of the measurement window) undecoded."""

    kind: str  #: "crowd", or a slurry's scenario ("drum", "incline_dam")
    version: int
    steps_per_sample: int
    dt: float  #: [s]
    state: State
    stage: int  #: 0 equilibrating, 1 measuring, 2 done
    series: np.ndarray  #: crowd: samples x (t_s, V, vr, vtheta, speed, polarization)
    rest: bytes


def decode_checkpoint(blob, verify=True):
    """A `checkpoints` blob (sealed) as a Checkpoint."""
    reader = _Reader(unseal(blob, verify))
    magic = reader.take(8)
    if magic not in (RUN_MAGIC, SLURRY_MAGIC):
        raise BlobError("not a sweep run checkpoint (bad magic)")
    version = reader.u32()
    if version not in CHECKPOINT_VERSIONS:
        raise BlobError(f"checkpoint version {version} is not supported")
    kind = "crowd" if magic == RUN_MAGIC else reader.text()
    steps_per_sample = reader.i64()
    dt = reader.f64()
    state = _particles(reader, version >= 2, 2 if version >= 2 else 1)
    stage = reader.u32()
    series = np.zeros((0, 6))
    if magic == RUN_MAGIC:
        n = reader.u64()
        series = np.frombuffer(reader.take(48 * n), dtype="<f8").reshape(n, 6).copy()
    return Checkpoint(kind, version, steps_per_sample, dt, state, stage, series,
                      reader.data[reader.pos:])
