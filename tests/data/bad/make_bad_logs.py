#!/usr/bin/env python3
"""Writes the bad logs and checkpoints of tests/data/bad/ from the fuzz seeds
(tests/fuzz/corpus/log/pendulum.flog, checkpoint/pendulum_20.ckpt, recorded
from tests/fuzz/assets/pendulum.yaml, whose paths are relative to that folder:
the tests run `fulcrum` there). Each file has one defect (docs/logs.md has the
format). Run from the repository root: python3 tests/data/bad/make_bad_logs.py"""
import json
import struct

LOG = open("tests/fuzz/corpus/log/pendulum.flog", "rb").read()
CKPT = open("tests/fuzz/corpus/checkpoint/pendulum_20.ckpt", "rb").read()
OTHER = open("tests/fuzz/corpus/checkpoint/humanoid_4.ckpt", "rb").read()
RUN = open("tests/fuzz/corpus/checkpoint/pendulum_run_20.ckpt", "rb").read()  # with the run state
OUT = "tests/data/bad/"

H = struct.unpack("<Q", LOG[16:24])[0]
R = struct.unpack("<Q", LOG[24:32])[0]
header = json.loads(LOG[40:40 + H])
data = LOG[40 + H:]
fields = [f["name"] for f in header["fields"]]


def write(name, b):
    open(OUT + name, "wb").write(b)


def with_header(h):
    text = json.dumps(h, separators=(",", ":")).encode()
    return LOG[:16] + struct.pack("<Q", len(text)) + LOG[24:40] + text + data


def set_field(b, record, field, value):
    at = 40 + H + record * R + 8 * fields.index(field)
    return b[:at] + struct.pack("<d", value) + b[at + 8:]


write("log_empty.flog", b"")
write("log_not_a_log.flog", b"this is not a log\n")
write("log_truncated_prefix.flog", LOG[:20])
write("log_truncated_header.flog", LOG[:40 + H // 2])
write("log_truncated_records.flog", LOG[:40 + H + 7 * R + 100])
write("log_version.flog", LOG[:8] + struct.pack("<I", 2) + LOG[12:])
write("log_header_not_json.flog", LOG[:40] + b"X" + LOG[41:])
h = dict(header); h["planned_steps"] = 1.5e300
write("log_planned_steps_float.flog", with_header(h))
h = dict(header); h["start_step"] = -1
write("log_start_step_negative.flog", with_header(h))
h = dict(header); h["record_size"] = R + 8
write("log_record_size.flog", with_header(h))
# The hash field of record 3 changed: the whole-run hash no longer matches.
at = 40 + H + 3 * R + R - 8
write("log_tampered_hash.flog", LOG[:at] + bytes([LOG[at] ^ 1]) + LOG[at + 1:])
# The trailer counts one record more than the file holds.
T = struct.unpack("<Q", LOG[-16:-8])[0]
tr = len(LOG) - T
n = struct.unpack("<Q", LOG[tr + 8:tr + 16])[0]
write("log_trailer_count.flog", LOG[:tr + 8] + struct.pack("<Q", n + 1) + LOG[tr + 16:])
# A recorded external wrench that is not finite (the records' hashes are the
# state hashes, so the reader accepts it; replay must refuse to feed it back).
write("log_nan_wrench.flog", set_field(LOG, 5, "ext.upper.fx", float("nan")))
# A recorded model hash that the model does not give (both the prefix and the header).
h = dict(header); h["model_hash"] = "0x0123456789abcdef"
b = with_header(h)
write("log_model_hash.flog", b[:32] + struct.pack("<Q", 0x0123456789abcdef) + b[40:])

def fnv1a(b):
    h = 1469598103934665603
    for x in b:
        h = ((h ^ x) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def sealed(b):
    """The checkpoint with its trailing checksum recomputed (a defect behind it)."""
    return b[:-8] + struct.pack("<Q", fnv1a(b[:-8]))


# Checkpoints: magic, version, reserved, model/scenario/state hash, step, t,
# then q (count + values: position, quaternion w x y z, joints), v, ...
q0 = 64
write("ckpt_empty.ckpt", b"")
write("ckpt_not_a_checkpoint.ckpt", b"FULCRLOG" + CKPT[8:])
write("ckpt_truncated.ckpt", CKPT[:len(CKPT) // 2])
# An older format (3: before the run state), as an older Fulcrum wrote it.
write("ckpt_version.ckpt", CKPT[:8] + struct.pack("<I", 3) + CKPT[12:-16] + CKPT[-8:])
write("ckpt_nan_q.ckpt", sealed(CKPT[:q0] + struct.pack("<d", float("nan")) + CKPT[q0 + 8:]))
quat = struct.unpack("<4d", CKPT[q0 + 24:q0 + 56])
write("ckpt_quaternion.ckpt", sealed(CKPT[:q0 + 24] + struct.pack("<4d", *[2 * x for x in quat]) + CKPT[q0 + 56:]))
write("ckpt_step_beyond.ckpt", sealed(CKPT[:40] + struct.pack("<Q", 1000000) + CKPT[48:]))
write("ckpt_state_hash.ckpt", sealed(CKPT[:32] + struct.pack("<Q", 0x0123456789abcdef) + CKPT[40:]))
write("ckpt_checksum.ckpt", CKPT[:-1] + bytes([CKPT[-1] ^ 1]))
write("ckpt_negative_step.ckpt", sealed(CKPT[:40] + struct.pack("<q", -5) + CKPT[48:]))
write("ckpt_other_model.ckpt", OTHER)
# The run state (19 words before the checksum) with a wrong layout tag.
rs = len(RUN) - 8 - 19 * 8
write("ckpt_run_state.ckpt", sealed(RUN[:rs] + struct.pack("<Q", 0x0123456789abcdef) + RUN[rs + 8:]))
write("ckpt_huge_count.ckpt", CKPT[:56] + struct.pack("<Q", 1 << 62) + CKPT[64:])
