#!/usr/bin/python3
"""A tiny environment speaking evorof's external protocol (docs/external-protocol.md).

Episodes of 3 steps; the observations depend on the reset seed; the fitness is minus the
squared distance of the actions to a target that depends on the observations. With
--die-after N the process exits (status 3) when the N-th episode starts; with
--bad-line-after N it answers the N-th episode with a line that is not a number; with
--endless-after N the N-th and later episodes never end (every act answered with obs, no
done), and with --endless-while FILE every episode started while FILE exists (both given:
the N-th and later episodes started while FILE exists).
"""
import os
import sys

die_after = bad_after = endless_after = endless_while = None
args = sys.argv[1:]
while args:
    if args[0] == "--die-after":
        die_after = int(args[1])
    elif args[0] == "--bad-line-after":
        bad_after = int(args[1])
    elif args[0] == "--endless-after":
        endless_after = int(args[1])
    elif args[0] == "--endless-while":
        endless_while = args[1]
    args = args[2:]

print("env 2 1", flush=True)
episodes = 0
for line in sys.stdin:
    parts = line.split()
    if not parts:
        continue
    if parts[0] == "quit":
        break
    if parts[0] == "reset":
        episodes += 1
        if die_after is not None and episodes >= die_after:
            sys.exit(3)
        seed = int(parts[1])
        a = (seed % 1000) / 1000.0
        step, total = 0, 0.0
        if endless_after is not None and endless_while is not None:
            endless = episodes >= endless_after and os.path.exists(endless_while)
        else:
            endless = (endless_after is not None and episodes >= endless_after) or (
                endless_while is not None and os.path.exists(endless_while))
        if bad_after is not None and episodes >= bad_after:
            print("obs %r zebra" % a, flush=True)
            continue
        print("obs %r %r" % (a, 1.0 - a), flush=True)
    elif parts[0] == "act":
        y = float(parts[1])
        step += 1
        target = 0.25 + 0.5 * a * step / 3.0
        total -= (y - target) ** 2
        if step < 3 or endless:
            print("obs %r %r" % (a, min(step, 3) / 3.0), flush=True)
        else:
            print("done %r" % total, flush=True)
