"""shipsph: a weakly-compressible delta-SPH solver for free-surface flows around ships.

Reproduces and extends Marrone, Bouscasse, Colagrossi & Antuono (2012), *Study of ship
wave breaking patterns using 3D parallel SPH simulations*, Computers & Fluids 69:54-66.
"""

__version__ = "0.1.0"
