#!/usr/bin/python3
"""Spike times of single Izhikevich (2003) and LIF neurons under constant current, from Brian2.

The reference for evorof's spiking network (tests/evorof/network/brian2_crosscheck_test.cc).
Every case is simulated in this one invocation (brian2 starts slowly); the Izhikevich cases of
one dt share one NeuronGroup (one neuron per case: elementwise, the same arithmetic as one
group per case). Each output line:
    <preset> <current> <dt_ms> <v_end> <count> <t1_ms> <t2_ms> ...
for one second of simulated time (v_end: the membrane potential after it, as the shortest
decimal that reads back as the same double), forward Euler, threshold v >= 30, reset v = c; u += d,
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

# Izhikevich: every preset at every current and dt (4 is just above the rheobase of RS, IB, FS)
CURRENTS = (4.0, 5.0, 10.0, 20.0)
DTS_MS = (0.1, 0.25, 0.5)
# LIF: (current, dt in ms)
LIF_CASES = [(20.0, 0.1), (16.0, 0.1), (40.0, 0.5)]


def times_ms(monitor, index):
    return [f"{t / b2.ms:.6f}" for t in monitor.spike_trains()[index]]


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
    cases = [(preset, current) for preset in PRESETS for current in CURRENTS]
    for dt in DTS_MS:
        b2.start_scope()
        b2.defaultclock.dt = dt * b2.ms
        group = b2.NeuronGroup(len(cases), equations, threshold="v >= 30",
                               reset="v = c; u += d", method="euler")
        params = [PRESETS[preset] for preset, _ in cases]
        group.a = [p[0] for p in params]
        group.b = [p[1] for p in params]
        group.c = [p[2] for p in params]
        group.d = [p[3] for p in params]
        group.I = [current for _, current in cases]
        group.v = [p[2] for p in params]
        group.u = [p[1] * p[2] for p in params]
        monitor = b2.SpikeMonitor(group)
        b2.run(1 * b2.second)
        for k, (preset, current) in enumerate(cases):
            times = times_ms(monitor, k)
            print(preset, current, dt, repr(float(group.v[k])), len(times), *times)
    for current, dt in LIF_CASES:
        b2.start_scope()
        b2.defaultclock.dt = dt * b2.ms
        namespace = {"EL": -65.0, "R": 1.0, "tau": 10 * b2.ms}
        group = b2.NeuronGroup(1, lif_equations, threshold="v >= -50", reset="v = -65",
                               refractory=2 * b2.ms, method="euler", namespace=namespace)
        group.v = -65.0
        group.I = current
        monitor = b2.SpikeMonitor(group)
        b2.run(1 * b2.second)
        times = times_ms(monitor, 0)
        print("LIF", current, dt, repr(float(group.v[0])), len(times), *times)
    sys.stdout.flush()


if __name__ == "__main__":
    main()
