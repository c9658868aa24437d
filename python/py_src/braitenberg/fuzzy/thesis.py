"""The fuzzy systems of Şirin (2005), as defined in the Rust crate's ``thesis`` module.

Distances in metres, angles in radians, counter-clockwise positive (left positive), so the
thesis's "0.87 rad to the right" is ``-0.87`` here. Each call returns a new, independent
:class:`~braitenberg.fuzzy.FuzzySystem`.
"""

from __future__ import annotations

import math

from braitenberg._native import (
    FuzzySystem,
    move_to_goal,
    move_to_goal_clear_ahead,
    obstacle_avoidance,
    two_sensor_example,
    wall_following,
)

__all__ = [
    "AGE_SLOPE_PER_YEAR",
    "age_groups",
    "move_to_goal",
    "move_to_goal_clear_ahead",
    "obstacle_avoidance",
    "two_sensor_example",
    "wall_following",
]


#: Slope of the age sets' sigmoid flanks [1/year]: ``ln(2.125)``, the one value for which a
#: flank that crosses 0.5 at 60 years gives 0.32 at 61 (section 3.1.1's two numbers).
AGE_SLOPE_PER_YEAR = math.log(2.125)


def age_groups() -> FuzzySystem:
    """Section 3.1.1's age example (figures 3-2 and 3-3, lost): "young", "middle aged" and
    "old" on a 0..90 year lifespan, as a one-input system (``age`` in years) whose output
    ``group`` (0 young, 1 middle aged, 2 old) names the set.

    The figures are lost; the thesis gives three numbers: 60 is 0.5 middle aged, 61 is 0.32
    middle aged, and 60 is "0,3" old. The shapes here are chosen to give exactly those
    numbers, so they calibrate the sets and check nothing: *middle aged* is a difference of
    sigmoids with flanks at 30 and 60 years, *young* and *old* are sigmoids falling at 30 and
    rising at 61 years, all with the slope :data:`AGE_SLOPE_PER_YEAR` (then 60 is 0.32 old,
    the thesis's "0,3").
    """
    from braitenberg.fuzzy import Sigmoid, SigmoidDifference, Triangle, Variable

    a = AGE_SLOPE_PER_YEAR
    return FuzzySystem.build(
        name="age_groups",
        inputs=[Variable("age", (0.0, 90.0), terms={
            "young": Sigmoid(center=30.0, slope=-a),
            "middle_aged": SigmoidDifference(slope1=a, center1=30.0, slope2=a, center2=60.0),
            "old": Sigmoid(center=61.0, slope=a),
        })],
        outputs=[Variable("group", (0.0, 2.0), terms={
            "young": Triangle(-1.0, 0.0, 1.0),
            "middle_aged": Triangle(0.0, 1.0, 2.0),
            "old": Triangle(1.0, 2.0, 3.0),
        })],
        rules=["if age is young then group is young",
               "if age is middle_aged then group is middle_aged",
               "if age is old then group is old"],
    )
