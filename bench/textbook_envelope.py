#!/usr/bin/python3
"""The textbook envelope method on every shipped measured record, to compare srblab's diagnosis
against (docs/DIAGNOSIS.md, "Results on the shipped records"). A benchmark, not a dependency: it
needs Debian's python3-numpy and python3-scipy (scripts/install-deps.sh --bench).

The method, as a textbook gives it (Randall and Antoni, "Rolling element bearing diagnostics - a
tutorial", MSSP 25, 2011, sections 3 and 4), with no prewhitening and no search over slips:
  1. the band: of the bands fs/8 wide, stepped by fs/16 and starting above 500 Hz, the one whose
     band-passed signal (4th order Butterworth, zero phase) has the largest kurtosis;
  2. the squared envelope |hilbert(x)|^2 of that band, its Hann-windowed amplitude spectrum;
  3. for each family (BPFO, BPFI, 2 x BSF, FTF), the mean over harmonics 1..3 of
     peak(m f within +-1 %) / median(SES within +-5 Hz of m f);
  4. the family of largest mean ratio is the verdict if that ratio is at least 4 (12 dB, a line
     that stands clear of a Rayleigh background: its 99.9 % point is 2.2 times the median);
     else healthy. The cage needs the same.
Run: /usr/bin/python3 bench/textbook_envelope.py [tests/testdata/measured/records.csv]
"""
import csv
import math
import os
import sys
import time

import numpy as np
from scipy import signal
from scipy.io import wavfile

RATIO_THRESHOLD = 4.0  # 12 dB over the local median
HARMONICS = 3
SEARCH = 0.01  # +-1 % around each harmonic
BACKGROUND_HZ = 5.0
MIN_BAND_LOW_HZ = 500.0

STATES = ["healthy", "outer_race", "inner_race", "rolling_element", "cage", "inconclusive"]


def frequencies(bearing, rpm):
    fr = rpm / 60.0
    if bearing == "6205-2RS":  # the CWRU data center's multiples of the shaft speed
        return {"outer_race": 3.5848 * fr, "inner_race": 5.4152 * fr,
                "rolling_element": 4.7135 * fr, "cage": 0.39828 * fr}
    # Rexnord ZA-2115: 16 rollers, d 8.407 mm, pitch 71.50 mm, 15.17 deg
    n, d, dp, phi = 16, 8.407, 71.50, math.radians(15.17)
    g = d * math.cos(phi) / dp
    return {"outer_race": n / 2 * (1 - g) * fr, "inner_race": n / 2 * (1 + g) * fr,
            "rolling_element": dp / d * (1 - g * g) * fr, "cage": 0.5 * (1 - g) * fr}


def read(path, rate):
    if path.endswith(".wav"):
        rate, x = wavfile.read(path)
        x = x.astype(float)
        if x.ndim > 1:
            x = x[:, 0]
        return x, float(rate)
    return np.loadtxt(path), rate


def diagnose(x, fs, f):
    x = x - x.mean()
    width = fs / 8
    best = None
    low = MIN_BAND_LOW_HZ
    while low + width < fs / 2:
        sos = signal.butter(4, [low, low + width], btype="bandpass", fs=fs, output="sos")
        y = signal.sosfiltfilt(sos, x)
        k = np.mean(y ** 4) / np.mean(y ** 2) ** 2 - 3
        if best is None or k > best[0]:
            best = (k, y)
        low += fs / 16
    e = np.abs(signal.hilbert(best[1])) ** 2
    e -= e.mean()
    spectrum = np.abs(np.fft.rfft(e * np.hanning(len(e)))) / len(e)
    df = fs / len(e)
    ratios = {}
    for family, f0 in f.items():
        rs = []
        for m in range(1, HARMONICS + 1):
            fm = m * f0
            lo, hi = int(fm * (1 - SEARCH) / df), int(math.ceil(fm * (1 + SEARCH) / df)) + 1
            blo, bhi = max(1, int((fm - BACKGROUND_HZ) / df)), int((fm + BACKGROUND_HZ) / df) + 1
            if hi >= len(spectrum) or bhi >= len(spectrum):
                continue
            rs.append(spectrum[lo:hi].max() / np.median(spectrum[blo:bhi]))
        ratios[family] = float(np.mean(rs)) if rs else 0.0
    family = max(ratios, key=ratios.get)
    return family if ratios[family] >= RATIO_THRESHOLD else "healthy"


class Tally:
    def __init__(self):
        self.confusion, self.total, self.right, self.wrong_part = {}, 0, 0, 0
        self.healthy = self.false_alarms = 0

    def add(self, truth, verdict):
        self.confusion.setdefault(truth, {}).setdefault(verdict, 0)
        self.confusion[truth][verdict] += 1
        self.total += 1
        self.right += verdict == truth
        fault = verdict not in ("healthy", "inconclusive")
        self.wrong_part += fault and verdict != truth
        if truth == "healthy":
            self.healthy += 1
            self.false_alarms += fault

    def show(self, name):
        print(f"\n{name}: confusion (rows: truth, columns: verdict)")
        print(" " * 16 + "".join(f" {s:>15s}" for s in STATES))
        for t in STATES:
            if t in self.confusion:
                print(f"{t:16s}" + "".join(f" {self.confusion[t].get(s, 0):15d}" for s in STATES))
        print(f"right {self.right}/{self.total}, wrong part {self.wrong_part}, "
              f"false alarms {self.false_alarms}/{self.healthy} healthy records")


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    manifest = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        root, "tests", "testdata", "measured", "records.csv")
    folder = os.path.dirname(manifest)
    tallies = {"all records": Tally(), "development set (cwru12k/)": Tally()}
    seconds = 0.0
    rows = list(csv.DictReader(open(manifest)))
    print(f"{'record':28s} {'truth':16s} {'verdict':16s} {'ms':>8s}")
    for r in rows:
        x, fs = read(os.path.join(folder, r["file"]), float(r["sample_rate_hz"]))
        t0 = time.perf_counter()
        verdict = diagnose(x, fs, frequencies(r["bearing"], float(r["speed_rpm"])))
        dt = time.perf_counter() - t0
        seconds += dt
        truth = r["truth"]
        tallies["all records"].add(truth, verdict)
        if r["file"].startswith("cwru12k/"):
            tallies["development set (cwru12k/)"].add(truth, verdict)
        print(f"{os.path.basename(r['file']):28s} {truth:16s} {verdict:16s} {dt * 1e3:8.1f}")
    for name, t in tallies.items():
        if t.total:
            t.show(name)
    print(f"time per record: {1e3 * seconds / len(rows):.1f} ms (mean of {len(rows)})")


if __name__ == "__main__":
    main()
