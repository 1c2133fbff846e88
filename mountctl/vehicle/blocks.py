"""Building blocks of the vehicle models (rigid bodies, spring-dampers, tyres).

They live in :mod:`mountctl.bodies`, shared with the single mount and the powertrain; this
module keeps their vehicle-side names.
"""

from ..bodies import point_mass, rigid_body, spring_damper, tyre_spring

__all__ = ["point_mass", "rigid_body", "spring_damper", "tyre_spring"]
