"""foxglove_node: every loglo_ros topic served live over Foxglove's WebSocket protocol.

``node.py`` the thin node (the ROS subscriptions, the foxglove-sdk server),
``bridge.py`` its pure parts (the channel table, the client-publish policy), ``params.py``
its parameter table.
"""
