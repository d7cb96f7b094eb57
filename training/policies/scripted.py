"""The scripted controllers by name ("circling", "straight", "ardusoar"), built for an env
config's action set and limits; :mod:`.policy` loads them beside trained models, and a
residual agent (:mod:`.residual`) flies one as its base."""

from __future__ import annotations

from collections.abc import Callable

from thermalsoar.envs.ardusoar import ardusoar_controller
from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.controllers import AttitudeController, circling_controller, straight_controller
from thermalsoar.envs.errors import ConfigError

CONTROLLERS: dict[str, Callable[..., AttitudeController]] = {
    "circling": circling_controller,
    "straight": straight_controller,
    "ardusoar": ardusoar_controller,  # rule-based thermalling and search (envs/ardusoar.py)
}


def controller_policy(name: str, config: EnvConfig | None = None) -> AttitudeController:
    """A scripted controller acting within the config's action set and limits."""
    if name not in CONTROLLERS:
        raise ConfigError(f"controller must be one of {sorted(CONTROLLERS)}, got {name!r}")
    config = config or EnvConfig()
    controller = CONTROLLERS[name](n_actions=len(config.actions))
    controller.limits = config.action_limits()
    if hasattr(controller, "configure"):  # a controller that also needs the glider's polar
        controller.configure(config)
    return controller
