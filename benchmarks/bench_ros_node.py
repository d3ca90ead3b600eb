"""The ROS node on a real ROS master on loopback: latency and the sustained input rate.

A private `rosmaster` and the node (`python -m hybridtrav.ros`, geometry only: segmentation
`none`) run as subprocesses; this process publishes synthetic OS1-64-like scans (64 x 1024 beams
on flat ground with a box) with their TF and listens to `~cost_map`.

- latency, replay mode: one cloud published, time until the OccupancyGrid stamped with it arrives
  (mapping + generation + both ROS hops); the lower bound is the node's own mapping + generation
  time for the same clouds (reported in its `~stats`), i.e. the latency without any ROS transport.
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

RATES = (5.0, 10.0, 20.0, 40.0, 80.0, 160.0)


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

    def send(self, stamp: float, cloud, pose: np.ndarray) -> float:
        """Publish the pose on /tf, then `cloud` restamped; returns the time the cloud went out."""
        from hybridtrav.io.ros_geometry import StampedTransform

        rm, f = self.rm, self.factory
        self.tf.publish(
            rm.transforms_to_tf_message(f, [StampedTransform("map", "lidar", stamp, pose)])
        )
        cloud.header.stamp = rm.make_header(f, "lidar", stamp).stamp
        sent = time.perf_counter()
        self.cloud.publish(cloud)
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


def _replay_latency(master, factory, cloud, count):
    """(latencies, node-side mapping + generation times) of `count` clouds in replay mode."""
    node = _start(master, "bench_replay", {"mode": "replay"})
    client = _Client(master, node, factory)
    latencies, compute = [], []
    try:
        for k in range(count):
            stamp = 1000.0 + 0.25 * k
            sent = client.send(stamp, cloud, _pose(0.1 * k))
            client._wait(
                lambda stamp=stamp: (
                    stamp in client.arrivals and client.stats.get("last_step_stamp") == stamp
                ),
                30,
                f"the map of cloud {k}",
            )
            latencies.append(client.arrivals[stamp] - sent)
            compute.append(client.stats["last_step_seconds"])
    finally:
        client.close()
        node.interrupt()
    return latencies[1:], compute[1:]  # the first one includes warm-up (allocations, first TF)


def _live_run(master, factory, cloud, rate, seconds, name):
    node = _start(master, name, {"mode": "live", "generation_period": 0.1})
    client = _Client(master, node, factory)
    sent = {}
    try:
        # jittered send times (fixed seed), so that the input is not phase-locked to the timer
        jitter = np.random.default_rng(7).uniform(0.0, 0.5 / rate, int(rate * seconds))
        start = time.perf_counter()
        for k in range(int(rate * seconds)):
            while time.perf_counter() < start + k / rate + jitter[k]:
                time.sleep(0.0005)
            stamp = 2000.0 + 0.25 * k
            sent[stamp] = client.send(stamp, cloud, _pose(0.05 * k))
        last = max(sent)
        settled, previous = time.monotonic(), None
        while time.monotonic() - settled < 1.0:  # until the counters stop changing for 1 s
            current = (client.stats.get("clouds_received"), client.stats.get("generations"))
            if current != previous:
                settled, previous = time.monotonic(), current
            time.sleep(0.02)
        lost_in_transport = len(sent) - client.stats.get("clouds_received", 0)  # rospy's own queue
        by_node = client.stats.get("dropped_clouds", 0) + client.stats.get("stale_clouds", 0)
        dropped = (by_node, lost_in_transport)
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
    from hybridtrav.io import ros_messages as rm
    from hybridtrav.ros.launcher import RosMaster
    from hybridtrav.ros.rospy_factory import RospyFactory

    scan = synthetic_scan(_pose(0.0))
    factory = RospyFactory()
    cloud = rm.points_to_pointcloud2(factory, scan, "lidar", 0.0)
    rows = []
    with RosMaster() as master:
        for key in ("ROS_MASTER_URI", "ROS_IP", "ROS_HOME", "ROS_LOG_DIR"):
            os.environ[key] = master.env[key]
        rospy.init_node("hybridtrav_bench", anonymous=True, disable_signals=True)
        latencies, compute = _replay_latency(master, factory, cloud, 6 if ctx.quick else 21)
        note = f"{scan.shape[0]}-point scans, {len(latencies)} clouds, segmentation none"
        rows += [
            {
                "figure": "ROS node latency, cloud published -> its cost map received (replay), median",
                "value": 1e3 * float(np.median(latencies)),
                "unit": "ms",
                "target": "",
                "note": f"{note}; p95 {1e3 * float(np.percentile(latencies, 95)):.1f} ms",
            },
            {
                "figure": "lower bound: the node's mapping + generation of the same clouds, median",
                "value": 1e3 * float(np.median(compute)),
                "unit": "ms",
                "target": "",
                "note": "measured inside the node (~stats last_step_seconds); the rest is ROS",
            },
        ]
        best, seconds = 0.0, (2.0 if ctx.quick else 4.0)
        rates = RATES[:3] if ctx.quick else RATES
        for index, rate in enumerate(rates):
            dropped, live, got_last, total = _live_run(
                master, factory, cloud, rate, seconds, f"bench_live_{index}"
            )
            if rate == 10.0 and live:
                rows.append(
                    {
                        "figure": "ROS node latency, cloud -> first map with it (live, 0.1 s timer)",
                        "value": 1e3 * float(np.median(live)),
                        "unit": "ms",
                        "target": "",
                        "note": f"10 Hz input (jittered), median; p95 "
                        f"{1e3 * float(np.percentile(live, 95)):.0f} ms; the timer adds 0..100 ms",
                    }
                )
            by_node, in_transport = dropped
            if by_node + in_transport == 0 and got_last:
                best = rate
            else:
                rows.append(
                    {
                        "figure": f"live node at {rate:g} Hz: clouds dropped",
                        "value": float(by_node + in_transport),
                        "unit": "clouds",
                        "target": "",
                        "note": f"of {total} in {seconds:g} s: {by_node} by the node's drop-oldest "
                        f"queue, {in_transport} before reaching it (rospy's queues)",
                    }
                )
                break
        rows.append(
            {
                "figure": "sustained cloud rate the live node keeps up with (no drops)",
                "value": best,
                "unit": "Hz",
                "target": ">= 10 Hz (the OS1's rate)",
                "note": f"tried {', '.join(f'{r:g}' for r in rates)} Hz, {seconds:g} s each",
            }
        )
        rospy.signal_shutdown("benchmark done")
    return rows
