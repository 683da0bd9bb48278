"""toroidal: toroidal traction variators and flywheel KERS.

Physics after Bottiglione, Carbone, De Novellis, Mangialardi and Mantriota,
*Mechanical Hybrid KERS Based on Toroidal Traction Drives*, Advances in
Tribology 2013, doi:10.1155/2013/918387.
"""

__version__ = "0.1.0"
