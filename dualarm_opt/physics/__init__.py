"""The physics of a scheme along a path: joint motion, and the loads its actuators carry.

- :mod:`~dualarm_opt.physics.motion`: joint velocities and accelerations by finite
  differences, and the paper's motion index Q (eq. 14-15);
- :mod:`~dualarm_opt.physics.statics`: actuator loads under a payload, the singularity
  margin and the transmission, along a path or at one configuration;
- :mod:`~dualarm_opt.physics.limb_dynamics`: one limb's inverse dynamics, with its links'
  masses, a payload on its tip and motors on its joints;
- :mod:`~dualarm_opt.physics.dynamics`: the actuator forces of a scheme of the closed
  chain along a timed path;
- :mod:`~dualarm_opt.physics.singularity`: where a scheme meets an actuation singularity
  along a path;
- :mod:`~dualarm_opt.physics.actuator_kinds`: figures over the actuators of one kind
  (revolute: N m, rad/s; prismatic: N, m/s), never mixed.
"""
