"""summarize_messages and LogSummary against hand counts."""

from __future__ import annotations

import json
import math

import pytest

from gffsim.flightdata.logsummary import LogSummary, MessageSummary, summarize_messages


def test_counts_rates_and_gaps_by_hand():
    summaries = summarize_messages(
        {
            "ATT": [0.0, 0.1, 0.2, 0.5],  # steps 0.1 0.1 0.3: median 0.1 s, largest 0.3 s
            "FMT": [math.nan] * 3,  # no time stamps, still counted
            "MODE": [4.0],
        }
    )
    att, fmt, mode = summaries  # sorted by name
    assert att == MessageSummary("ATT", 4, 0.0, 0.5, pytest.approx(10.0), pytest.approx(0.3))
    assert fmt.name == "FMT" and fmt.count == 3 and math.isnan(fmt.start_s)
    assert mode.count == 1 and mode.start_s == mode.end_s == 4.0 and math.isnan(mode.rate_hz)


def test_repeated_stamps_do_not_make_an_infinite_rate():
    (burst,) = summarize_messages({"PARM": [1.0, 1.0, 1.0, 1.5, 2.0]})
    assert burst.rate_hz == pytest.approx(2.0) and burst.largest_gap_s == pytest.approx(0.5)


def test_the_text_and_json_name_the_channels_found_and_missing():
    summary = LogSummary(
        source="f.bin",
        kind="ArduPilot DataFlash",
        messages=summarize_messages({"ATT": [0.0, 0.04, 0.08]}),
        found={"theta_rad": "ATT.Pitch"},
        missing={"airspeed_mps": "ARSP.Airspeed"},
        parameters=3,
        notes=("a note",),
    )
    text = summary.text()
    assert "f.bin: ArduPilot DataFlash, 1 message types, 3 parameters" in text
    assert "theta_rad" in text and "(would come from ARSP.Airspeed)" in text and "a note" in text
    data = json.loads(json.dumps(summary.as_dict()))
    assert data["messages"]["ATT"]["rate_hz"] == pytest.approx(25.0)
    assert data["channels_missing"] == {"airspeed_mps": "ARSP.Airspeed"}
    with pytest.raises(KeyError):
        summary.message("IMU")
