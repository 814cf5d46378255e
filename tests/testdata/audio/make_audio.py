#!/usr/bin/env python3
"""Writes the recorder files of tests/api/audio_signal_test.cc with tools independent of
libsndfile: Python's `wave` module for PCM WAV, a hand-packed RIFF header (struct) for the float
and mu-law WAVs, which `wave` cannot write, and the reference FLAC encoder (Debian's `flac`
command, scripts/install-deps.sh) for FLAC. The samples are integer sequences, so the test knows
every decoded value exactly: sample / 2^(bits-1) for PCM (8-bit WAV is unsigned, offset 128).

    python3 tests/testdata/audio/make_audio.py tests/testdata/audio
"""
import os
import struct
import subprocess
import sys
import wave

FRAMES = 2400
FLAC_BLOCK = 1152  # frames per FLAC block: a cut after the first block leaves it decodable
RATE = 12000


def pcm8(i):
    return (i * 37 + 11) % 256


def pcm16(i):
    return (i * 7919 + 13) % 65536 - 32768


def pcm24(i):
    return (i * 104729 + 17) % (1 << 24) - (1 << 23)


def pcm32(i):
    return (i * 2654435761 + 19) % (1 << 32) - (1 << 31)


def float32(i):
    return (i % 200 - 100) / 16.0  # exact in binary, beyond full scale on purpose


def write_pcm(path, width, channels, frames):
    with wave.open(path, "wb") as w:
        w.setnchannels(channels)
        w.setsampwidth(width)
        w.setframerate(RATE)
        data = bytearray()
        for frame in frames:
            for v in frame:
                data += v.to_bytes(width, "little", signed=width > 1)
        w.writeframes(bytes(data))


def write_riff(path, format_tag, bits, samples_bytes, frames, channels=1, fact=True):
    block = channels * bits // 8
    fmt = struct.pack("<HHIIHHH", format_tag, channels, RATE, RATE * block, block, bits, 0)
    chunks = b"fmt " + struct.pack("<I", len(fmt)) + fmt
    if fact:
        chunks += b"fact" + struct.pack("<II", 4, frames)
    chunks += b"data" + struct.pack("<I", len(samples_bytes)) + samples_bytes
    with open(path, "wb") as f:
        f.write(b"RIFF" + struct.pack("<I", 4 + len(chunks)) + b"WAVE" + chunks)


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    p = lambda name: os.path.join(out, name)
    n = range(FRAMES)
    write_pcm(p("pcm8_mono.wav"), 1, 1, [[pcm8(i)] for i in n])
    write_pcm(p("pcm16_mono.wav"), 2, 1, [[pcm16(i)] for i in n])
    write_pcm(p("pcm24_stereo.wav"), 3, 2, [[pcm24(i), -pcm24(i) - 1] for i in n])
    write_pcm(p("pcm32_mono.wav"), 4, 1, [[pcm32(i)] for i in n])
    write_pcm(p("zero_frames.wav"), 2, 1, [])
    write_riff(p("float32_mono.wav"), 3, 32, b"".join(struct.pack("<f", float32(i)) for i in n), FRAMES)
    write_riff(p("ulaw_mono.wav"), 7, 8, bytes(i % 256 for i in n), FRAMES)
    for name in ("pcm16_mono", "pcm24_stereo"):
        subprocess.run(["flac", "--silent", "--force", "--no-padding", "--blocksize=%d" % FLAC_BLOCK,
                        "-o", p(name + ".flac"), p(name + ".wav")],
                       check=True, stderr=subprocess.DEVNULL)
    wav = open(p("pcm16_mono.wav"), "rb").read()
    open(p("truncated.wav"), "wb").write(wav[: 44 + FRAMES])  # half the data chunk
    open(p("header_only.wav"), "wb").write(wav[:30])  # stops inside the fmt chunk
    flac = open(p("pcm16_mono.flac"), "rb").read()
    open(p("truncated.flac"), "wb").write(flac[: len(flac) * 8 // 10])  # inside the 2nd block
    open(p("mislabelled_flac.wav"), "wb").write(flac)  # FLAC bytes under a .wav name


if __name__ == "__main__":
    main()
