"""The NRP rules for Python transfer functions, checked with ast (never executed)."""

from __future__ import annotations

import textwrap

from bibikit.spec.tfcheck import TFSource, check_tf, normalise_inline


def _check(code: str) -> tuple[list[str], tuple[str, ...]]:
    problems, info = check_tf(TFSource(textwrap.dedent(code).lstrip("\n"), "tf.py"))
    return [p.render() for p in problems], info.names


def test_a_correct_tf_passes() -> None:
    rendered, names = _check(
        """
        @nrp.MapSpikeSink("left", nrp.brain.actors[1], nrp.leaky_integrator_alpha)
        @nrp.MapVariable("state", initial_value=0, scope=nrp.GLOBAL)
        # a comment between decorators does not matter
        @nrp.Neuron2Robot(Topic('/husky/cmd_vel', geometry_msgs.msg.Twist))
        def linear_twist(t, left, state):
            return None
        """
    )
    assert (rendered, names) == ([], ("linear_twist",))


def test_mapping_without_kind_decorator_is_allowed() -> None:
    rendered, names = _check(
        """
        @nrp.MapRobotSubscriber(key="camera", topic=Topic('/c', sensor_msgs.msg.Image))
        def watch(t, camera):
            pass
        """
    )
    assert (rendered, names) == ([], ("watch",))


def test_mapped_twice_and_non_string_key() -> None:
    rendered, _ = _check(
        """
        KEY = "a"
        @nrp.MapVariable("a")
        @nrp.MapVariable("a")
        @nrp.MapVariable(KEY)
        @nrp.Robot2Neuron()
        def f(t, a):
            pass
        """
    )
    assert rendered == [
        "tf.py:3:2: error: parameter 'a' of 'f' is mapped twice",
        "tf.py:4:2: error: @MapVariable on 'f' needs a string key naming a parameter",
    ]


def test_no_tf_and_unseeded_random() -> None:
    rendered, names = _check(
        """
        import numpy as np

        def helper(t):
            return np.random.uniform()
        """
    )
    assert names == ()
    assert rendered == [
        "tf.py:1:1: error: no transfer function found\n"
        "  hint: decorate a function with @nrp.Robot2Neuron() or @nrp.Neuron2Robot(...)",
        "tf.py:4:12: warning: unseeded random draws: runs will not be reproducible\n"
        "  hint: draw from a generator seeded from the experiment seed "
        "(bibikit.seeding.stream(seed, 'tf.<name>'))",
    ]


def test_the_code_is_never_executed(tmp_path) -> None:
    marker = tmp_path / "ran"
    _check(
        f"""
        open({str(marker)!r}, "w").write("x")
        @nrp.Robot2Neuron()
        def f(t):
            pass
        """
    )
    assert not marker.exists()


def test_inline_code_is_normalised_like_the_nrp() -> None:
    code, dropped = normalise_inline("\n\n    @nrp.Robot2Neuron()\n    def f(t):\n        pass\n")
    assert dropped == 2
    assert code.splitlines() == ["@nrp.Robot2Neuron()", "def f(t):", "    pass"]


def test_inline_tf_errors_point_into_the_bibi(write) -> None:
    from bibikit.spec import validate

    path = write(
        "s.bibi",
        """
        <bibi xmlns="http://schemas.humanbrainproject.eu/SP10/2014/BIBI"
              xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
          <transferFunction xsi:type="PythonTransferFunction">
            @nrp.Robot2Neuron()
            def f(time):
                pass
          </transferFunction>
        </bibi>
        """,
    )
    assert [(d.file, d.line, d.message) for d in validate(path)] == [
        (str(path), 5, "the first parameter of transfer function 'f' must be 't'")
    ]
