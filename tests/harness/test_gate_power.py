"""The false-alarm command on generated scenes: it prints its seed, passes the right tracer."""

import pytest

from harness.gate_power import main


@pytest.mark.slow
def test_a_generated_scene_raises_no_false_alarm_at_16_spp(capsys):
    assert main(["--seed", "20261221", "--count", "2", "--spp", "16"]) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[0].startswith("seed 20261221 (profile small, 2 scenes")
    assert "false alarms: 0 of 2 scenes at spp [16]" in out
