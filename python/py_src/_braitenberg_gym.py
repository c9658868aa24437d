"""Registers braitenberg's Gymnasium environments the moment Gymnasium is imported.

Gymnasium 1.0 removed the entry-point plugins through which an installed package could add its
environment ids on ``import gymnasium``. The wheel therefore ships ``braitenberg_gym.pth``,
which the interpreter runs at start-up; its one line imports this module, which only puts a
finder on ``sys.meta_path``: no import of Gymnasium, NumPy or braitenberg happens until a
program imports ``gymnasium`` itself. When it does, the finder lets the normal finders locate
and load Gymnasium, then registers every id of :data:`ENVIRONMENTS` by its entry-point
string, so ``gymnasium.make("braitenberg/Navigate-v0")`` works without an import of
``braitenberg.gym`` (which is imported by ``make``, through the entry point).

Set ``BRAITENBERG_NO_GYM_HOOK=1`` to start without the finder. A failure to register is a
warning, never a failed ``import gymnasium``.
"""

from __future__ import annotations

import os
import sys

#: Environment id -> entry point (``module:attribute``), registered with Gymnasium.
ENVIRONMENTS = {"braitenberg/Navigate-v0": "braitenberg.gym:NavigateEnv"}


def register() -> None:
    """Registers every id of :data:`ENVIRONMENTS` that Gymnasium does not hold yet."""
    import gymnasium

    for env_id, entry_point in ENVIRONMENTS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point=entry_point)


class _RegisteringLoader:
    """Runs Gymnasium's own loader, then :func:`register`; gives the module its loader back."""

    def __init__(self, loader):
        self._loader = loader

    def create_module(self, spec):
        return self._loader.create_module(spec)

    def exec_module(self, module):
        spec = module.__spec__
        spec.loader = self._loader
        module.__loader__ = self._loader
        self._loader.exec_module(module)
        try:
            register()
        except Exception as e:  # never fail the user's import of gymnasium
            import warnings

            warnings.warn(
                f"braitenberg could not register its Gymnasium environments ({e!r}); "
                "import braitenberg.gym to register them",
                RuntimeWarning,
                stacklevel=2,
            )


class _GymnasiumFinder:
    """A ``sys.meta_path`` finder that only answers for ``gymnasium``, once."""

    def find_spec(self, name, path=None, target=None):
        if name != "gymnasium":
            return None
        sys.meta_path[:] = [f for f in sys.meta_path if f is not self]
        import importlib.util

        spec = importlib.util.find_spec(name)
        if spec is None or spec.loader is None or not hasattr(spec.loader, "exec_module"):
            return spec
        spec.loader = _RegisteringLoader(spec.loader)
        return spec


def install() -> None:
    """Puts the finder on ``sys.meta_path`` (what the ``.pth`` line calls), unless
    ``BRAITENBERG_NO_GYM_HOOK`` is set or Gymnasium is imported already (then registers)."""
    if os.environ.get("BRAITENBERG_NO_GYM_HOOK"):
        return
    if "gymnasium" in sys.modules:
        register()
        return
    if not any(isinstance(f, _GymnasiumFinder) for f in sys.meta_path):
        sys.meta_path.insert(0, _GymnasiumFinder())
