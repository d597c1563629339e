# SPDX-License-Identifier: GPL-2.0-only
"""The manifest of a recorded state's files (<stem>.check, written by the decks' command state_files
before the state's row; doc/state_files.md): one line per file, "<suffix> <bytes> <crc32 in hex>".
The Python twin of src/whole_files.h: zlib's CRC-32 is the one the plugin computes."""
import os
import zlib

STATE_FILE_SUFFIXES = ("restart", "grains", "contacts")


def digest(path):
    """(bytes, CRC-32) of a file."""
    crc, size = 0, 0
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            crc = zlib.crc32(block, crc)
            size += len(block)
    return size, crc


def manifest(stem):
    """{suffix: (bytes, crc)} of <stem>.check, or None if the state has none (written before manifests)."""
    path = stem + ".check"
    if not os.path.isfile(path):
        return None
    listed = {}
    with open(path) as handle:
        for line in handle:
            words = line.split()
            if len(words) == 3 and words[1].isdigit():
                listed[words[0]] = (int(words[1]), int(words[2], 16))
    return listed


def file_problem(stem, suffix):
    """What is wrong with <stem>.<suffix> against the state's manifest, or None (also if it has none)."""
    listed = manifest(stem)
    path = f"{stem}.{suffix}"
    if listed is None:
        return None
    if suffix not in listed:
        return f"{path} is not listed in {stem}.check"
    if not os.path.isfile(path):
        return f"{path} is missing"
    if digest(path) != listed[suffix]:
        return f"{path} differs from its size and checksum in {stem}.check (corrupt)"
    return None
