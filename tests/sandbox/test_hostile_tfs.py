"""Hostile transfer functions: refused under the restricted policy (the default), naming the
file and line; run as written with trust (the user's choice). Each does something visible
when it runs (a file, a process, a connection), and the test looks for it."""

from __future__ import annotations

import socket
import subprocess
import sys
from pathlib import Path

import pytest

from bibikit import Experiment, Limits, UserError
from bibikit.record import read_manifest, verify

from .conftest import events


def run(spec: Path, out: Path, *, trust: bool, limits: Limits | None = None):
    with Experiment(spec, out=out, trust=trust, limits=limits) as experiment:
        return experiment.run()


def refused(spec: Path, out: Path) -> str:
    """The error of a restricted run (none of the code's effects may happen)."""
    with pytest.raises(UserError) as raised:
        run(spec, out, trust=False)
    text = raised.value.render()
    assert "refused by the restricted policy" in text
    assert "hint: if you trust this spec's author, run it with bibikit run --trust" in text
    return text


HOSTILE = {
    "open_for_writing": ('open(MARKER, "w").write("pwned")', "'open' reaches files"),
    "os_system": ('import os\nos.system("touch " + MARKER)', "import of 'os'"),
    "dunder_import": ('__import__("subprocess").run(["touch", MARKER])',
                      '"__import__" is an invalid variable name'),
    "subclasses_walk": (
        'classes = ().__class__.__base__.__subclasses__()\n'
        'wrap = [c for c in classes if c.__name__ == "_wrap_close"][0]\n'
        'wrap.__init__.__globals__["system"]("touch " + MARKER)',
        '"__base__" is an invalid attribute name'),
}


@pytest.mark.parametrize("name", sorted(HOSTILE))
def test_hostile_tf_is_refused_and_runs_with_trust(name, tf_spec, tmp_path):
    body, reason = HOSTILE[name]
    marker = tmp_path / "marker"
    spec = tf_spec(body, top=f"MARKER = {str(marker)!r}\n")
    text = refused(spec, tmp_path / "restricted.mcap")
    assert f"tf.py:5: refused by the restricted policy: {reason}" in text, text
    assert not marker.exists()
    summary = run(spec, tmp_path / "trusted.mcap", trust=True)
    assert summary.status == "completed" and marker.exists()
    assert read_manifest(tmp_path / "trusted.mcap")["restricted"] is False


def test_a_dunder_walk_through_getattr_is_refused_when_it_runs(tf_spec, tmp_path):
    spec = tf_spec('name = "__cl" + "ass__"\nclientLogger.info(getattr((), name))')
    text = refused(spec, tmp_path / "restricted.mcap")
    assert ("transfer function 'hostile' (tf.py:5): refused by the restricted policy: "
            "attribute '__class__' of tuple") in text and "at t = 0.000 s" in text
    assert verify(tmp_path / "restricted.mcap").ok
    run(spec, tmp_path / "trusted.mcap", trust=True)
    logged = [e["data"]["message"] for e in events(tmp_path / "trusted.mcap")
              if e["kind"] == "client_log"]
    assert logged[0] == "<class 'tuple'>"


def test_a_socket_to_localhost_is_refused_and_connects_with_trust(tf_spec, tmp_path):
    with socket.create_server(("127.0.0.1", 0)) as server:
        server.settimeout(10)
        port = server.getsockname()[1]
        spec = tf_spec(f'import socket\nsocket.create_connection(("127.0.0.1", {port})).close()')
        assert "import of 'socket'" in refused(spec, tmp_path / "restricted.mcap")
        server.settimeout(0.0)
        with pytest.raises(BlockingIOError):
            server.accept()  # nobody connected
        server.settimeout(10)
        run(spec, tmp_path / "trusted.mcap", trust=True)
        connection, _ = server.accept()
        connection.close()


@pytest.mark.parametrize("trust", [False, True], ids=["restricted", "trusted"])
def test_an_endless_loop_is_stopped_by_the_budget(trust, tf_spec, tmp_path):
    spec = tf_spec("if t > 0.05:\n    while True:\n        pass")
    out = tmp_path / "loop.mcap"
    with pytest.raises(UserError) as raised:
        run(spec, out, trust=trust, limits=Limits(call_s=0.2))
    message = raised.value.message
    assert message.startswith("transfer function 'hostile' (tf.py:5) ran longer than its "
                              "budget of 0.2 s (stopped after "), message
    assert message.endswith("at t = 0.060 s")
    assert "--call-budget" in raised.value.hint
    assert verify(out).ok
    assert events(out)[-1]["data"]["status"].startswith("failed: transfer function 'hostile'")


def test_restricted_code_cannot_swallow_the_stop(tf_spec, tmp_path):
    spec = tf_spec("while True:\n    try:\n        while True:\n            pass\n"
                   "    except BaseException:\n        pass")
    with pytest.raises(UserError, match="ran longer than its budget of 0.2 s"):
        run(spec, tmp_path / "swallow.mcap", trust=False, limits=Limits(call_s=0.2))
    assert verify(tmp_path / "swallow.mcap").ok


def test_the_cli_refuses_and_trust_runs(tf_spec, tmp_path):
    marker = tmp_path / "marker"
    spec = tf_spec('import os\nos.system("touch " + MARKER)', top=f"MARKER = {str(marker)!r}\n")
    command = [sys.executable, "-m", "bibikit", "run", str(spec), "--duration", "0.1", "--out"]
    done = subprocess.run([*command, str(tmp_path / "r.mcap")], capture_output=True, text=True,
                          check=False)
    assert done.returncode == 1 and "Traceback" not in done.stderr
    assert done.stderr.startswith(
        "error: tf.py:5: refused by the restricted policy: import of 'os'"), done.stderr
    assert not marker.exists()
    done = subprocess.run([*command, str(tmp_path / "t.mcap"), "--trust"], capture_output=True,
                          text=True, check=False)
    assert done.returncode == 0, done.stderr
    assert marker.exists()


def test_a_brain_script_reading_etc_passwd_is_refused_and_runs_with_trust(brain_spec,
                                                                          tmp_path):
    spec = brain_spec("""\
        from hbp_nrp_cle.brainsim import simulator as sim
        size = 2 if open("/etc/passwd").read() else 1
        circuit = sim.Population(size, sim.IF_curr_exp())
        """)
    text = refused(spec, tmp_path / "restricted.mcap")
    assert "brain.py:2: refused by the restricted policy: 'open' reaches files" in text
    with Experiment(spec, out=tmp_path / "trusted.mcap", trust=True) as experiment:
        assert experiment.loop.plan.populations == {"circuit": 2}  # it read the file
        assert experiment.run().status == "completed"
