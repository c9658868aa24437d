"""What a pip user does: gymnasium.make of braitenberg's id with no import of braitenberg.

Run by `make package-check` in the fresh venvs where the sdist and the wheel are installed:
the wheel's `braitenberg_gym.pth` start-up line must register the id when gymnasium is
imported, and nothing of braitenberg may be imported before that.
"""

import sys

assert "braitenberg" not in sys.modules, "braitenberg was imported at start-up"
assert "gymnasium" not in sys.modules, "gymnasium was imported at start-up"

import gymnasium  # noqa: E402

assert "braitenberg" not in sys.modules, "registering imported braitenberg"
env = gymnasium.make("braitenberg/Navigate-v0", obstacles=2)
obs, info = env.reset(seed=1)
obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
assert obs.dtype == "float32" and obs.shape == (8,), (obs.dtype, obs.shape)
env.close()
print(f"gymnasium.make({env.spec.id!r}) without an import: {type(env.unwrapped).__name__} {obs.shape}")
