import braitenberg


def test_version_is_the_crate_version():
    assert braitenberg.__version__.count(".") == 2


def test_sim_module_is_exported():
    from braitenberg import sim

    assert braitenberg.sim is sim
    for name in sim.__all__:
        assert getattr(sim, name).__doc__, name
    assert {"ScenarioError", "SimulationError", "sim"} <= set(braitenberg.__all__)
