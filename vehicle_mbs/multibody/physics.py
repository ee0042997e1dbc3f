"""Which physical effects the 3-D vehicle includes (vehicle_mbs.multibody.builder): the options and
the named choices that a scenario's run.physics and `crosscheck --physics` take. Free of the Exudyn
import, so that reading a scenario stays light."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Physics:
    """Which physical effects the 3-D model includes.

    gravity: weight of every body (and the suspension preloads that carry it); normal: 'rigid'
    (wheelset bounce and roll held by constraints, the paper's assumption) or 'elastic' (contact
    stiffness k_r per wheel); gyroscopic: the wheelsets' spin gyroscopic moment; roll_creepage: the
    wheelset's roll rate in the contact points' velocity (only felt when the roll is free); spin:
    the spin creepage's share of the creep forces on profile contact (False: Kalker's f23 = 0).
    """

    gravity: bool = True
    normal: str = "elastic"
    gyroscopic: bool = True
    roll_creepage: bool = True
    spin: bool = True

    def as_dict(self) -> dict:
        return {"gravity": self.gravity, "normal": self.normal, "gyroscopic": self.gyroscopic, "roll_creepage": self.roll_creepage,
                "spin": self.spin}


#: The paper's assumptions (section 3.1): no gravity effects, rigid normal contact, no gyroscopic moment.
PAPER = Physics(gravity=False, normal="rigid", gyroscopic=False)
FULL = Physics()
#: run.physics -> Physics (the scenario's validation and the run's dispatch read this registry)
PHYSICS = {"paper": PAPER, "full": FULL}
