#!/usr/bin/python3
"""Spike times of single Izhikevich (2003) and LIF neurons under constant current, from Brian2.

The reference for evorof's spiking network (tests/evorof/network/brian2_crosscheck_test.cc).
Every case is simulated in this one invocation (brian2 starts slowly). Each output line:
    <preset> <current> <dt_ms> <count> <t1_ms> <t2_ms> ...
for one second of simulated time, forward Euler, threshold v >= 30, reset v = c; u += d,
starting from v = c, u = b*c. Spike times are Brian's (the start of the step that crossed).
Lines whose preset is LIF are a leaky integrate-and-fire neuron: tau_m 10 ms, E_L = V_reset
= -65 mV, V_th -50 mV, R 1, refractory 2 ms, tau_m dV/dt = -(V - E_L) + R*I, from V = E_L.
"""
import sys

import brian2 as b2

PRESETS = {  # a, b, c, d (Izhikevich 2003)
    "RS": (0.02, 0.2, -65.0, 8.0),
    "IB": (0.02, 0.2, -55.0, 4.0),
    "CH": (0.02, 0.2, -50.0, 2.0),
    "FS": (0.1, 0.2, -65.0, 2.0),
    "LTS": (0.02, 0.25, -65.0, 2.0),
    "TC": (0.02, 0.25, -65.0, 0.05),
    "RZ": (0.1, 0.26, -65.0, 2.0),
}

# (preset, current, dt in ms)
CASES = [("RS", 10.0, 0.1), ("FS", 10.0, 0.1), ("RS", 5.0, 0.1), ("FS", 4.0, 0.1),
         ("RS", 10.0, 0.5), ("FS", 10.0, 0.5), ("CH", 10.0, 0.1), ("IB", 10.0, 0.1),
         ("LIF", 20.0, 0.1), ("LIF", 16.0, 0.1), ("LIF", 40.0, 0.5)]


def main():
    b2.prefs.codegen.target = "numpy"  # no compiler needed, same arithmetic
    b2.BrianLogger.log_level_error()
    equations = """
    dv/dt = (0.04*v**2 + 5*v + 140 - u + I)/ms : 1
    du/dt = a*(b*v - u)/ms : 1
    a : 1
    b : 1
    c : 1
    d : 1
    I : 1
    """
    lif_equations = """
    dv/dt = (-(v - EL) + R*I)/tau : 1 (unless refractory)
    I : 1
    """
    for preset, current, dt in CASES:
        b2.start_scope()
        b2.defaultclock.dt = dt * b2.ms
        if preset == "LIF":
            namespace = {"EL": -65.0, "R": 1.0, "tau": 10 * b2.ms}
            group = b2.NeuronGroup(1, lif_equations, threshold="v >= -50", reset="v = -65",
                                   refractory=2 * b2.ms, method="euler", namespace=namespace)
            group.v = -65.0
            group.I = current
        else:
            a, b, c, d = PRESETS[preset]
            group = b2.NeuronGroup(1, equations, threshold="v >= 30", reset="v = c; u += d",
                                   method="euler")
            group.a, group.b, group.c, group.d, group.I = a, b, c, d, current
            group.v = c
            group.u = b * c
        monitor = b2.SpikeMonitor(group)
        b2.run(1 * b2.second)
        times = [f"{t / b2.ms:.6f}" for t in monitor.t]
        print(preset, current, dt, len(times), *times)
    sys.stdout.flush()


if __name__ == "__main__":
    main()
