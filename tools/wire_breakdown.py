#!/usr/bin/env python3
"""What the wire carries, from a pcap of the runner's bridge (aquafel-run --isolate --capture F):
bytes per traffic class (metatraffic / user data port, RTPS submessage kind, builtin writer where
it is readable), counting Ethernet frames whole and IP fragments with their datagram.
Usage: tools/wire_breakdown.py CAPTURE.pcap [--host IP] [--from S] [--to S]"""
import argparse, collections, struct, sys

BUILTIN = {  # entity ids of the builtin writers (readable when not SRTPS-protected)
    0x000100c2: "SPDP participant", 0xff0101c2: "SPDP secure",
    0x000003c2: "SEDP publications", 0x000004c2: "SEDP subscriptions",
    0xff0003c2: "SEDP publications secure", 0xff0004c2: "SEDP subscriptions secure",
    0x000200c2: "WLP participant message", 0xff0200c2: "WLP secure",
    0x000201c3: "stateless (auth handshake)", 0xff0202c3: "volatile secure (crypto tokens)",
}
KIND = {0x01: "PAD", 0x06: "ACKNACK", 0x07: "HEARTBEAT", 0x08: "GAP", 0x09: "INFO_TS", 0x0c: "INFO_SRC",
        0x0d: "INFO_REPLY_IP4", 0x0e: "INFO_DST", 0x0f: "INFO_REPLY", 0x12: "NACK_FRAG", 0x13: "HEARTBEAT_FRAG",
        0x15: "DATA", 0x16: "DATA_FRAG", 0x30: "SEC_BODY", 0x31: "SEC_PREFIX", 0x32: "SEC_POSTFIX",
        0x33: "SRTPS_PREFIX", 0x34: "SRTPS_POSTFIX"}


def packets(path):
    with open(path, "rb") as f:
        head = f.read(24)
        endian = "<" if head[:4] in (b"\xd4\xc3\xb2\xa1", b"\x4d\x3c\xb2\xa1") else ">"
        while True:
            h = f.read(16)
            if len(h) < 16:
                return
            sec, usec, incl, orig = struct.unpack(endian + "IIII", h)
            yield f.read(incl), orig, sec + usec / 1e6


def classify(rtps):
    """Label of one RTPS message: its first meaningful submessage kind and builtin writer."""
    if rtps[:4] != b"RTPS":
        return "not RTPS"
    i, kinds, writer = 20, [], None
    while i + 4 <= len(rtps):
        kid, flags, ln = rtps[i], rtps[i + 1], struct.unpack("<H" if rtps[i + 1] & 1 else ">H", rtps[i + 2:i + 4])[0]
        k = KIND.get(kid, hex(kid))
        if k not in ("INFO_TS", "INFO_DST", "PAD", "INFO_SRC"):
            kinds.append(k)
        if k in ("DATA", "DATA_FRAG", "HEARTBEAT", "GAP", "HEARTBEAT_FRAG") and writer is None and i + 16 <= len(rtps):
            off = i + 4 + (4 if k in ("DATA", "DATA_FRAG") else 0) + 4
            if k in ("HEARTBEAT", "GAP", "HEARTBEAT_FRAG"):
                off = i + 4 + 4
            writer = struct.unpack(">I", rtps[off:off + 4])[0]
        elif k in ("ACKNACK", "NACK_FRAG") and writer is None and i + 12 <= len(rtps):
            writer = struct.unpack(">I", rtps[i + 8:i + 12])[0]
        if ln == 0:
            break
        i += 4 + ln
    head = kinds[0] if kinds else "empty"
    if head.startswith("SRTPS") or head == "SEC_PREFIX":
        return "protected (" + head + ")"
    name = BUILTIN.get(writer, "user" if writer is not None and (writer & 0xff) in (0x02, 0x03, 0x07, 0x04) else "?")
    return f"{name}: {head}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("capture")
    ap.add_argument("--host", default=None, help="only frames from or to this IPv4 address")
    ap.add_argument("--hosts", action="store_true", help="also each host's sent + received rate")
    ap.add_argument("--from", dest="t0", type=float, default=0.0, help="seconds after the first frame")
    ap.add_argument("--to", dest="t1", type=float, default=1e18, help="seconds after the first frame")
    a = ap.parse_args()
    by = collections.Counter()
    frames = collections.Counter()
    pending = {}  # IP id -> label of its first fragment
    per_host = collections.Counter()  # IPv4 address -> bytes sent + received
    total = 0
    start = None
    for frame, size, t in packets(a.capture):
        start = t if start is None else start
        if not (a.t0 <= t - start < a.t1):
            continue
        total += size
        if len(frame) < 34 or frame[12:14] != b"\x08\x00":
            by["non-IPv4"] += size
            continue
        ip = frame[14:]
        if a.host and a.host not in (".".join(map(str, ip[12:16])), ".".join(map(str, ip[16:20]))):
            total -= size
            continue
        per_host[".".join(map(str, ip[12:16]))] += size
        per_host[".".join(map(str, ip[16:20]))] += size
        ihl = (ip[0] & 15) * 4
        ident = struct.unpack(">H", ip[4:6])[0]
        frag = struct.unpack(">H", ip[6:8])[0]
        offset = (frag & 0x1fff) * 8
        if ip[9] != 17:
            by["non-UDP"] += size
            continue
        if offset:
            label = pending.get(ident, "IP fragment (first lost)")
        else:
            udp = ip[ihl:]
            dport = struct.unpack(">H", udp[2:4])[0]
            port = "user" if dport % 2 == 1 else "meta"
            label = f"[{port}] " + classify(udp[8:])
            if frag & 0x2000:
                pending[ident] = label
        by[label] += size
        frames[label] += 1
    span = min(a.t1, t - start) - a.t0 if start is not None else 0
    print(f"{total:,} bytes in frames over {span:.1f} s ({8 * total / max(span, 1e-9) / 1000:.1f} kbit/s)\n\n| class | frames | bytes | share |\n|---|---|---|---|")
    for label, b in by.most_common():
        print(f"| {label} | {frames[label]} | {b:,} | {100.0 * b / total:.1f} % |")
    if a.hosts:
        print("\n| host | sent + received | kbit/s |\n|---|---|---|")
        for h, b in sorted(per_host.items(), key=lambda kv: tuple(int(x) for x in kv[0].split("."))):
            print(f"| {h} | {b:,} | {8 * b / max(span, 1e-9) / 1000:.2f} |")


if __name__ == "__main__":
    main()
