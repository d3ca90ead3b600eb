"""The ROS node core writes the whole drive's map files at shutdown when ~whole_drive_dir is set."""

import numpy as np
from test_core import cloud, make_core, translation


def test_the_whole_drive_is_written_at_shutdown_when_asked(tmp_path):
    from hybridtrav.io.npz import load_grid_npz
    from hybridtrav.mapping.global_map import GlobalMapSettings, WholeDriveMap

    core, pipeline, tf, _ = make_core(whole_drive_dir=str(tmp_path / "drive"))
    pipeline.global_map = WholeDriveMap(GlobalMapSettings(), resolution=0.5)
    tf.poses[1.0] = translation(5.0, -2.0)
    core.on_cloud(cloud(1.0))
    pipeline.global_map.absorb(pipeline.generate().grid)  # what Pipeline.generate does after each map
    core.stop()
    whole = load_grid_npz(tmp_path / "drive" / "whole_drive.npz")
    np.testing.assert_array_equal(whole.grid["fused_cost"], [[np.nan, 0.0, 0.25, 1.0]] * 4)
    assert whole.stamp == 1.0
    assert (tmp_path / "drive" / "global_map" / "global_map.txt").is_file()
    assert (tmp_path / "drive" / "whole_drive.yaml").is_file()


def test_no_whole_drive_files_without_the_parameter_or_without_a_map(tmp_path, caplog):
    core, pipeline, _, _ = make_core()
    core.stop()  # nothing asked, nothing written, no global_map needed
    core, pipeline, _, _ = make_core(whole_drive_dir=str(tmp_path / "drive"))
    pipeline.global_map = None
    core.stop()
    assert not (tmp_path / "drive").exists() and "global_map.enabled is off" in caplog.text
