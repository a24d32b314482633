# A via start whose two regions overlap (x 2..2.5, y 0..0.5): line 17.
name: bad_via
world: worlds/scenario3.sdf
behaviors: [avoid, wander, attract]
methods: [lsq]
demonstrations:
  - name: direct
    start: [-5.0, 0.0, 0]
    route: {waypoints: [[-1.0, 0.0], [4.4, 0.0]]}
validation:
  starts:
    - name: fork
      start: [-1.0, 0.0, 0]
      judge: via
      via:
        narrow: [0.5, 2.5, -0.5, 0.5]
        detour: [2.0, 3.0, 0.0, 4.0]
      goal: [5.0, 0.0, 1.0]
      expect: {direct: via_narrow}
