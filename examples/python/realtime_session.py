#!/usr/bin/env python3
"""A real-time session driven from Python: a robot ramps into the PMLA at 0.25 m/s, ticked
at 1 kHz as a haptic device would be, then stops and holds.

Prints one line every 10 ms (time, robot position, contact force, the force a device with
haptic scale 0.5 and a 20 N limit renders, the peak inside the tick), then shows what a
session does with a late tick (refused, state unchanged) and a rollback (get_state /
set_state gives the same tick again).

Usage: python3 realtime_session.py [--ticks N]
"""

import argparse

import hrimpact

SPEED = 0.25  # robot speed before it stops [m/s]
STOP = 0.060  # the robot stops here [s]: a ramp of 15 mm, then holds
DT = 1e-3  # tick period [s] (1 kHz)


def robot(t):
    """Position [m] and speed [m/s] of the robot at t [s]: a ramp, then at rest."""
    if t < STOP:
        return SPEED * t, SPEED
    return SPEED * STOP, 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=150, help="number of ticks (default 150)")
    args = ap.parse_args()

    session = hrimpact.RealtimeSession("pmla", haptic_scale=0.5, force_max=20.0)
    print("    t [ms]   s [mm]   force [N]  render [N]  peak in tick [N]  status")
    peak = 0.0
    for k in range(args.ticks + 1):
        t = k * DT
        s, v = robot(t)
        tick = session.step(t, s, v)
        assert tick.status in ("ok", "first"), tick.status
        peak = max(peak, tick.peak_force)
        for e in tick.events:
            print(f"  event at {e['t'] * 1e3:.4f} ms: {e['kind']} (joint {e['joint']})")
        if k % 10 == 0:
            print(f"  {t * 1e3:8.1f} {s * 1e3:8.3f} {tick.force:11.4f} {tick.render_force:11.4f}"
                  f" {tick.peak_force:17.4f}  {tick.status}")
    print(f"peak force over the session {peak:.4f} N at the device at most "
          f"{min(20.0, 0.5 * peak):.4f} N")

    # A tick that arrives late (not after the previous one) is refused, state unchanged.
    late = session.step(session.time, *robot(session.time))
    print(f"a repeated tick at {late.t * 1e3:.1f} ms: {late.status}")

    # Rollback: the state saved before a tick reproduces that tick exactly.
    saved = session.get_state()
    t = session.time + DT
    first = session.step(t, *robot(t))
    session.set_state(saved)
    again = session.step(t, *robot(t))
    print(f"rollback: the tick at {t * 1e3:.1f} ms again gives force {again.force:.6f} N "
          f"({'identical' if again.force == first.force else 'DIFFERENT'})")


if __name__ == "__main__":
    main()
