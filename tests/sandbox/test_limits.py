"""The limits on a spec's Python: memory growth past the ceiling stops the run naming the
transfer function; limits are checked as given; the manifest records them."""

from __future__ import annotations

import pytest

from bibikit import Experiment, Limits, UserError
from bibikit.record import read_manifest, verify

from .conftest import events

HOARD = """\
hoard = []
"""


def test_memory_growth_past_the_limit_stops_the_run(tf_spec, tmp_path):
    spec = tf_spec("hoard.append(np.ones(8 * 2**20))  # 64 MB a period", top=HOARD)
    out = tmp_path / "hoard.mcap"
    with pytest.raises(UserError) as raised, Experiment(
            spec, out=out, limits=Limits(memory_mb=300)) as experiment:
        experiment.run()
    message = raised.value.message
    assert message.startswith("transfer function 'hostile' (tf.py:5) went over the memory "
                              "limit: the run may grow by 300 MB"), message
    stopped_at = float(message.rsplit("t = ", 1)[1].removesuffix(" s"))
    assert 0.04 <= stopped_at <= 0.12  # after 3 to 5 periods of 64 MB
    assert "--memory-limit" in raised.value.hint
    assert verify(out).ok and events(out)[-1]["data"]["status"].startswith("failed")


def test_without_a_ceiling_the_same_code_runs(tf_spec, tmp_path):
    spec = tf_spec("hoard.append(np.ones(8 * 2**20))\nif len(hoard) > 6:\n    hoard.pop(0)",
                   top=HOARD)
    out = tmp_path / "free.mcap"
    with Experiment(spec, out=out, duration=0.1, limits=Limits(memory_mb=0)) as experiment:
        assert experiment.run().status == "completed"
    assert read_manifest(out)["limits"] == {"call_s": 1.0, "load_s": 60.0, "memory_mb": 0.0}
    assert read_manifest(out)["restricted"] is True


@pytest.mark.parametrize("bad", [{"call_s": -1.0}, {"memory_mb": float("nan")},
                                 {"load_s": "1"}])
def test_limits_are_checked(bad):
    with pytest.raises(UserError, match=f"limit {next(iter(bad))} must be a number >= 0"):
        Limits(**bad)
