"""Where each quantity sits in the augmented state of a one-mass system.

The mechanical state (x, v, and the spring's plastic part z) comes first, then the
forcing's state: support B as ``P_B = a sin(theta)``, ``Q_B = a cos(theta)``
(``theta = Omega tau + phase0``), support A likewise, a constant 1, and a recorded
ground acceleration as its value ``G0`` and slope ``G1`` on the current sample
interval.  Scaling the harmonics by their amplitudes keeps every entry of a phase
matrix O(1), so the flow's steps stay long.
"""

X = 0
V = 1
Z = 2
PB = 3
QB = 4
PA = 5
QA = 6
ONE = 7
G0 = 8
G1 = 9
DIM = 10

# parameters of a system (one float64 array, ``par``)
P_A = 0  # a: amplitude of support B
P_OM = 1  # Omega
P_ETA = 2  # eta
P_ZETA = 3  # zeta
P_ALPHA = 4  # alpha: post-yield stiffness ratio
P_UY = 5  # u_y: yield displacement (inf: never yields)
P_AA = 6  # a_A: amplitude of support A
P_OMA = 7  # Omega_A
P_REC = 8  # 1: a recorded ground acceleration drives the block (relative coordinates)
N_PAR = 9

# element phases
STICK = 0
SLIDE = 1
ELASTIC = 0
YIELDING = 1

# event codes (the first three are the linear model's)
EV_STICK_START = 0
EV_STICK_END = 1
EV_REVERSAL = 2
EV_YIELD_START = 3
EV_YIELD_END = 4
