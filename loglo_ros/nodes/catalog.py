"""The parameter tables of the six nodes, in the order of the README.

Each node's table lives in its room (``nodes/<room>/params.py``); this is the list the
generator (tools/gen_params.py) and the tests walk.
"""

from __future__ import annotations

from .foxglove.params import FOXGLOVE_NODE
from .guard.params import GUARD_NODE
from .monitor.params import MONITOR_NODE
from .player.params import SCENARIO_PLAYER
from .sim.params import SIM_NODE
from .teleop.params import TELEOP_NODE

#: The schemas, in the order of the README.
SCHEMAS = (SIM_NODE, MONITOR_NODE, TELEOP_NODE, SCENARIO_PLAYER, GUARD_NODE, FOXGLOVE_NODE)
