"""The MCAP export's geometry and a run folder written before the picture existed (tracks from
``tracks.csv``, no AIS log), read back with the ``mcap`` library and validated against
Foxglove's JSON Schemas."""

from __future__ import annotations

import json
import math

import jsonschema
import pytest
from mcap.reader import make_reader

from tests.conftest import CALM
from usv_sitl.export_mcap import Row, export, hull_en
from usv_sitl.foxglove_messages import enu_covariance, yaw_pose
from usv_sitl.foxglove_schemas import NAMES, schema


def test_hull_bow_points_where_she_heads_and_the_pose_turns_x_to_the_heading():
    row = Row(
        t_unix_s=0.0,
        mmsi=1,
        role="own",
        north_m=100.0,
        east_m=50.0,
        lat_deg=0.0,
        lon_deg=0.0,
        heading_deg=90.0,
        cog_deg=90.0,
        sog_m_s=1.0,
        length_m=80.0,
        beam_m=12.0,
    )
    bow = hull_en(row)[0]
    assert bow == pytest.approx((90.0, 100.0))  # 40 m east of her centre
    q = yaw_pose(0.0, 0.0, 90.0)["orientation"]  # heading east: yaw 0 in ENU
    assert (q["z"], q["w"]) == pytest.approx((0.0, 1.0))
    q = yaw_pose(0.0, 0.0, 0.0)["orientation"]  # heading north: yaw 90 deg
    assert (q["z"], q["w"]) == pytest.approx((math.sin(math.pi / 4), math.cos(math.pi / 4)))
    assert enu_covariance(4.0, 1.0, 9.0) == [9.0, 1.0, 0.0, 1.0, 4.0, 0.0, 0.0, 0.0, 0.0]


def test_the_schemas_are_foxgloves_own():
    for name in NAMES:
        assert schema(name)["title"] == f"foxglove.{name}"
        jsonschema.Draft7Validator.check_schema(schema(name))


def test_an_older_run_folder_exports_its_tracks_from_tracks_csv(tmp_path):
    folder = tmp_path / "run"
    folder.mkdir()
    (folder / "scenario.toml").write_text(CALM)
    truth = ["t_s,mmsi,role,north_m,east_m,lat_deg,lon_deg,heading_deg,cog_deg,sog_m_s"]
    truth += [f"{t}.0,999000001,own,{5.0 * t},0.0,38.0,121.0,0.0,0.0,5.0" for t in range(5)]
    (folder / "truth.csv").write_text("\n".join(truth) + "\n")
    tracks = ["t_s,mmsi,north_m,east_m,cog_deg,sog_m_s,pos_sigma_m"]
    tracks += [f"{t}.0,7,1000.0,0.0,180.0,4.0,6.0" for t in range(3)]
    (folder / "tracks.csv").write_text("\n".join(tracks) + "\n")
    decision = {
        "t_s": 1.0,
        "behaviour": "los",
        "reason": "no collision risk",
        "heading_cmd_deg": 0.0,
        "speed_cmd_m_s": 5.0,
    }
    (folder / "decisions.jsonl").write_text(json.dumps(decision) + "\n")
    counts = export(folder, tmp_path / "run.mcap")
    assert counts["/own/fix"] == 5 and counts["/tracks/7"] == 3 and counts["/decisions"] == 1
    assert not any(topic.startswith("/ais/") for topic in counts)
    seen = 0
    with open(tmp_path / "run.mcap", "rb") as f:
        for s, channel, message in make_reader(f).iter_messages():
            body = json.loads(message.data)
            jsonschema.validate(body, json.loads(s.data))
            if channel.topic == "/tracks/7":
                assert body["position_covariance"][0] == pytest.approx(36.0)
                assert body["position_covariance_type"] == 1  # approximated from one sigma
            seen += 1
    assert seen == sum(counts.values())
    with pytest.raises(FileNotFoundError):
        export(tmp_path, tmp_path / "none.mcap")
