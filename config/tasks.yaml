# Default timing of the stack's tasks (DESIGN.md §4): the one set of defaults, compiled into
# the `aerobat` binary. A mission overrides any of it under `tasks: {<name>: {rate_hz,
# deadline_ms, priority, cpu}}` (and `planner.rate_hz` / `control.rate_hz`, the thesis' names).
#
# Placement on 2 cores: CPU 0 runs the sim and control at 100 Hz, and mapping below them; CPU 1
# estimation and planning. Monitor and telemetry float (cpu -1). Priorities are SCHED_FIFO and
# take effect only where it is permitted.
# - Mapping on CPU 0: with mapping, estimation and planning all on CPU 1 that CPU was busy
#   ≈ 80 % of a 20 Hz-planning run and CPU 0 ≈ 15 %, and planning, lowest on CPU 1, waited for
#   it (docs/realtime.md, default task placement).
# - Control outranks the sim: the sim stands in for the physical world and renders stereo
#   frames for several ms inside its cycle; at a lower control priority that delayed control
#   past its deadline (docs/realtime.md, estimation in real time). Running first at a shared release,
#   control uses the previous cycle's estimate — as in lockstep, where the estimate becomes
#   visible at release + its deadline.
# - Estimation on CPU 1 for every estimator: on CPU 0 it waits behind the sim's stereo render.
#   Its deadline is its period for S-UKF-LG (below): control, its first reader, releases one
#   period later anyway, and the filter runs its image front end in the cycle a frame arrives.
sim:        {rate_hz: 100, deadline_ms: 10,  priority: 90, cpu: 0}
estimation: {rate_hz: 100, deadline_ms: 5,   priority: 70, cpu: 1}
mapping:    {rate_hz: 20,  deadline_ms: 50,  priority: 50, cpu: 0}
planning:   {rate_hz: 5,   deadline_ms: 200, priority: 40, cpu: 1}
control:    {rate_hz: 100, deadline_ms: 5,   priority: 95, cpu: 0}
monitor:    {rate_hz: 10,  deadline_ms: 100, priority: 30, cpu: -1}
telemetry:  {rate_hz: 20,  deadline_ms: 50,  priority: 0,  cpu: -1}

# Defaults that depend on the mission's estimator, applied over the ones above.
by_estimator:
  ukf:
    estimation: {deadline_ms: 10}
