"""The hybrid tip-over model of Abo-Shanab & Sepehri, one module per part of the paper.

No ROS and no DDS imports anywhere under this package (a test checks it).
"""
