"""The dfhunt block library (installed as :mod:`dfhunt.nonlinearities`).

Every built-in block factory is importable from here under its registered name
(the entry points of the ``dfhunt.nonlinearities`` group)::

    from dfhunt.nonlinearities import saturation, backlash, conicity

One module per block, named ``<block>_block`` so that no module shares its name
with the factory the package exports (``saturation_block.saturation``,
``relay_block.Relay``, ...); the profile terms of the wheelset live in
:mod:`.profile_terms` (``conicity_block``, ``gravitational_force_block``,
``yaw_gravitational_stiffness_block``, exported also as ``conicity``,
``gravitational_force`` and ``yaw_gravitational_stiffness``).

Import the factories from the package (``from dfhunt.nonlinearities import
saturation``) and a block's module by its ``_block`` name
(``dfhunt.nonlinearities.saturation_block``).
"""

from . import (
    backlash_block,
    dead_zone_block,
    deadband_spring_block,
    polynomial_block,
    relay_block,
    relief_damper_block,
    saturation_block,
    tabulated_block,
)
from .backlash_block import Backlash, backlash
from .dead_zone_block import DeadZone, dead_zone
from .deadband_spring_block import DeadbandSpring, deadband_spring
from .polynomial_block import Polynomial, odd_power_factor, polynomial
from .profile_terms import (
    CONICITY_DFS,
    DEFAULT_CONICITY_DF,
    ConicityDF,
    get_conicity_df,
    ConicityBlock,
    GravitationalForceBlock,
    YawGravitationalStiffnessBlock,
    conicity_block,
    gravitational_force_block,
    yaw_gravitational_stiffness_block,
)
from .relay_block import Relay, relay
from .relief_damper_block import ReliefDamper, relief_damper
from .saturation_block import Saturation, saturation, saturation_gain
from .tabulated_block import Tabulated, tabulated

#: The profile-term factories under their registered (entry-point) names.
conicity = conicity_block
gravitational_force = gravitational_force_block
yaw_gravitational_stiffness = yaw_gravitational_stiffness_block

__all__ = [
    # factories, under their registered names
    "saturation", "dead_zone", "deadband_spring", "relay", "backlash", "polynomial", "tabulated",
    "relief_damper", "conicity", "gravitational_force", "yaw_gravitational_stiffness",
    # the profile-term factories under their own names
    "conicity_block", "gravitational_force_block", "yaw_gravitational_stiffness_block",
    # block classes and helpers
    "Saturation", "DeadZone", "DeadbandSpring", "Relay", "Backlash", "Polynomial", "Tabulated",
    "ReliefDamper", "ConicityBlock", "GravitationalForceBlock", "YawGravitationalStiffnessBlock",
    "CONICITY_DFS", "DEFAULT_CONICITY_DF", "ConicityDF", "get_conicity_df", "saturation_gain", "odd_power_factor",
]
