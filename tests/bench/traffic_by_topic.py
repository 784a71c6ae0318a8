#!/usr/bin/env python3
"""Bytes per second per DDS topic, and per receiving computer, from a packet capture of a
flight (coflow_wifi_trials --capture): RTPS decoded by tshark (Debian's), each DATA's writer
mapped to its topic through the discovery (SEDP) samples in the same capture.

  traffic_by_topic.py CAPTURE.pcap --from EPOCH_S --to EPOCH_S [--names 10.77.x.1=sim ...]

Prints a Markdown table: topic (or the discovery traffic), bytes per second in all and per
receiving address. Bytes are whole Ethernet frames, as a radio carries them (IP, UDP and
RTPS headers included, and the 60-byte statistics submessage Debian's Fast DDS adds to every
datagram).
"""
import argparse
import collections
import subprocess
import sys

BUILTIN = {
    "0x000100c2": "discovery: participants (SPDP)",
    "0x000003c2": "discovery: writers (SEDP)",
    "0x000004c2": "discovery: readers (SEDP)",
    "0x000200c2": "liveliness (WLP)",
}


def tshark(pcap, fields, display_filter=None):
    cmd = ["tshark", "-r", pcap, "-T", "fields", "-E", "separator=\t", "-E", "occurrence=a"]
    if display_filter:
        cmd += ["-Y", display_filter]
    for f in fields:
        cmd += ["-e", f]
    out = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if out.returncode != 0 and not out.stdout:
        sys.exit("traffic_by_topic: tshark failed: " + out.stderr.strip().splitlines()[-1])
    return [line.split("\t") for line in out.stdout.splitlines()]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("pcap")
    ap.add_argument("--from", dest="t0", type=float, default=None)
    ap.add_argument("--to", dest="t1", type=float, default=None)
    ap.add_argument("--names", nargs="*", default=[])
    a = ap.parse_args()
    names = dict(n.split("=", 1) for n in a.names)

    # Writer GUID (prefix + entity id) -> topic, from SEDP publications.
    topic_of = {}
    for guid, topic in tshark(a.pcap, ["rtps.param.endpoint_guid", "rtps.param.topicName"],
                              "rtps.param.topicName"):
        for g, t in zip(guid.split(","), topic.split(",")):
            if len(g) == 32:
                topic_of[g.lower()] = t

    rows = tshark(a.pcap, ["frame.time_epoch", "frame.len", "ip.dst", "rtps.guidPrefix",
                           "rtps.sm.wrEntityId", "rtps.sm.id"], "rtps")
    rows = [r for r in rows if len(r) >= 6]
    times = [float(r[0]) for r in rows]
    t0 = a.t0 if a.t0 is not None else min(times, default=0.0)
    t1 = a.t1 if a.t1 is not None else max(times, default=0.0)
    per = collections.Counter()
    per_dst = collections.defaultdict(collections.Counter)
    dsts = set()
    for r in rows:
        t = float(r[0])
        if t < t0 or t > t1:
            continue
        length = int(r[1])
        dst = r[2].split(",")[0]
        prefix = r[3].split(",")[0].replace(":", "").lower()
        writers = [w.lower() for w in r[4].split(",") if w]
        kinds = r[5].split(",")
        label = "other"
        # The first writer a submessage names: the DATA's, or the writer an ACKNACK answers.
        for w in writers:
            if w in BUILTIN:
                label = BUILTIN[w]
                break
            guid = prefix + w[2:].rjust(8, "0")
            if guid in topic_of:
                label = topic_of[guid]
                break
            # An ACKNACK names the remote writer: its prefix is the destination's.
            label = "acknowledgements and heartbeats" if kinds else "other"
        base = label
        # coflow/agent/onboard/3 -> coflow/agent/onboard/<id> (each instance alike)
        parts = base.rsplit("/", 1)
        if len(parts) == 2 and parts[1].isdigit():
            base = parts[0] + "/<id>"
        per[base] += length
        per_dst[base][dst] += length
        dsts.add(dst)
    span = max(1e-9, t1 - t0)
    order = sorted(dsts)
    head = "| topic | all, kB/s | " + " | ".join(names.get(d, d) for d in order) + " |"
    print(head)
    print("|" + "---|" * (2 + len(order)))
    for topic, b in per.most_common():
        cells = " | ".join("%.1f" % (per_dst[topic][d] / span / 1e3) for d in order)
        print("| `%s` | %.1f | %s |" % (topic, b / span / 1e3, cells))
    total = sum(per.values())
    cells = " | ".join("%.1f" % (sum(per_dst[t][d] for t in per) / span / 1e3) for d in order)
    print("| in all | %.1f | %s |" % (total / span / 1e3, cells))


if __name__ == "__main__":
    main()
