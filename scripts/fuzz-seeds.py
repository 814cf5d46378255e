#!/usr/bin/env python3
"""Writes fuzzer seed inputs (fuzz/fuzz_request.h: a mode byte, then the body) into a folder:
every example of examples/ as a JSON body for its route, diagnose bodies with each of its fields
(band_hz, slip_band_percent, prewhitening, a stored run as source), and recorder files sent as
audio/wav and audio/flac (written by Python's wave module and the flac encoder) and CSV.

    scripts/fuzz-seeds.py OUT                  all seeds (scripts/fuzz.sh)
    scripts/fuzz-seeds.py --no-examples OUT    the diagnose and recorder-file seeds alone: the
                                               committed tests/testdata/fuzz/seeds/, which ctest
                                               replays (tests/api/fuzz_regression_test.cc)
"""
import io
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import wave

ROUTES = ["frequencies", "stiffness", "equilibrium", "force-profile", "diagnose", "sweeps", "transient"]
CSV_MODE, WAV_MODE, FLAC_MODE = 0x80, 0x81, 0x82
SIGNAL_FRAMES = 512  # the shortest records the diagnosis takes are 256 samples


def json_seed(route, body):
    return bytes([ROUTES.index(route)]) + json.dumps(body).encode()


def example_seeds():
    here = os.path.join(os.path.dirname(__file__), "..", "examples")
    seeds = [json_seed(r, {}) for r in ROUTES]
    for name in sorted(os.listdir(here)):
        if name.endswith(".json"):
            doc = json.load(open(os.path.join(here, name)))
            req = doc["request"]
            if doc["route"] == "diagnose":
                req = dict(req, signal=req["signal"][:256])
            seeds.append(json_seed(doc["route"], req))
    return seeds


def impulses(n, rate=12000, every=100):
    """Decaying 2.5 kHz bursts every `every` samples: a record with something to find."""
    return [math.exp(-(i % every) / 8.0) * math.sin(2 * math.pi * 2500 * i / rate) for i in range(n)]


def wav_bytes(samples, width=2, channels=1, rate=12000):
    buf = io.BytesIO()
    with wave.open(buf, "wb") as w:
        w.setnchannels(channels)
        w.setsampwidth(width)
        w.setframerate(rate)
        full = (1 << (8 * width - 1)) - 1
        data = bytearray()
        for v in samples:
            for c in range(channels):
                q = int(round(0.9 * full * v * (1 if c == 0 else -1)))
                data += (q + 128).to_bytes(1, "little") if width == 1 else q.to_bytes(width, "little", signed=True)
        w.writeframes(bytes(data))
    return buf.getvalue()


def flac_bytes(wav):
    if shutil.which("flac") is None:
        return None
    with tempfile.TemporaryDirectory() as d:
        src, dst = os.path.join(d, "in.wav"), os.path.join(d, "out.flac")
        open(src, "wb").write(wav)
        subprocess.run(["flac", "--silent", "--force", "--no-padding", "-o", dst, src], check=True,
                       stderr=subprocess.DEVNULL)
        return open(dst, "rb").read()


def diagnose_seeds():
    x = [round(v, 5) for v in impulses(SIGNAL_FRAMES)]
    base = {"signal": x, "sample_rate_hz": 12000, "speed_rpm": 1796}
    bodies = [
        dict(base, band_hz=[2000, 4000]),
        dict(base, band_hz=[5999, 6000]),
        dict(base, slip_band_percent=0),
        dict(base, slip_band_percent=20, prewhitening="autoregressive"),
        dict(base, prewhitening="none", window="flattop", include=["kurtogram", "signal"]),
        # The fuzz target's stand-in store, by the id's first digit (fuzz_request.h).
        {"source": {"run_id": "0123456789abcdef01234567"}},
        {"source": {"run_id": "0123456789abcdef01234567", "channel": "force.z"}},
        {"source": {"run_id": "4123456789abcdef01234567", "channel": "signal"}, "band_hz": [100, 900]},
        {"source": {"run_id": "6123456789abcdef01234567", "channel": "bearings[1].velocity.x"}},
        {"source": {"run_id": "8123456789abcdef01234567"}},
        {"source": {"run_id": "f123456789abcdef01234567"}, "speed_rpm": 750},
        {"source": {"run_id": "0123456789abcdef01234567"}, "signal": [1, 2]},
    ]
    seeds = [json_seed("diagnose", b) for b in bodies]
    csv = "".join("%g\n" % v for v in x).encode()
    seeds.append(bytes([CSV_MODE]) + csv)
    mono = wav_bytes(impulses(SIGNAL_FRAMES))
    stereo24 = wav_bytes(impulses(SIGNAL_FRAMES), width=3, channels=2)
    seeds += [bytes([WAV_MODE, 0]) + mono,
              bytes([WAV_MODE, 1]) + stereo24,
              bytes([WAV_MODE, 0]) + wav_bytes(impulses(SIGNAL_FRAMES), width=1),
              bytes([WAV_MODE, 0]) + mono[: len(mono) // 2],  # truncated
              bytes([WAV_MODE, 0]) + wav_bytes([])]  # no frames
    flac = flac_bytes(stereo24)
    if flac is not None:
        seeds += [bytes([FLAC_MODE, 1]) + flac,
                  bytes([FLAC_MODE, 0]) + flac[: len(flac) * 8 // 10],  # truncated
                  bytes([WAV_MODE, 0]) + flac]  # mislabelled
    return seeds


def main():
    args = sys.argv[1:]
    with_examples = "--no-examples" not in args
    out = [a for a in args if not a.startswith("--")][0]
    os.makedirs(out, exist_ok=True)
    seeds = (example_seeds() if with_examples else []) + diagnose_seeds()
    prefix = "seed" if with_examples else "diagnose"
    for i, seed in enumerate(seeds):
        with open(os.path.join(out, "%s-%03d" % (prefix, i)), "wb") as f:
            f.write(seed)


if __name__ == "__main__":
    main()
