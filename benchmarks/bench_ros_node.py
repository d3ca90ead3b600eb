"""The ROS node on a real ROS master on loopback: latency and the sustained input rate.

A private `rosmaster` and the node (`python -m hybridtrav.ros`, geometry only: segmentation
`none`) run as subprocesses; this process publishes synthetic OS1-64-like scans (64 x 1024 beams
on flat ground with a box) with their TF and listens to `~cost_map`.

- latency, replay mode: one cloud published, time until the OccupancyGrid stamped with it arrives
  (mapping + generation + both ROS hops); the lower bound is `Pipeline.process` on the same cloud
  in this process, with no ROS in between.
- latency, live mode (the seed's asynchronous design): clouds at a steady rate, time from each
  cloud to the first map stamped with it; the generation timer adds up to one period.
- sustained rate: the highest of the tried cloud rates at which the live node drops no cloud
  (its `dropped_clouds` counter) over a few seconds.
"""

from __future__ import annotations

import json
import os
import shutil
import threading
import time

import numpy as np

RATES = (2.0, 5.0, 10.0, 20.0, 40.0)


def synthetic_scan(T_map_lidar: np.ndarray, rings: int = 64, columns: int = 1024) -> np.ndarray:
    """Beams from the lidar (1 m above flat ground, +-16 deg) to the ground or a 1 m box at x = 5 m."""
    elevation = np.deg2rad(np.linspace(-16.6, 16.6, rings))[:, None]
    azimuth = np.linspace(-np.pi, np.pi, columns, endpoint=False)[None, :]
    direction = np.stack(
        np.broadcast_arrays(
            np.cos(elevation) * np.cos(azimuth),
            np.cos(elevation) * np.sin(azimuth),
            np.sin(elevation),
        ),
        axis=-1,
    ).reshape(-1, 3)
    height = T_map_lidar[2, 3]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(direction[:, 2] < 0, -height / direction[:, 2], 30.0)
    t = np.minimum(t, 30.0)
    hit = direction * t[:, None]
    box = (hit[:, 0] > 5.0) & (np.abs(hit[:, 1]) < 0.5)
    t_box = 5.0 / np.maximum(direction[:, 0], 1e-6)
    in_box = box & (direction[:, 0] > 0) & (direction[:, 2] * t_box + height < 1.0)
    hit[in_box] = direction[in_box] * t_box[in_box, None]
    return np.ascontiguousarray(hit, dtype=np.float32)


class _Client:
    def __init__(self, master, node, factory):
        import rospy
        from hybridtrav.io import ros_messages as rm
        from nav_msgs.msg import OccupancyGrid
        from sensor_msgs.msg import PointCloud2
        from std_msgs.msg import String
        from tf2_msgs.msg import TFMessage

        self.rm, self.factory, self.node = rm, factory, node
        self.arrivals: dict[float, float] = {}
        self.stats: dict = {}
        self._lock = threading.Lock()
        self.subs = [
            rospy.Subscriber(node.topic("cost_map"), OccupancyGrid, self._on_map, queue_size=50),
            rospy.Subscriber(node.topic("stats"), String, self._on_stats),
        ]
        self.cloud = rospy.Publisher("/points", PointCloud2, queue_size=50)
        self.tf = rospy.Publisher("/tf", TFMessage, queue_size=50)
        self._wait(
            lambda: (
                self.cloud.get_num_connections() and self.tf.get_num_connections() and self.stats
            ),
            60,
            "the node to come up",
        )

    def _on_map(self, message):
        stamp = self.rm.header_stamp(message)
        with self._lock:
            self.arrivals.setdefault(stamp, time.perf_counter())

    def _on_stats(self, message):
        self.stats = json.loads(message.data)

    def _wait(self, condition, timeout, what):
        deadline = time.monotonic() + timeout
        while not condition():
            if not self.node.alive() or time.monotonic() > deadline:
                raise RuntimeError(
                    f"benchmark: gave up waiting for {what}:\n{self.node.log()[-3000:]}"
                )
            time.sleep(0.002)

    def send(self, stamp: float, points: np.ndarray, pose: np.ndarray) -> float:
        from hybridtrav.io.ros_geometry import StampedTransform

        rm, f = self.rm, self.factory
        message = rm.points_to_pointcloud2(f, points, "lidar", stamp)
        self.tf.publish(
            rm.transforms_to_tf_message(f, [StampedTransform("map", "lidar", stamp, pose)])
        )
        sent = time.perf_counter()
        self.cloud.publish(message)
        return sent

    def close(self):
        for sub in self.subs:
            sub.unregister()


def _pose(x: float) -> np.ndarray:
    pose = np.eye(4)
    pose[:3, 3] = [x, 0.0, 1.0]
    return pose


def _start(master, name, params):
    from hybridtrav.ros.launcher import NodeProcess

    base = {
        "lidar_frame": "lidar",
        "transform_timeout": 1.0,
        "config_overrides": {"segmentation": {"kind": "none"}},
        "stats_period": 0.2,
    }
    return NodeProcess(master, name, {**base, **params}, pythonpath=os.environ.get("PYTHONPATH"))


def _replay_latency(master, factory, scan, count):
    node = _start(master, "bench_replay", {"mode": "replay"})
    client = _Client(master, node, factory)
    latencies = []
    try:
        for k in range(count):
            stamp = 1000.0 + 0.25 * k
            sent = client.send(stamp, scan, _pose(0.1 * k))
            client._wait(lambda stamp=stamp: stamp in client.arrivals, 30, f"the map of cloud {k}")
            latencies.append(client.arrivals[stamp] - sent)
    finally:
        client.close()
        node.interrupt()
    return latencies[1:]  # the first one includes warm-up (allocations, first TF)


def _live_run(master, factory, scan, rate, seconds, name):
    node = _start(master, name, {"mode": "live", "generation_period": 0.1})
    client = _Client(master, node, factory)
    sent = {}
    try:
        start = time.perf_counter()
        for k in range(int(rate * seconds)):
            while time.perf_counter() < start + k / rate:
                time.sleep(0.0005)
            stamp = 2000.0 + 0.25 * k
            sent[stamp] = client.send(stamp, scan, _pose(0.05 * k))
        last = max(sent)
        settled, previous = time.monotonic(), None
        while time.monotonic() - settled < 1.0:  # until the counters stop changing for 1 s
            current = (client.stats.get("clouds_received"), client.stats.get("generations"))
            if current != previous:
                settled, previous = time.monotonic(), current
            time.sleep(0.02)
        lost_in_transport = len(sent) - client.stats.get("clouds_received", 0)  # rospy's own queue
        dropped = (
            client.stats.get("dropped_clouds", 0)
            + client.stats.get("stale_clouds", 0)
            + lost_in_transport
        )
        latencies = [client.arrivals[s] - sent[s] for s in sent if s in client.arrivals]
        got_last = last in client.arrivals
    finally:
        client.close()
        node.interrupt()
    return dropped, latencies, got_last, len(sent)


def run(ctx) -> list[dict]:
    try:
        import rospy
    except ImportError:
        return [
            {
                "figure": "ROS node",
                "value": float("nan"),
                "unit": "",
                "note": "skipped: rospy not installed",
            }
        ]
    if shutil.which("rosmaster") is None:
        return [
            {
                "figure": "ROS node",
                "value": float("nan"),
                "unit": "",
                "note": "skipped: rosmaster not installed",
            }
        ]
    from hybridtrav.frame import Frame
    from hybridtrav.pipeline import Pipeline
    from hybridtrav.pipeline_config import load_pipeline_config
    from hybridtrav.ros.launcher import RosMaster
    from hybridtrav.ros.rospy_factory import RospyFactory

    scan = synthetic_scan(_pose(0.0))
    factory = RospyFactory()
    pipeline = Pipeline(
        load_pipeline_config(None, {"segmentation": {"kind": "none"}}, use_environment=False)
    )
    offline = []
    for k in range(4 if ctx.quick else 11):
        t = time.perf_counter()
        pipeline.process(Frame(T_map_lidar=_pose(0.1 * k), stamp=1000.0 + 0.25 * k, points=scan))
        offline.append(time.perf_counter() - t)
    offline = offline[1:]
    rows = []
    with RosMaster() as master:
        os.environ.update(
            {k: master.env[k] for k in ("ROS_MASTER_URI", "ROS_IP", "ROS_HOME", "ROS_LOG_DIR")}
        )
        rospy.init_node("hybridtrav_bench", anonymous=True, disable_signals=True)
        replay = _replay_latency(master, factory, scan, 4 if ctx.quick else 11)
        rows += [
            {
                "figure": "ROS node latency, last cloud -> cost map (replay mode), median",
                "value": 1e3 * float(np.median(replay)),
                "unit": "ms",
                "target": "",
                "note": f"{scan.shape[0]} points, {len(replay)} clouds, segmentation none",
            },
            {
                "figure": "lower bound: Pipeline.process on the same cloud, no ROS, median",
                "value": 1e3 * float(np.median(offline)),
                "unit": "ms",
                "target": "",
                "note": "mapping + generation in one process",
            },
        ]
        best, seconds = 0.0, (2.0 if ctx.quick else 4.0)
        for index, rate in enumerate(RATES[:3] if ctx.quick else RATES):
            dropped, latencies, got_last, total = _live_run(
                master, factory, scan, rate, seconds, f"bench_live_{index}"
            )
            if rate == 5.0 and latencies:
                rows.append(
                    {
                        "figure": "ROS node latency, cloud -> first map with it (live, 0.1 s timer), median",
                        "value": 1e3 * float(np.median(latencies)),
                        "unit": "ms",
                        "target": "",
                        "note": f"5 Hz input; p95 {1e3 * float(np.percentile(latencies, 95)):.0f} ms",
                    }
                )
            if dropped == 0 and got_last:
                best = rate
            else:
                rows.append(
                    {
                        "figure": f"live node at {rate:g} Hz: clouds dropped",
                        "value": float(dropped),
                        "unit": "clouds",
                        "target": "",
                        "note": f"of {total} in {seconds:g} s (drop-oldest queue)",
                    }
                )
                break
        rows.append(
            {
                "figure": "sustained cloud rate the live node keeps up with (no drops)",
                "value": best,
                "unit": "Hz",
                "target": ">= 10 Hz (OS1 rate)",
                "note": f"tried {', '.join(f'{r:g}' for r in RATES)} Hz, {seconds:g} s each",
            }
        )
        rospy.signal_shutdown("benchmark done")
    return rows
