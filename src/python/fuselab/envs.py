"""Environments with Gymnasium's API on FuseLab's scenarios (docs/python.md, "fuselab.envs").

Corridor(yaml, demo): an episode is the demonstration's drive, with the policy in place of the teacher.
When `gymnasium` can be imported the class is a gymnasium.Env with gymnasium.spaces.Box spaces;
otherwise it stands alone with the same methods and a Box of its own (shape, dtype, low, high,
sample, contains)."""

import math

import numpy as np

from . import _fuselab

try:  # Gymnasium is not in Debian's archive: FuseLab works without it
    import gymnasium as _gym
    from gymnasium import spaces as _spaces
except ImportError:  # pragma: no cover - depends on the machine
    _gym = None
    _spaces = None


class Box:
    """A box in R^n, as gymnasium.spaces.Box describes one: shape, dtype, low, high."""

    def __init__(self, low, high, shape, dtype=np.float32, seed=None):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
        self._rng = np.random.default_rng(seed)

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)

    def sample(self):
        low = np.where(np.isfinite(self.low), self.low, -1e3)
        high = np.where(np.isfinite(self.high), self.high, 1e3)
        return self._rng.uniform(low, high).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


def _box(low, high, shape):
    if _spaces is not None:
        return _spaces.Box(low=np.asarray(low, dtype=np.float32), high=np.asarray(high, dtype=np.float32),
                           shape=shape, dtype=np.float32)
    return Box(low, high, shape)


class _Route:
    """The demonstrated route as a polyline from the start through the waypoints; progress is the arc
    length of the point on it nearest the robot (m)."""

    def __init__(self, start_xy, waypoints):
        pts = np.asarray([start_xy] + [tuple(w) for w in waypoints], dtype=np.float64)
        self.a = pts[:-1]
        self.d = pts[1:] - pts[:-1]
        self.len = np.hypot(self.d[:, 0], self.d[:, 1])
        self.cum = np.concatenate([[0.0], np.cumsum(self.len)])[:-1]
        self.total = float(self.len.sum())
        self.end = pts[-1]

    def progress(self, x, y):
        if len(self.len) == 0:
            return 0.0
        rel = np.array([x, y]) - self.a
        t = np.clip(np.einsum("ij,ij->i", rel, self.d) / np.maximum(self.len ** 2, 1e-12), 0.0, 1.0)
        near = self.a + t[:, None] * self.d
        dist = np.hypot(near[:, 0] - x, near[:, 1] - y)
        i = int(np.argmin(dist))
        return float(self.cum[i] + t[i] * self.len[i])


class Corridor(*((_gym.Env,) if _gym is not None else ())):
    """An episode starts at demonstration `demo`'s start of the experiment `yaml`, in its world, with
    the experiment's behaviors computed for the observation.

    - action: (v_mps, omega_radps), float32 of shape (2,), within the robot's speed limits;
    - observation: float32, the laser's ranges (m) then each behavior's vector (x, y in the robot
      frame), in the experiment's behavior order;
    - reward: the progress along the demonstrated route since the last step (m);
    - terminated: the route's end reached (within its arrival radius of the last waypoint), a
      collision, or a stall (moved less than the stall distance in the stall window);
    - truncated: the demonstration's max_duration_s reached."""

    metadata = {"render_modes": []}

    def __init__(self, yaml, demo, seed=None):
        self.experiment = yaml if isinstance(yaml, _fuselab.Experiment) else _fuselab.load_experiment(str(yaml))
        self.demo = demo
        self._info = self.experiment.demonstration(demo)
        sx, sy, _ = self._info["start"]
        self._route = _Route((sx, sy), self._info["route"])
        self._default_seed = 1 if seed is None else int(seed)
        self._next_seed = None
        self._sim = None
        probe = self._new_simulation(self._default_seed)
        v_max, w_max = probe.speed_limits
        self.action_space = _box([-v_max, -w_max], [v_max, w_max], (2,))
        n = len(self.experiment.behaviors)
        self._n_laser = None
        probe.step()  # one tick: the laser's size
        self._n_laser = probe.laser.ranges.shape[0]
        size = self._n_laser + 2 * n
        low = np.concatenate([np.zeros(self._n_laser), np.full(2 * n, -np.inf)])
        high = np.concatenate([np.full(self._n_laser, probe.laser.max_range), np.full(2 * n, np.inf)])
        self.observation_space = _box(low, high, (size,))

    def _new_simulation(self, seed):
        sim = _fuselab.demonstration_simulation(self.experiment, self.demo, seed)
        sim.set_stop_when_stalled(True)
        sim.duration_s = float(self._info["max_duration_s"])
        return sim

    def _observation(self):
        laser = self._sim.laser.ranges
        if laser.shape[0] != self._n_laser:  # before the first scan
            laser = np.zeros(self._n_laser)
        return np.concatenate([laser, self._sim.behavior_vectors.reshape(-1)]).astype(np.float32)

    def reset(self, seed=None, options=None):
        """A new episode at the demonstration's start; `seed` seeds its noise (the same seed, the same
        episode for the same actions). Gives (observation, info)."""
        if _gym is not None:
            super().reset(seed=seed)
        self._seed = self._default_seed if seed is None else int(seed)
        self._sim = self._new_simulation(self._seed)
        self._sim.command(0.0, 0.0)
        self._sim.step()  # the first scan: the observation of the start
        x, y, _ = self._sim.pose
        self._progress = self._route.progress(x, y)
        self._collisions = 0
        return self._observation(), self._step_info()

    def _step_info(self):
        return {"time_s": self._sim.time, "pose": self._sim.pose, "end_reason": self._sim.end_reason,
                "progress_m": self._progress, "route_m": self._route.total}

    def step(self, action):
        """Applies (v_mps, omega_radps) for one control tick (0.1 s). Gives (observation, reward,
        terminated, truncated, info)."""
        if self._sim is None:
            raise _fuselab.RunError("step() before reset()")
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (2,):
            raise _fuselab.InputError(f"action: expected shape (2,) (v_mps, omega_radps), got shape {a.shape}")
        if not np.all(np.isfinite(a)):
            raise _fuselab.InputError(f"action: must be finite, got {a.tolist()}")
        v_max, w_max = float(self.action_space.high[0]), float(self.action_space.high[1])
        v = min(max(float(a[0]), -v_max), v_max)
        w = min(max(float(a[1]), -w_max), w_max)
        if self._sim.end_reason != "running":
            raise _fuselab.RunError("step() after the episode ended: call reset()")
        self._sim.command(v, w)
        self._sim.step()
        x, y, _ = self._sim.pose
        progress = self._route.progress(x, y)
        reward = progress - self._progress
        self._progress = progress
        outcome = self._sim.outcome
        collided = outcome["collisions"] > self._collisions
        self._collisions = outcome["collisions"]
        end = self._sim.end_reason
        ex, ey = self._route.end
        arrived = math.hypot(x - ex, y - ey) <= float(self._info["arrival_radius_m"])
        terminated = bool(arrived or collided or end == "stalled" or end == "left_world" or end == "tipped_over")
        truncated = bool(not terminated and end == "duration")
        info = self._step_info()
        info["collided"] = collided
        info["arrived"] = arrived
        return self._observation(), float(reward), terminated, truncated, info

    def close(self):
        self._sim = None
