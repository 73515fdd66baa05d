"""Reference networks for benchmarks and cross-engine tests (not used by a run).

:mod:`~bibikit.testing.networks`: the seed paper's 28-neuron balancer brain, a Brunel (2000)
balanced random network, and Bernoulli spike trains to drive them.
"""
