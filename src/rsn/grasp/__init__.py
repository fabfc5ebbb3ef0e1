"""Pose estimation and the reactive grasping rig (paper: "Pose Estimation", "Reactive Grasping").

Modules: :mod:`~rsn.grasp.pose` (pile pose from a mask and a depth image),
:mod:`~rsn.grasp.forces` (sensor calibration, eq. 6, contact normal),
:mod:`~rsn.grasp.instruments` and :mod:`~rsn.grasp.scene` (the steel instruments and their piles),
:mod:`~rsn.grasp.rig` (the pybullet end effector), :mod:`~rsn.grasp.protocol` (OLG and RG trials),
:mod:`~rsn.grasp.traces` (the force-trace file format), :mod:`~rsn.grasp.analysis` and
:mod:`~rsn.grasp.figures`; one module per DVC stage holds its ``run``.
"""
