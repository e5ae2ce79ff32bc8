"""Reads the 8-bit binary PGM (P5) and PPM (P6) files oiiotool writes, for the measuring scripts
(keyframe_coverage.py, legibility.py)."""
import sys


def read_netpbm(path):
    """Returns (kind, width, height, pixel bytes); kind is b"P5" (grey) or b"P6" (RGB)."""
    data = open(path, "rb").read()
    fields, offset = [], 0
    while len(fields) < 4:  # magic, width, height, maxval; no comments in oiiotool's output
        while data[offset : offset + 1].isspace():
            offset += 1
        end = offset
        while end < len(data) and not data[end : end + 1].isspace():
            end += 1
        if end == offset:
            sys.exit(f"{path}: its header ends early")
        fields.append(data[offset:end])
        offset = end
    kind, width, height = fields[0], int(fields[1]), int(fields[2])
    if kind not in (b"P5", b"P6") or int(fields[3]) > 255:
        sys.exit(f"{path}: not an 8-bit binary PGM or PPM")
    channels = 1 if kind == b"P5" else 3
    return kind, width, height, data[offset + 1 : offset + 1 + width * height * channels]
