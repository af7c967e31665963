"""scenario_player's parameters (the table the node declares and validates from).

Edit here: msg_config/scenario_player.yaml and the README table are generated from it
(``python tools/gen_params.py --write``).
"""

from __future__ import annotations

from ..common.schema import (
    NON_EMPTY,
    POSITIVE,
    Param,
    Schema,
    When,
)

SCENARIO_PLAYER = Schema("scenario_player", (
    "Parameters of scenario_player (loglo_ros.nodes.player.node): plays a scenario "
    "file's valve schedule, triggered actions and payload events on the command topics. "
    "ROS 2 params-file layout."), (
    Param("scenario", "paper_case1_horizontal", "shipped scenario name or path", NON_EMPTY,
          When.RESTART,
          "A shipped scenario name (scenarios/<name>.yaml) or a path to a scenario file."),
    Param("speed", 1.0, "scenario seconds per second of the followed clock", POSITIVE,
          note="Playback speed: scenario seconds per second of the clock the player "
          "follows (a change keeps scenario time continuous)."),
    Param("use_sim_time", False, "follow `/clock` (the launch file sets it when `speed` is "
          "not 1)", when=When.RESTART, builtin=True,
          note="Follow /clock (the simulator's time) instead of the wall clock. The "
          "simulator publishes /clock only when its real_time_factor is not 1, so this is "
          "false by default; launch/loglo_sim.launch.py sets it to true when speed != 1."),
    Param("publish_rate_hz", 100.0, "command rate on the wall clock (Hz); on sim time: every "
          "`/clock`", POSITIVE, When.RESTART,
          "Wall-clock mode: command publish rate (Hz); with use_sim_time the commands go "
          "out on every /clock message instead."),
    Param("wait_for_sim", 10.0, "wall-clock mode: wait this long (s) for the simulator to "
          "subscribe", POSITIVE,
          note="Wall-clock mode: wait up to this long (s) for a subscriber on the command "
          "topics."),
    Param("exit_at_end", True, "at the end send neutral commands and exit (false: idle)",
          when=When.RESTART),
    Param("allow_swing", False, "play scenarios of the 3D model (a swing schedule, "
          "initial swing, cross slope); sim_node must run the 3D model", when=When.RESTART,
          note="Play a scenario that swings or stands on a cross slope (commands.swing, "
          "triggers' commands.swing, initial.swing_deg, cross_slope_deg): sim_node must run "
          "the 3D model. By default such a scenario is refused, because the planar sim_node "
          "ignores swing/valve_command and would play a different machine. The player "
          "publishes swing/valve_command in every case (neutral without a schedule); the "
          "initial swing and cross slope are the simulator's to set."),
))
