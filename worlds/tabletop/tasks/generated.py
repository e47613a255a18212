"""DAHLIA's generated, out-of-distribution tasks G1-G10 (Fig. 3, right column), in order."""

from .generated_circles import AlternatingCircle, CircleAroundBall, ConcentricCircles
from .generated_counting import GroupsInZones, MajorityColour, MaximalOdd
from .generated_structures import BisectorLine, Cube, FillFixtures, Pyramid

GENERATED = [Pyramid(), Cube(), AlternatingCircle(), CircleAroundBall(), ConcentricCircles(), GroupsInZones(),
             MaximalOdd(), MajorityColour(), BisectorLine(), FillFixtures()]
