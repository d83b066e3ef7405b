#!/usr/bin/env python3
"""Writes a large MVNX for measuring the reader: the normal frames of SOURCE repeated until
the output reaches SIZE_MB, with index and time counting on (times strictly increase, as
ReadMvnx demands). NOTES.md (2026-12-22, libxml2 reader) has the measurement that used it.

    scripts/report/big_mvnx.py SOURCE.mvnx OUT.mvnx [SIZE_MB, default 300]
"""
import re
import sys


def main():
    source, out = sys.argv[1], sys.argv[2]
    size = int(float(sys.argv[3] if len(sys.argv) > 3 else 300) * 1e6)
    text = open(source, "rb").read()
    start = text.index(b"<frame ")
    end = text.index(b"</frames>")
    head, body, tail = text[:start], text[start:end], text[end:]
    frames = re.findall(rb"<frame [^>]*>.*?</frame>\s*", body, re.S)
    normal = [f for f in frames if b'type="normal"' in f]
    other = [f for f in frames if b'type="normal"' not in f]
    rate = float(re.search(rb'frameRate="([0-9.]+)"', head).group(1))
    with open(out, "wb") as o:
        o.write(head)
        for f in other:
            o.write(f)
        written, k = len(head) + len(tail), 0
        while written < size:
            for f in normal:
                g = re.sub(rb'time="[^"]*"', b'time="%d"' % round(k * 1000 / rate), f, count=1)
                g = re.sub(rb'index="[^"]*"', b'index="%d"' % k, g, count=1)
                o.write(g)
                written += len(g)
                k += 1
        o.write(tail)
    print(f"{out}: {k} normal frames, {written / 1e6:.1f} MB")


if __name__ == "__main__":
    main()
